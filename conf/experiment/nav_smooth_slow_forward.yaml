# @package _global_
# Navigator lever: nav_smooth_slow with only the forward speed slowed near obstacles
# (action.slow_mode=forward, sacnav/sim/speed_limit.py): the mean of the two wheel speeds is scaled
# from 1 where the chassis is 0.3 m or more from anything the lidar sees to 0.25 at contact, their
# half-difference (the turn) is kept. nav_smooth_slow scaled both wheels, so near a wall the robot
# also turned away four times slower, and it collided more than nav_smooth (docs/training.md);
# this form creeps forward in a tight passage but turns at the rate the policy asks. Values as in
# nav_smooth_slow, fixed before any run.
#   python -m sacnav.train +experiment=nav_smooth_slow_forward
defaults:
  - /experiment/nav_smooth_slow

env:
  action:
    slow_mode: forward
