# @package env.observation
# eq. 4.1: (x, y, alpha, e1..e4) with measured wheel speeds
defaults:
  - schema
  - _self_

orientation: angle
encoders: wheel_speed
lidar: false
frame_stack: 1
