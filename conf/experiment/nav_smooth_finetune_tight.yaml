# @package _global_
# Navigator lever: the tight layouts as a late stage. A nav_smooth policy that already drives the
# fixed door trained on for 24,000 steps at 3e-5 (nav_smooth_finetune_low_lr, the control) with a
# quarter of its layouts drawn among the tight ones (map.tight_fraction, as nav_smooth_tight).
# From scratch the tight quarter cost the rest of the task (nav_smooth_tight, docs/training.md);
# from a policy that has the rest, the same quarter asks only for the passages. Fraction and rate
# fixed before any run.
#   python -m sacnav.train +experiment=nav_smooth_finetune_tight init_from=<nav_smooth run>/checkpoints/best.pt
defaults:
  - /experiment/nav_smooth_finetune_low_lr

env:
  map:
    tight_fraction: 0.25
