# @package _global_
# Study "navigator", lever "smooth_slow": the smooth lever with the wheel command slowed near
# obstacles (conf/experiment/nav_smooth_slow.yaml), 8 milestones kept for the deployed-score choice.
defaults:
  - /experiment/nav_smooth_slow
