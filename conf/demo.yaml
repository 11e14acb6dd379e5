# The default job until training lands: one episode of a reactive goal-seeking controller,
# written to a GIF in the run directory.
#   python -m sacnav.demo env=restaurant env.control_hz=20 seed=3
defaults:
  - env: two_rooms
  - _self_

env:
  task:
    goal_distance: [1.0, 4.0]

seed: 0
max_steps: 400
video: demo.gif

hydra:
  run:
    dir: outputs/demo/${now:%Y-%m-%d_%H-%M-%S}
  job:
    chdir: false
