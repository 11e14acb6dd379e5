# @package _global_
# Study "navigator", lever "smooth_slow_forward": the smooth lever with only the forward speed
# slowed near obstacles (conf/experiment/nav_smooth_slow_forward.yaml), 8 milestones kept for the
# deployed-score choice.
defaults:
  - /experiment/nav_smooth_slow_forward
