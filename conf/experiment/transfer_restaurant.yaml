# @package _global_
# Thesis Fig. 4.11c: the static-world policy (action_freq_5hz) carried into the restaurant with
# 5 walking people and trained on; from scratch the thesis's agent learned nothing there, from the
# static-world weights it was stable after ~70 episodes (56,000 steps at 800 per episode).
#   python -m sacnav.train +experiment=transfer_restaurant init_from=<run>/checkpoints/best.pt
# Without init_from the same command is the from-scratch baseline.
defaults:
  - override /env: restaurant
  - override /observation: thesis
  - override /action: coupled
  - override /reward: eq4_8

env:
  control_hz: 5
total_steps: 56000
