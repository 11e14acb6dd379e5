# @package _global_
# Thesis section 4.4, setup 1 (Fig. 4.4): state (x, y, alpha, e1..e4) with the bearing as one
# angle in [0, 2 pi), decoupled wheel speeds, eq. 4.7 reward, in the empty world at the default
# 20 Hz. The thesis saw learning start after ~500 of 2000 episodes and stay unstable, which it
# put down to the jump of alpha at 0 / 2 pi.
#   python -m sacnav.train +experiment=setup1_angle_decoupled
defaults:
  - override /env: empty
  - override /observation: eq4_1
  - override /action: decoupled
  - override /reward: eq4_7

env:
  control_hz: 20
total_steps: 400000
