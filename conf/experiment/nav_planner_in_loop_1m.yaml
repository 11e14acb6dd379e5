# @package _global_
# Navigator lever: the planner in the loop with via-points 1 m apart, charged on the distance to
# the current via-point (what the policy observes), each intermediate via-point paying what the
# jump of that distance costs: reaching one moves the target about s = 1 m farther, about
# distance_weight * s / (1 - gamma) = 1 * 1 / (1 - 0.995) = 200 of value, so 200 makes a switch
# neutral. nav_planner_in_loop paid the terminal reward (10,000) there and learned to crash;
# nav_planner_in_loop_path charges the plan left beyond the via-point, which the policy does not
# observe (docs/training.md, "Which distance the planner in the loop charges").
#   python -m sacnav.train +experiment=nav_planner_in_loop_1m
defaults:
  - /experiment/nav_planner_in_loop

env:
  task:
    via_point_spacing: 1.0
  reward:
    via_point_reward: 200.0
