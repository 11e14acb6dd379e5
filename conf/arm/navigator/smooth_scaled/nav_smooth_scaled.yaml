# @package _global_
# Study "navigator", lever "smooth_scaled": conf/experiment/nav_smooth_scaled.yaml (docs/training.md).
defaults:
  - /experiment/nav_smooth_scaled
