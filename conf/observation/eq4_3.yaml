# @package env.observation
# eq. 4.3: as eq. 4.2 with the previous action as encoder values
defaults:
  - schema
  - _self_

orientation: sincos
encoders: previous_action
lidar: false
frame_stack: 1
