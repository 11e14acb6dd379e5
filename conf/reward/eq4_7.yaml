# @package env.reward
# Thesis eq. 4.7: negative distance, action and smoothness penalties, terminal reward.
defaults:
  - schema
  - _self_

mode: eq4_7
