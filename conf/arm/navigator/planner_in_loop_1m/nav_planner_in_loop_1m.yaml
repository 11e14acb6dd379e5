# @package _global_
# Study "navigator", lever "planner_in_loop_1m": conf/experiment/nav_planner_in_loop_1m.yaml (docs/training.md).
defaults:
  - /experiment/nav_planner_in_loop_1m
