# @package _global_
# Navigator lever: observation entries of order one (goal offset and lidar bins divided by the
# lidar's 8 m range, wheel speeds by 5 rad/s) next to the unit-scale sin and cos.
#   python -m sacnav.train +experiment=nav_obs_scaled
defaults:
  - /experiment/action_freq_5hz

env:
  observation:
    scale: true
