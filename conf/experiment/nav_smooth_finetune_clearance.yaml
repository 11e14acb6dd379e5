# @package _global_
# Navigator lever: clearance as a late stage. A nav_smooth policy trained on for 24,000 steps at
# 3e-5 (as nav_smooth_finetune_low_lr, the control) with the sigmoid collision penalty of eq. 4.10
# three times as heavy (reward.collision_weight 3, alpha2 of eq. 4.8). The good deployed runs'
# last failures are contacts at a furniture corner or the door frame (docs/training.md); at weight
# 1 the penalty with a corner 0.2 m ahead (two front bins, 1.55 each) costs what being 3 m further
# from the goal costs, at weight 3 what 9 m does, so a path that grazes costs more than one that
# keeps off. Weight, rate and steps fixed before any run.
#   python -m sacnav.train +experiment=nav_smooth_finetune_clearance init_from=<nav_smooth run>/checkpoints/best.pt
defaults:
  - /experiment/nav_smooth_finetune_low_lr

env:
  reward:
    collision_weight: 3.0
