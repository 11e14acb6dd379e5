# @package _global_
# Study "thesis", claim 3: two_rooms at 20 Hz with the thesis's 800-step episodes and gamma 0.995
# (Fig. 4.11a): 40 s episodes and a 50 s discount horizon, against 160 s and 200 s at 5 Hz.
defaults:
  - /experiment/action_freq_20hz
