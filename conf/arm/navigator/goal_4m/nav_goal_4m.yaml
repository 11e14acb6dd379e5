# @package _global_
# Study "navigator", lever "goal_4m": conf/experiment/nav_goal_4m.yaml (docs/training.md).
defaults:
  - /experiment/nav_goal_4m
