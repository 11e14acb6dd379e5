# @package _global_
# Study "navigator", claim "budget_500k": the thesis's 5 Hz two_rooms configuration, unchanged, at
# a budget of 500,000 env steps (the study sets total_steps and the evaluation milestones).
defaults:
  - /experiment/action_freq_5hz
