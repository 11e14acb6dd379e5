# @package _global_
# Navigator lever: the planner in the loop. Goals anywhere, but A* on the true map hands the
# policy via-points 4 m apart (as sac_astar does at run time), each paying the terminal reward;
# evaluation still measures the policy alone on the same held-out goals.
#   python -m sacnav.train +experiment=nav_planner_in_loop
defaults:
  - /experiment/action_freq_5hz

env:
  task:
    via_point_spacing: 4.0
