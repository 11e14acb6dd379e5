# @package _global_
# Navigator lever: eq. 4.8 with a smoothness penalty (conf/reward/eq4_8_smooth.yaml), against
# bang-bang wheel commands; otherwise the thesis's 5 Hz setup.
#   python -m sacnav.train +experiment=nav_smooth
defaults:
  - /experiment/action_freq_5hz
  - override /reward: eq4_8_smooth
