# @package _global_
# Navigator lever: train on the goals sac_astar hands the policy, 1 to 4 m away (the via-point
# spacing), instead of goals anywhere in the map. Otherwise the thesis's 5 Hz setup.
#   python -m sacnav.train +experiment=nav_goal_4m
defaults:
  - /experiment/action_freq_5hz

env:
  task:
    goal_distance: [1.0, 4.0]

# The held-out learning curve measures the thesis's task (goals anywhere), like every other arm of
# the navigator study, not the training goals.
eval:
  goal_distance: [1.0, .inf]
