# @package _global_
# The hybrid for a world without people (docs/benchmarks.md, "the safety filter with a DWA
# recovery"): A* via-points 0.5 m apart, each wheel command through the safety filter over 1 s
# (no prediction: nothing moves), and DWA driving for 5 s when the A* path left to the goal has
# not shrunk by 0.5 m in 10 s. Level with dwa_astar on two_rooms; +deploy=hybrid (with people's
# motion over 2 s) is for worlds with people.
#   python -m sacnav.evaluate +deploy=hybrid_static checkpoint=policies/thesis_5hz_two_rooms.npz
controller: sac_astar_shield
navigator:
  via_spacing: 0.5
  reach_radius: 0.25
recovery:
  patience: 10.0
  min_progress: 0.5
  handover: 5.0
