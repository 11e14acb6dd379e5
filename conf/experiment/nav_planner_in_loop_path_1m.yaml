# @package _global_
# Navigator lever: the planner in the loop with via-points 1 m apart, rewarded on the distance
# left along the plan (nav_planner_in_loop_path), so that training matches sac_astar deployed with
# navigator.via_spacing=1.0: a target about 1 m ahead on the plan instead of the thesis's 4 m
# (docs/training.md, "Via-point spacing at run time").
#   python -m sacnav.train +experiment=nav_planner_in_loop_path_1m
defaults:
  - /experiment/nav_planner_in_loop_path

env:
  task:
    via_point_spacing: 1.0
