# @package _global_
# Navigator lever: nav_smooth with the lidar pooled into 36 bins of 10 degrees instead of the
# thesis's 18 of 20. The deployed smooth policies' last failures are the tight passages by the door
# (a gap of 0.35-0.45 m between a table or box and the door frame, docs/training.md), a few cm
# wider than the 0.23 m chassis, where a 20-degree bin reports the nearest point over an arc as
# wide as the gap itself at 1 m. Eq. 4.10 sums the collision penalty over the bins, so twice the
# bins would charge an obstacle about twice: the constants a are halved (front/back 5 -> 2.5,
# sides 2 -> 1; b and the 30-degree front/back sector unchanged), which keeps the penalty within
# 4 % of the 18-bin one beside a wall at 0.2-0.5 m and within 9 % with a wall ahead (the sector's
# bins reach 35 degrees, not 30). The raw scan (360 rays) is the same; sac, sac_astar and the robot
# loop pool it into the policy's own bins. All values fixed before any run.
#   python -m sacnav.train +experiment=nav_smooth_bins36
defaults:
  - /experiment/nav_smooth

env:
  lidar:
    n_bins: 36
  reward:
    front_back_a: 2.5
    side_a: 1.0
