# @package _global_
# Navigator lever: one frame instead of the thesis's stack of 4 (a published Jackal benchmark
# found stacking cut a static-world MLP's success from 65 % to 57 %).
#   python -m sacnav.train +experiment=nav_frame_stack1
defaults:
  - /experiment/action_freq_5hz

env:
  observation:
    frame_stack: 1
