# @package _global_
# Navigator lever: people's motion in the observation (observation.motion: per lidar bin, the
# closing speed of the nearest moving thing the scan tracker finds; sacnav.envs.motion), otherwise
# the thesis's 5 Hz setup. two_rooms has nobody walking: this run learns the task with the wider
# observation, from which nav_restaurant_motion starts.
#   python -m sacnav.train +experiment=nav_motion
defaults:
  - /experiment/action_freq_5hz

env:
  observation:
    motion: true
