# @package _global_
# Navigator lever: the planner in the loop, rewarded on the distance left along the plan (to the
# current via-point plus the plan's straight segments beyond it) instead of the distance to the
# current via-point, so that reaching a via-point changes nothing in the reward and pays nothing;
# only the goal pays the terminal reward, as in the thesis (derivation in docs/training.md).
#   python -m sacnav.train +experiment=nav_planner_in_loop_path
defaults:
  - /experiment/nav_planner_in_loop

env:
  task:
    via_point_distance: path
  reward:
    via_point_reward: 0.0
