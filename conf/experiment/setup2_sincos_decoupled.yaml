# @package _global_
# Thesis section 4.4, setup 2 (Fig. 4.6): as setup 1 with the bearing as (sin, cos), eq. 4.2.
# The thesis saw learning start after ~170 episodes, still unstable (decoupled actions).
#   python -m sacnav.train +experiment=setup2_sincos_decoupled
defaults:
  - override /env: empty
  - override /observation: eq4_2
  - override /action: decoupled
  - override /reward: eq4_7

env:
  control_hz: 20
total_steps: 400000
