# @package _global_
# Study "navigator", lever "curriculum": conf/experiment/nav_curriculum.yaml (docs/training.md).
defaults:
  - /experiment/nav_curriculum
