# @package _global_
# Thesis section 4.4, setup 3 (Fig. 4.7): (sin, cos) bearing with the previous action as the
# encoder values (eq. 4.3), coupled actions (eq. 4.5), distance-only reward (eq. 4.6), empty
# world at 20 Hz. The thesis saw learning start after ~120 episodes, stable after ~1550.
#   python -m sacnav.train +experiment=setup3_sincos_coupled
defaults:
  - override /env: empty
  - override /observation: eq4_3
  - override /action: coupled
  - override /reward: eq4_6

env:
  control_hz: 20
total_steps: 400000
