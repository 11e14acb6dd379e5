# @package _global_
# Study "navigator", lever "restaurant_turn": conf/experiment/nav_restaurant_turn.yaml (the
# restaurant transfer with a penalty on the turn command), from the weights of the same seed's
# thesis 5 Hz two_rooms policy (results/thesis/claim3/action_freq_5hz/seed<k>/weights.pt), as the
# thesis's claim 4 does without the penalty.
defaults:
  - /experiment/nav_restaurant_turn
init_from: ${hydra:sweep.dir}/thesis/claim3/action_freq_5hz/seed${seed}/weights.pt
