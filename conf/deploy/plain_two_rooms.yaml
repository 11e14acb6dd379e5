# @package _global_
# The plain learned navigator on two_rooms as the navigator study's best plain bench deploys it
# (bench_smooth_select_via05_mapped; docs/benchmarks.md, "a grid that grazing rays do not erase"):
# sac_astar alone, no filter or recovery, with A* via-points 0.5 m apart reached at 0.25 m, the
# grid bounded by the building's walls (two_rooms' 12 m x 6 m), a second A* call at the bare
# circumscribed radius where the margin shuts every way, and a grid that one grazing ray does not
# erase. dwa_astar and pure_pursuit_astar reach every test-set goal on it.
#   python -m sacnav.evaluate +deploy=plain_two_rooms checkpoint=policies/smooth_select_5hz_two_rooms.npz scenario=long_range episodes=100
controller: sac_astar
navigator:
  via_spacing: 0.5
  reach_radius: 0.25
  bounds: [0, 0, 12, 6]
  relaxed_margin: 0.0
  miss_probability: 0.45
