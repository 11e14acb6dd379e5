# @package _global_
# Study "thesis", claim 3: two_rooms at 5 Hz (Fig. 4.11b).
defaults:
  - /experiment/action_freq_5hz
