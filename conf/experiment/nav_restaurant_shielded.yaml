# @package _global_
# Navigator lever in the restaurant: the thesis's transfer (conf/experiment/transfer_restaurant.yaml)
# trained behind the safety filter it is deployed behind (+deploy=hybrid's: the filter predicting
# people over 2 s; sacnav/training/shielded_env.py). Trained without it, the policy learns from
# every contact, most of which the deployed filter prevents anyway; among random walkers the
# contacts left in the hybrid are people walking into the robot (0.20 per episode against the
# 0.09 of dwa_astar, docs/benchmarks.md, "the filter's escape and a berth from people"). Behind the
# filter, an action leads where the filter's command leads: the agent learns the MDP it is deployed
# in, and the collisions it still meets in training are the ones the filter cannot prevent. The
# replay buffer keeps the agent's own actions; the
# held-out evaluation (eval.csv) still measures the policy alone. From the thesis's two_rooms
# weights (eq. 4.8), as nav_restaurant_social, so that only the restaurant stage changes.
#   python -m sacnav.train +experiment=nav_restaurant_shielded init_from=<two_rooms run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant

shield:
  enabled: true
  predict_moving: true
  horizon: 2.0
