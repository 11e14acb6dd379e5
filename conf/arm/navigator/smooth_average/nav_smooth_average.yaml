# @package _global_
# Study "navigator", lever "smooth_average": the smooth lever deploying the running average of its
# actor's weights (conf/experiment/nav_smooth_average.yaml), 8 milestones kept for the
# deployed-score choice.
defaults:
  - /experiment/nav_smooth_average
