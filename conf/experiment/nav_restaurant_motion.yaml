# @package _global_
# Navigator lever in the restaurant: the thesis's transfer (conf/experiment/transfer_restaurant.yaml)
# with people's closing speeds in the observation, from a nav_motion run's weights (the observation
# is wider than the thesis policy's, so init_from needs a policy trained with it).
#   python -m sacnav.train +experiment=nav_restaurant_motion init_from=<nav_motion run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant

env:
  observation:
    motion: true
