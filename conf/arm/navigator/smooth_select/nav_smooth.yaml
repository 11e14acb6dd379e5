# @package _global_
# Study "navigator", lever "smooth_select": the smooth lever (conf/experiment/nav_smooth.yaml) trained
# again with the networks of all 8 milestones kept, so that a benchmark claim can select the
# checkpoint by its deployed score on validation episodes (docs/training.md).
defaults:
  - /experiment/nav_smooth
