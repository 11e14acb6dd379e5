# @package _global_
# The restaurant among social-force people (who give way), from a two_rooms policy's weights:
#   python -m sacnav.train +experiment=nav_restaurant_social init_from=<two_rooms run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant

env:
  pedestrians:
    model: social_force
