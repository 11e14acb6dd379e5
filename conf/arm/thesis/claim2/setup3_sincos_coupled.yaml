# @package _global_
# Study "thesis", claim 2, arm "setup 3" (Fig. 4.7): coupled actions, previous action as the
# encoders and the distance-only reward, three changes from setup 2 at once.
defaults:
  - /experiment/setup3_sincos_coupled
