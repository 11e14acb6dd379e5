# The `empty` world; every option and its default: sacnav/config.py (EnvConfig).
defaults:
  - schema
  - _self_

world: empty
