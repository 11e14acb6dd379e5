# @package _global_
# Study "navigator", lever "restaurant_goal_4m": conf/experiment/nav_restaurant_goal_4m.yaml
# (training goals 1 to 4 m away in the restaurant), from the weights of the same seed's thesis
# 5 Hz two_rooms policy (results/thesis/claim3/action_freq_5hz/seed<k>/weights.pt), as the
# thesis's claim 4 arm transfer_from_5hz starts.
defaults:
  - /experiment/nav_restaurant_goal_4m
init_from: ${hydra:sweep.dir}/thesis/claim3/action_freq_5hz/seed${seed}/weights.pt
