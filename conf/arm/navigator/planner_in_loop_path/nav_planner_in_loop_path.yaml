# @package _global_
# Study "navigator", lever "planner_in_loop_path": conf/experiment/nav_planner_in_loop_path.yaml (docs/training.md).
defaults:
  - /experiment/nav_planner_in_loop_path
