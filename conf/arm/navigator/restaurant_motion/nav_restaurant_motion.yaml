# @package _global_
# Study "navigator", lever "restaurant_motion": conf/experiment/nav_restaurant_motion.yaml, from the
# weights of the same seed's nav_motion two_rooms policy
# (results/navigator/motion/nav_motion/seed<k>/weights.pt).
defaults:
  - /experiment/nav_restaurant_motion
init_from: ${hydra:sweep.dir}/navigator/motion/nav_motion/seed${seed}/weights.pt
