# @package _global_
# Study "thesis", claim 3, control arm: 20 Hz with the 5 Hz run's horizon in simulated time,
# 3,200-step episodes (160 s) and gamma = 0.995^(1/4) per step (the same discount per second),
# so that a 5 Hz / 20 Hz difference that remains is the control rate's, not the horizon's.
defaults:
  - /experiment/action_freq_20hz
env:
  task:
    max_episode_steps: 3200
agent:
  gamma: 0.9987476493
