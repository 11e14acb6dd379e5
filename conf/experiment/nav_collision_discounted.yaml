# @package _global_
# Navigator lever: a crash costs at least what hovering at that distance for ever would
# (reward.collision_mode=discounted, derivation in docs/training.md), so that ending an episode
# in a collision never pays, however far the goal. Otherwise the thesis's 5 Hz setup.
#   python -m sacnav.train +experiment=nav_collision_discounted
defaults:
  - /experiment/action_freq_5hz

env:
  reward:
    collision_mode: discounted
    discount: ${agent.gamma}
