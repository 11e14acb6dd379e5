# @package _global_
# Study "thesis", claim 1, arm "angle": the thesis's setup 1 (section 4.4, Fig. 4.4).
defaults:
  - /experiment/setup1_angle_decoupled
