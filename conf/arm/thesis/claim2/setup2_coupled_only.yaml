# @package _global_
# Study "thesis", claim 2, single-factor arm: setup 2 with only the action coupling changed
# (left = A1 + A2, right = A1 - A2), so the contrast with setup 2 isolates the coupling.
defaults:
  - /experiment/setup2_sincos_decoupled
  - override /action: coupled
