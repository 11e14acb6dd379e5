# @package _global_
# Study "thesis", claim 1 extended (4x budget), arm "sin/cos, decoupled": the thesis's setup 2 (Fig. 4.6).
defaults:
  - /experiment/setup2_sincos_decoupled
