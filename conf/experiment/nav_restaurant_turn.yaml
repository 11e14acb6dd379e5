# @package _global_
# Navigator lever in the restaurant: the thesis's transfer (conf/experiment/transfer_restaurant.yaml)
# with a penalty on the turn command, -w_t |omega_L - omega_R| / 2 (rad/s; |A2| where nothing
# clips). The restaurant policies turn hard: |A2| up to 0.69 of the limit L, and the coupled mapping
# clips the faster wheel, so v = r (min(A1 + |A2|, L) + A1 - |A2|) / 2 is 0.18 m/s at A1 = L
# against 0.275 m/s straight (docs/benchmarks.md, "top speed inside the action box"). The
# smoothness penalty charges changes of command, not their size. w_t = 0.2: holding A2 at 0.69 L
# costs 0.69 per step, what being 0.69 m further from the goal costs; a quarter turn on the spot
# at the full turn command (about 1 s, 5 steps, at the model's 1.6 rad/s) costs 5, nothing beside
# a collision (-1000), so turning where the path bends stays cheap. From the thesis's two_rooms weights (eq. 4.8, no turn term),
# as nav_restaurant_social, so that only the restaurant stage changes.
#   python -m sacnav.train +experiment=nav_restaurant_turn init_from=<two_rooms run>/checkpoints/best.pt
defaults:
  - /experiment/transfer_restaurant

env:
  reward:
    turn_weight: 0.2
