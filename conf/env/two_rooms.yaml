# The `two_rooms` world; every option and its default: sacnav/config.py (EnvConfig).
defaults:
  - schema
  - _self_

world: two_rooms
