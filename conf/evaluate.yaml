# Evaluation of controllers on a fixed, seeded test set:
#   python -m sacnav.evaluate controller=dwa_astar env=restaurant episodes=500 out=DIR
#   python -m sacnav.evaluate controller=all checkpoint=PATH env=two_rooms scenario=long_range
# Every key and its default: EvaluateConfig (sacnav/evaluate.py), NavigatorConfig
# (sacnav/navigation/navigator.py), DWAConfig and PurePursuitConfig (sacnav/planning).
defaults:
  - evaluate_schema
  - env: two_rooms
  - _self_

controller: sac_astar     # sac | sac_astar | dwa_astar | pure_pursuit_astar, a list [a,b], or all
episodes: 100
seed: 2000000             # episode k resets with seed + k
scenario: standard        # standard | same_room (two_rooms) | long_range
min_distance: 8.0         # m, long_range
checkpoint: null          # a training run's checkpoints/best.pt (SAC controllers)
out: outputs/eval/${now:%Y-%m-%d_%H-%M-%S}
figures: true
figure_episodes: 2
workers: 1                # processes running episodes side by side (same results)

hydra:
  run:
    dir: ${out}
  job:
    chdir: false
