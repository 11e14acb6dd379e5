# @package _global_
# Study "thesis", claims 1 and 2, arm "sin/cos, decoupled": the thesis's setup 2 (Fig. 4.6).
defaults:
  - /experiment/setup2_sincos_decoupled
