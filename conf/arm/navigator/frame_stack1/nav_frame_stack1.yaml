# @package _global_
# Study "navigator", lever "frame_stack1": conf/experiment/nav_frame_stack1.yaml (docs/training.md).
defaults:
  - /experiment/nav_frame_stack1
