# @package _global_
# Navigator lever in the restaurant: the thesis's transfer (a two_rooms policy's weights trained on
# among 5 random-walk people) with training goals 1 to 4 m away, the via-point spacing sac_astar
# hands the policy, as nav_goal_4m does in two_rooms; one factor changed from transfer_restaurant.
#   python -m sacnav.train +experiment=nav_restaurant_goal_4m init_from=<two_rooms run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant

env:
  task:
    goal_distance: [1.0, 4.0]

# The held-out curve measures the thesis's task (goals anywhere), as transfer_restaurant's does.
eval:
  goal_distance: [1.0, .inf]
