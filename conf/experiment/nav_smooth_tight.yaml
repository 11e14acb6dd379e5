# @package _global_
# Navigator lever: nav_smooth trained with a quarter of its layouts drawn among the tight ones
# (map.tight_fraction, sacnav/sim/layouts.py): the only way to the goal open to the robot's
# circumscribed disc and shut to that disc plus the navigator's 5 cm margin. Those are the
# passages where 7 of the 18 failures of the good deployed smooth policies are (test episodes long
# range 9, 59, 82, standard 83), and an ensemble of them does not vote away the ones most runs fail
# (docs/training.md, "Three policies as one"); the fixed door
# and uniform furniture make one in under 1 % of training layouts (7 of 1,000). Unlike
# nav_smooth_narrow_door the door and the test-set geometry stay as they are: the layouts are the
# generator's own, drawn more often. The held-out evaluation during training keeps the plain
# layouts. 0.25 fixed before any run: three quarters of the episodes stay the ordinary task.
#   python -m sacnav.train +experiment=nav_smooth_tight
defaults:
  - /experiment/nav_smooth

env:
  map:
    tight_fraction: 0.25
