#!/usr/bin/env bash
# The best-of-three runs' chosen policies (bench_smooth_select_via05_mapped seeds 2, 5, 6, 9, 13)
# under sac_astar on 400 long-range *validation* episodes (reset seeds 3,000,000 on, not a test
# set) with navigator settings that keep the A* path further from obstacles or follow it more
# closely: does the navigator, not the policy, decide the good runs' rare collisions?
#   bash benchmarks/navigator_margin_sweep.sh OUT_DIR
# Each run writes OUT_DIR/<setting>_s<seed>/summary.md (sacnav.evaluate's files).
set -euo pipefail
out=${1:?usage: navigator_margin_sweep.sh OUT_DIR}
cd "$(dirname "$0")/.."
mkdir -p "$out"
nav="navigator.via_spacing=0.5 navigator.bounds=[0,0,12,6] navigator.relaxed_margin=0.0 navigator.miss_probability=0.45"
for setting in "base:navigator.reach_radius=0.25" \
               "cw6:navigator.reach_radius=0.25 navigator.cost_weight=6" \
               "infl1:navigator.reach_radius=0.25 navigator.inflation_radius=1.0" \
               "margin10:navigator.reach_radius=0.25 navigator.margin=0.10" \
               "reach15:navigator.reach_radius=0.15"; do
  name=${setting%%:*}; opts=${setting#*:}
  for seed in 2 5 6 9 13; do
    # shellcheck disable=SC2086  # the option lists split into words on purpose
    .venv/bin/python -m sacnav.evaluate controller=sac_astar \
      checkpoint=results/navigator/bench_smooth_select_via05_mapped/seed$seed/actor.npz env=two_rooms \
      scenario=long_range episodes=400 seed=3000000 $nav $opts figures=false workers=2 \
      out="$out/${name}_s$seed" > "$out/${name}_s$seed.log" 2>&1
  done
done
