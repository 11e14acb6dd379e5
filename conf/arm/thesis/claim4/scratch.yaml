# @package _global_
# Study "thesis", claim 4: the restaurant from scratch (section 4.8: the thesis's agent learned
# nothing there).
defaults:
  - /experiment/transfer_restaurant
