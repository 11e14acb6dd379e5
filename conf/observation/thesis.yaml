# @package env.observation
# the final thesis observation (section 4.5.1): sin/cos bearing, previous actions, 18 lidar bins, 4 frames
defaults:
  - schema
  - _self_

orientation: sincos
encoders: previous_action
lidar: true
frame_stack: 4
