# @package _global_
# Thesis Fig. 4.11a: the same task at the "default" 20 Hz control rate, which learned slower
# and less stably. Same number of environment steps as action_freq_5hz (a quarter of the
# simulated time).
#   python -m sacnav.train +experiment=action_freq_20hz
defaults:
  - override /env: two_rooms
  - override /observation: thesis
  - override /action: coupled
  - override /reward: eq4_8

env:
  control_hz: 20
total_steps: 80000
