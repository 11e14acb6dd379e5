# @package _global_
# Study "navigator", lever "planner_in_loop": conf/experiment/nav_planner_in_loop.yaml (docs/training.md).
defaults:
  - /experiment/nav_planner_in_loop
