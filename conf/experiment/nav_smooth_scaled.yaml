# @package _global_
# Navigator levers combined: the smoothness penalty (nav_smooth) and observations of order one
# (nav_obs_scaled), each first measured alone over 3 seeds; otherwise the thesis's 5 Hz setup.
#   python -m sacnav.train +experiment=nav_smooth_scaled
defaults:
  - /experiment/action_freq_5hz
  - override /reward: eq4_8_smooth

env:
  observation:
    scale: true
