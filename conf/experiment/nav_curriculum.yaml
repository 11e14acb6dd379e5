# @package _global_
# Navigator lever: staged training (arena-rosnav). Goals at most 2, 4, 8 m away, then anywhere,
# with 2, 5, 8, then 10 obstacles; the next stage when 80 % of the last 50 training episodes
# succeed. The held-out evaluation measures the full task throughout. Otherwise the thesis's
# 5 Hz setup.
#   python -m sacnav.train +experiment=nav_curriculum
defaults:
  - /experiment/action_freq_5hz

curriculum:
  goal_distance_max: [2.0, 4.0, 8.0, .inf]
  n_obstacles: [2, 5, 8, 10]
  promote_at: 0.8
  window: 50
