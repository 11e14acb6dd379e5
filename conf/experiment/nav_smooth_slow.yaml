# @package _global_
# Navigator lever: nav_smooth with the wheel command slowed near obstacles (action.slow_clearance,
# sacnav/sim/speed_limit.py): both wheel speeds scaled down together, from 1 where the chassis is
# 0.3 m or more from anything the lidar sees to 0.25 at contact. At 5 Hz and top speed the robot
# moves 5.5 cm per step, as much as the planner's margin; at 0.25 of it, 1.4 cm. 0.3 m is about the
# room on either side of the chassis in the 0.8 m door (0.285 m), so the robot slows a little in
# the door and more in the narrower gaps the deployed policies fail at. Both values fixed before
# any run. The limit is part of the policy's actuation: sac, sac_astar and the robot loop apply it
# from the policy's own config.
#   python -m sacnav.train +experiment=nav_smooth_slow
defaults:
  - /experiment/nav_smooth

env:
  action:
    slow_clearance: 0.3
    slow_min_scale: 0.25
