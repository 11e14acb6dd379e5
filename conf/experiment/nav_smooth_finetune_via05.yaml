# @package _global_
# Navigator lever: a nav_smooth policy fine-tuned for 24,000 steps on what it is deployed on: A*
# on the true map (inflated by the circumscribed radius, so it threads every gap the layout
# generator keeps open) hands it via-points 0.5 m apart, each reached at 0.25 m, as sac_astar
# drives it in the navigator study's 0.5 m benches. Charged on the distance to the current
# via-point (what the policy observes); a switch moves the target about s = 0.5 m farther, worth
# distance_weight * s / (1 - gamma) = 0.5 / 0.005 = 100, which the via-point reward pays back
# (nav_planner_in_loop_1m's rule). Fresh optimisers, an empty buffer. The control is
# nav_smooth_finetune (the same steps on goals alone).
#   python -m sacnav.train +experiment=nav_smooth_finetune_via05 init_from=<nav_smooth run>/checkpoints/best.pt
defaults:
  - /experiment/nav_smooth_finetune

env:
  task:
    via_point_spacing: 0.5
    via_point_reach: 0.25
  reward:
    via_point_reward: 100.0
