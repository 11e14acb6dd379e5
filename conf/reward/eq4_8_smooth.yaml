# @package env.reward
# Ours: thesis eq. 4.8 (negative distance, sigmoid collision penalty, terminal reward) with eq.
# 4.7's smoothness penalty -w_s sum (A - A_prev)^2 on the actions in rad/s. Eq. 4.8 alone leaves
# bang-bang driving free: under sac_astar on 10 long-range episodes an action changed by more than
# 5 rad/s from one step to the next on 16 % of the steps of the thesis's 5 Hz seed-0 policy and on
# 30 % of nav_planner_in_loop_path seed 0's, which wiggled in place for whole episodes
# (benchmarks/action_flips.py, docs/benchmarks.md). w_s = 0.02
# makes a full flip of both actions (sum of squares 200) cost 4 per step, what being 4 m further
# from the goal costs, while a 1 rad/s change costs 0.02. No action penalty: driving is not what
# should cost.
defaults:
  - schema
  - _self_

mode: eq4_8_smooth
action_weight: 0.0
smoothness_weight: 0.02
