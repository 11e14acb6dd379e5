# @package env.action
# decoupled action space (thesis eq. 4.4: one wheel speed per side)
defaults:
  - schema
  - _self_

mode: decoupled
