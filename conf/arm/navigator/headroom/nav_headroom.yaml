# @package _global_
# Study "navigator", lever "headroom": conf/experiment/nav_headroom.yaml (docs/training.md).
defaults:
  - /experiment/nav_headroom
