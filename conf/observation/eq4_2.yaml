# @package env.observation
# eq. 4.2: (x, y, sin alpha, cos alpha, e1..e4) with measured wheel speeds
defaults:
  - schema
  - _self_

orientation: sincos
encoders: wheel_speed
lidar: false
frame_stack: 1
