# @package _global_
# Study "navigator", lever "curriculum_smooth": conf/experiment/nav_curriculum_smooth.yaml (docs/training.md).
defaults:
  - /experiment/nav_curriculum_smooth
