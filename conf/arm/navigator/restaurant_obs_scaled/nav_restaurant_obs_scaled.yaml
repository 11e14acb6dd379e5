# @package _global_
# Study "navigator", lever "restaurant_obs_scaled": conf/experiment/nav_restaurant_obs_scaled.yaml,
# from the weights of the same seed's nav_obs_scaled two_rooms policy
# (results/navigator/obs_scaled/nav_obs_scaled/seed<k>/weights.pt).
defaults:
  - /experiment/nav_restaurant_obs_scaled
init_from: ${hydra:sweep.dir}/navigator/obs_scaled/nav_obs_scaled/seed${seed}/weights.pt
