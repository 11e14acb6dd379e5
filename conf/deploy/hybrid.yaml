# @package _global_
# The best measured way to deploy a trained policy (docs/benchmarks.md, "the hybrid"): the
# thesis's A* via-points, 0.5 m apart; each wheel command through the safety filter, which also
# predicts the motion of people in the scan over 2 s; DWA drives when the A* path left to the goal
# has not shrunk by 0.5 m in 10 s. A hybrid: the learned policy chooses every command the filter
# lets through and drives whenever the robot makes progress.
#   python -m sacnav.evaluate +deploy=hybrid env=restaurant checkpoint=policies/thesis_5hz_restaurant.npz
controller: sac_astar_shield
navigator:
  via_spacing: 0.5
  reach_radius: 0.25
shield:
  predict_moving: true
  horizon: 2.0
recovery:
  patience: 10.0
  min_progress: 0.5
  handover: 5.0
