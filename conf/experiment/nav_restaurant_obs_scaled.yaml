# @package _global_
# Navigator lever in the restaurant: the thesis's transfer (conf/experiment/transfer_restaurant.yaml)
# with the observation of nav_obs_scaled (goal offset and lidar bins in units of the lidar's 8 m
# range, wheel speeds in units of 5 rad/s), from a nav_obs_scaled run's weights (a policy trained
# on unscaled entries would read the scaled ones as near-zero distances).
#   python -m sacnav.train +experiment=nav_restaurant_obs_scaled init_from=<nav_obs_scaled run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant

env:
  observation:
    scale: true
