# @package _global_
# Study "navigator", lever "motion": conf/experiment/nav_motion.yaml (docs/training.md).
defaults:
  - /experiment/nav_motion
