# @package _global_
# Study "navigator", lever "restaurant_headroom": conf/experiment/nav_restaurant_headroom.yaml, from
# the weights of the same seed's nav_headroom two_rooms policy
# (results/navigator/headroom/nav_headroom/seed<k>/weights.pt), as the thesis's claim 4 starts
# from its 5 Hz policy.
defaults:
  - /experiment/nav_restaurant_headroom
init_from: ${hydra:sweep.dir}/navigator/headroom/nav_headroom/seed${seed}/weights.pt
