# @package _global_
# Thesis Fig. 4.11b: the static world (two_rooms) at 5 Hz control, which learned in about
# 100 episodes of 800 steps (10x faster than 20 Hz).
#   python -m sacnav.train +experiment=action_freq_5hz
defaults:
  - override /env: two_rooms
  - override /observation: thesis
  - override /action: coupled
  - override /reward: eq4_8

env:
  control_hz: 5
total_steps: 80000
