# @package _global_
# Navigator levers combined: staged training (nav_curriculum) with the smoothness penalty
# (nav_smooth), each first measured alone over 3 seeds. The curriculum was the one lever to beat
# the thesis's policy on held-out layouts (+0.08, holds) but its policies collide more; the
# smooth policies were the closest to dwa_astar under sac_astar. Otherwise the thesis's 5 Hz setup.
#   python -m sacnav.train +experiment=nav_curriculum_smooth
defaults:
  - /experiment/nav_curriculum
  - override /reward: eq4_8_smooth
