# @package _global_
# Study "navigator", claim "budget_500k": the smooth lever (conf/experiment/nav_smooth.yaml),
# unchanged, at a budget of 500,000 env steps (the study sets total_steps and the evaluation
# milestones, and keeps every milestone's networks for the deployed-score choice).
defaults:
  - /experiment/nav_smooth
