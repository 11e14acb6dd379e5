# @package _global_
# Navigator lever: a nav_smooth policy fine-tuned for 24,000 steps on layouts with doors 0.40 to
# 0.80 m wide (nav_smooth_narrow_door's option), fresh optimisers and an empty buffer. Training
# on narrow doors from scratch hurt (docs/training.md, "Narrow training doors"); this asks whether
# a policy that already drives the fixed door learns the tight passages it fails at when deployed.
# The control is nav_smooth_finetune (the same steps on the fixed door).
#   python -m sacnav.train +experiment=nav_smooth_finetune_narrow_door init_from=<nav_smooth run>/checkpoints/best.pt
defaults:
  - /experiment/nav_smooth_narrow_door

total_steps: 24000
