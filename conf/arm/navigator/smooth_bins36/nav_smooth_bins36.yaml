# @package _global_
# Study "navigator", lever "smooth_bins36": conf/experiment/nav_smooth_bins36.yaml (docs/training.md).
defaults:
  - /experiment/nav_smooth_bins36
