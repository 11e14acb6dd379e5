# @package _global_
# Study "navigator", lever "collision_discounted": conf/experiment/nav_collision_discounted.yaml (docs/training.md).
defaults:
  - /experiment/nav_collision_discounted
