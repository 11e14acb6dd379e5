# @package _global_
# Study "navigator", lever "obs_scaled": conf/experiment/nav_obs_scaled.yaml (docs/training.md).
defaults:
  - /experiment/nav_obs_scaled
