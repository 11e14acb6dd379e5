# The first look at sacnav (make demo): the thesis's 5 Hz policy, shipped in policies/, driven with
# A* via-points on a seeded long-range episode of two_rooms, written as a GIF.
#   python -m sacnav.demo controller=dwa_astar episode=2
#   python -m sacnav.demo policy=<run>/checkpoints/best.pt scenario=standard
defaults:
  - env: two_rooms
  - _self_

controller: sac_astar     # sac | sac_astar | dwa_astar | pure_pursuit_astar
policy: policies/thesis_5hz_two_rooms.npz   # for sac and sac_astar: a .pt, .npz or .onnx policy
scenario: long_range      # standard | same_room | long_range
seed: 2000000             # the evaluation's test set: episode k resets with the k-th seed from here
episode: 0
max_steps: null           # cut the episode short (env.task.max_episode_steps)
video: demo.gif

hydra:
  run:
    dir: outputs/demo/${now:%Y-%m-%d_%H-%M-%S}
  job:
    chdir: false
