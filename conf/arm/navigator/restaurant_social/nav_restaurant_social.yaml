# @package _global_
# Study "navigator", lever "restaurant_social": conf/experiment/nav_restaurant_social.yaml (the
# restaurant among social-force people), from the weights of the same seed's thesis 5 Hz two_rooms
# policy (results/thesis/claim3/action_freq_5hz/seed<k>/weights.pt), as the thesis's claim 4 does
# among random walkers.
defaults:
  - /experiment/nav_restaurant_social
init_from: ${hydra:sweep.dir}/thesis/claim3/action_freq_5hz/seed${seed}/weights.pt
