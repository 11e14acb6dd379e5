# @package env.reward
# Thesis eq. 4.6: negative distance plus terminal reward.
defaults:
  - schema
  - _self_

mode: eq4_6
