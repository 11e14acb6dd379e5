# @package _global_
# Study "navigator", lever "smooth_narrow_door": conf/experiment/nav_smooth_narrow_door.yaml (docs/training.md).
defaults:
  - /experiment/nav_smooth_narrow_door
