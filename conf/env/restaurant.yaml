# The `restaurant` world; every option and its default: sacnav/config.py (EnvConfig).
defaults:
  - schema
  - _self_

world: restaurant
pedestrians:
  count: 5
  model: random_walk
