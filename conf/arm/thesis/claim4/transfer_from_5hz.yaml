# @package _global_
# Study "thesis", claim 4 (Fig. 4.11c): the restaurant starting from the weights of the same
# seed's 5 Hz two_rooms policy (claim 3), kept beside that run as weights.pt.
defaults:
  - /experiment/transfer_restaurant
init_from: ${hydra:sweep.dir}/thesis/claim3/action_freq_5hz/seed${seed}/weights.pt
