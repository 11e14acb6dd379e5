# @package _global_
# Navigator lever: training doors 0.40 to 0.80 m wide, drawn per layout, with nav_smooth's reward
# (the deployment winner so far). The learned policies' last long-range failures on the bounded
# navigator are 0.35-0.45 m gaps by the door (episodes 74, 82, 98; standard 83, 99), which the
# fixed 0.8 m door and uniform furniture make in under 1 % of training resets
# (benchmarks/shut_gaps.py). The held-out evaluation keeps the 0.8 m door (docs/training.md).
#   python -m sacnav.train +experiment=nav_smooth_narrow_door
defaults:
  - /experiment/nav_smooth

env:
  map:
    door_width_range: [0.4, 0.8]
