# @package _global_
# Study "navigator", lever "smooth": conf/experiment/nav_smooth.yaml (docs/training.md).
defaults:
  - /experiment/nav_smooth
