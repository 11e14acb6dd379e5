# @package _global_
# Study "navigator", lever "restaurant_social_select": the restaurant among social-force people
# (conf/experiment/nav_restaurant_social.yaml) from the same seed's thesis 5 Hz two_rooms weights,
# as restaurant_social, trained again with the networks of all 8 milestones kept, so that a
# benchmark claim can select the checkpoint by its deployed score (docs/training.md).
defaults:
  - /experiment/nav_restaurant_social
init_from: ${hydra:sweep.dir}/thesis/claim3/action_freq_5hz/seed${seed}/weights.pt
