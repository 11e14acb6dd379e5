# @package env.action
# coupled action space (thesis eq. 4.5: left = A1 + A2, right = A1 - A2)
defaults:
  - schema
  - _self_

mode: coupled
