# @package _global_
# Study "navigator", lever "restaurant_smooth": conf/experiment/nav_restaurant_smooth.yaml, from the
# weights of the same seed's nav_smooth two_rooms policy
# (results/navigator/smooth/nav_smooth/seed<k>/weights.pt).
defaults:
  - /experiment/nav_restaurant_smooth
init_from: ${hydra:sweep.dir}/navigator/smooth/nav_smooth/seed${seed}/weights.pt
