# @package _global_
# Navigator lever in the restaurant: the thesis's transfer (conf/experiment/transfer_restaurant.yaml)
# with the smoothness penalty of nav_smooth (conf/reward/eq4_8_smooth.yaml), from a nav_smooth
# run's weights, so that one reward holds from start to end. The restaurant policies turn hard (|A2|
# about two thirds of the limit), which costs them forward speed (docs/benchmarks.md).
#   python -m sacnav.train +experiment=nav_restaurant_smooth init_from=<nav_smooth run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant
  - override /reward: eq4_8_smooth
