# @package _global_
# Study "thesis", claim 1 extended (4x budget), arm "angle": the thesis's setup 1 (Fig. 4.4).
defaults:
  - /experiment/setup1_angle_decoupled
