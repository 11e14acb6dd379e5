# @package _global_
# Study "navigator", lever "smooth_finetune_clearance": conf/experiment/nav_smooth_finetune_clearance.yaml, from the weights of the
# same seed's nav_smooth policy (results/navigator/smooth/nav_smooth/seed<k>/weights.pt).
defaults:
  - /experiment/nav_smooth_finetune_clearance
init_from: ${hydra:sweep.dir}/navigator/smooth/nav_smooth/seed${seed}/weights.pt
