# @package _global_
# Study "navigator", lever "smooth_tight": the smooth lever with a quarter of its training layouts
# drawn among the tight ones (conf/experiment/nav_smooth_tight.yaml), 8 milestones kept for the
# deployed-score choice.
defaults:
  - /experiment/nav_smooth_tight
