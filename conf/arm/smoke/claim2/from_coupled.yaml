# @package _global_
# Study "smoke": the coupled arm's weights trained on (the shape of the thesis's transfer).
defaults:
  - /arm/smoke/claim1/coupled
init_from: ${hydra:sweep.dir}/smoke/claim1/coupled/seed${seed}/weights.pt
