# @package _global_
# Navigator lever (the control of nav_smooth_finetune_tight): a nav_smooth policy trained on for
# 24,000 more steps on the same layouts at 3e-5, a third of the thesis's learning rate (actor,
# critics and temperature), fresh optimisers and an empty buffer. nav_smooth_finetune at 1e-4
# moved good policies away from what they did well (docs/training.md); a late stage that should
# add a skill, not relearn the task, takes smaller steps. It says what the low-rate steps alone
# are worth.
#   python -m sacnav.train +experiment=nav_smooth_finetune_low_lr init_from=<nav_smooth run>/checkpoints/best.pt
defaults:
  - /experiment/nav_smooth_finetune

agent:
  actor_lr: 3.0e-5
  critic_lr: 3.0e-5
  alpha_lr: 3.0e-5
