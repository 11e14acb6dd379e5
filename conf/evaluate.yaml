# Evaluation of controllers on a fixed, seeded test set:
#   python -m sacnav.evaluate controller=dwa_astar env=restaurant episodes=500 out=DIR
#   python -m sacnav.evaluate controller=all checkpoint=PATH env=two_rooms scenario=long_range
# Every key and its default: EvaluateConfig (sacnav/evaluate.py; controller, episodes, seed,
# scenario, checkpoint (.pt, .npz or .onnx), workers ...), NavigatorConfig
# (sacnav/navigation/navigator.py), DWAConfig and PurePursuitConfig (sacnav/planning). This file
# holds only what differs: a time-stamped output folder.
defaults:
  - evaluate_schema
  - env: two_rooms
  - _self_

out: outputs/eval/${now:%Y-%m-%d_%H-%M-%S}

hydra:
  run:
    dir: ${out}
  job:
    name: evaluate
    chdir: false
