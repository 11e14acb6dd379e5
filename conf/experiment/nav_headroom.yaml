# @package _global_
# Navigator lever: the action box 1.5x the wheel speed limit (action.headroom), so that top speed
# lies at tanh = 2/3 of the squashed Gaussian instead of at its edge; otherwise the thesis's 5 Hz
# setup. The shipped restaurant policy asks for 0.72 of the top forward speed on average
# (benchmarks/policy_actions.py): the hypothesis is that SAC's entropy term, through tanh's
# log-Jacobian log(1 - tanh^2), keeps it off the edge (docs/training.md).
#   python -m sacnav.train +experiment=nav_headroom
defaults:
  - /experiment/action_freq_5hz

env:
  action:
    headroom: 1.5
