# @package _global_
# The static hybrid on the navigator of +deploy=plain_two_rooms, as the navigator study benchmarks
# it (bench_smooth_select_hybrid_via05_mapped; docs/benchmarks.md, "the fifteen chosen smooth
# policies in the hybrid"): each wheel command through the safety filter over 1 s, DWA driving for
# 5 s when the A* path left has not shrunk by 0.5 m in 10 s, A* via-points 0.5 m apart reached at
# 0.25 m, the grid bounded by the building's walls, a second A* call at the bare radius where the
# margin shuts every way, and a grid that one grazing ray does not erase. For two_rooms (no people).
#   python -m sacnav.evaluate +deploy=hybrid_two_rooms checkpoint=policies/smooth_select_5hz_two_rooms.npz scenario=long_range episodes=100
controller: sac_astar_shield
navigator:
  via_spacing: 0.5
  reach_radius: 0.25
  bounds: [0, 0, 12, 6]
  relaxed_margin: 0.0
  miss_probability: 0.45
recovery:
  patience: 10.0
  min_progress: 0.5
  handover: 5.0
