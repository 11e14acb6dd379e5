# @package _global_
# Navigator lever in the restaurant: the thesis's transfer (conf/experiment/transfer_restaurant.yaml)
# with the action box 1.5x the wheel speed limit, as nav_headroom in two_rooms. It must start from
# weights trained with the same box (a nav_headroom run): init_from refuses another box.
#   python -m sacnav.train +experiment=nav_restaurant_headroom init_from=<nav_headroom run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant

env:
  action:
    headroom: 1.5
