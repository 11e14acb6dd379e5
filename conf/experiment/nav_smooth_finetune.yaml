# @package _global_
# Navigator lever (the control of nav_smooth_finetune_narrow_door): a nav_smooth policy trained on
# for 24,000 more steps on the same layouts (fixed 0.8 m door), fresh optimisers and an empty
# buffer, as the thesis's restaurant transfer starts. It says what the extra steps alone are worth.
#   python -m sacnav.train +experiment=nav_smooth_finetune init_from=<nav_smooth run>/checkpoints/best.pt
# Without init_from it is a short from-scratch nav_smooth run.
defaults:
  - /experiment/nav_smooth

total_steps: 24000
