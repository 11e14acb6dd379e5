# @package env.reward
# Thesis eq. 4.8: negative distance, sigmoid collision penalty (eq. 4.10), terminal reward.
defaults:
  - schema
  - _self_

mode: eq4_8
