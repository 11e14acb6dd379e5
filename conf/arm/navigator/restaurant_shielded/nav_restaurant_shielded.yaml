# @package _global_
# Study "navigator", lever "restaurant_shielded": conf/experiment/nav_restaurant_shielded.yaml (the
# restaurant transfer trained behind the deployed safety filter), from the weights of the same
# seed's thesis 5 Hz two_rooms policy (results/thesis/claim3/action_freq_5hz/seed<k>/weights.pt),
# as the thesis's claim 4 does without the filter.
defaults:
  - /experiment/nav_restaurant_shielded
init_from: ${hydra:sweep.dir}/thesis/claim3/action_freq_5hz/seed${seed}/weights.pt
