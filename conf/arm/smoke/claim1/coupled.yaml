# @package _global_
# Study "smoke", a minute-long check that a set-up can train, evaluate and report a study:
# the empty world with tiny networks and tiny episodes.
defaults:
  - override /env: empty
  - override /action: coupled
env:
  task:
    max_episode_steps: 100
agent:
  hidden: [32, 32]
  batch_size: 32
  learning_starts: 100
