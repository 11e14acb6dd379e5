# @package _global_
# Study "navigator", lever "smooth_select_finetune_tight": conf/experiment/nav_smooth_finetune_tight.yaml, from the weights of the
# same seed's smooth_select run (results/navigator/smooth_select/nav_smooth/seed<k>/weights.pt, its best.pt).
defaults:
  - /experiment/nav_smooth_finetune_tight
init_from: ${hydra:sweep.dir}/navigator/smooth_select/nav_smooth/seed${seed}/weights.pt
