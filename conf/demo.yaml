# The first look at sacnav (make demo): the thesis's 5 Hz policy, shipped in policies/, driven with
# A* via-points on a seeded long-range episode of two_rooms, written as a GIF. Every key and its
# default: DemoConfig (sacnav/demo.py).
#   python -m sacnav.demo controller=dwa_astar episode=2
#   python -m sacnav.demo policy=<run>/checkpoints/best.pt scenario=standard
defaults:
  - demo_schema
  - env: two_rooms
  - _self_

hydra:
  run:
    dir: outputs/demo/${now:%Y-%m-%d_%H-%M-%S}
  job:
    name: demo
    chdir: false
