# Training: python -m sacnav.train [+experiment=NAME] [key=value ...]
# Every key and its default is in the dataclasses: TrainConfig (sacnav/workspace.py),
# SACConfig (sacnav/agents/sac.py), EnvConfig and its groups (sacnav/config.py).
defaults:
  - env: two_rooms
  - agent: sac
  - observation: thesis
  - action: coupled
  - reward: eq4_8
  - _self_

seed: 0
total_steps: 100000
device: cpu
threads: 2
resume: false
init_from: null
deterministic: false
checkpoint_every: 5000
eval:
  every: 5000
  episodes: 20
  seed: 1000000
logging:
  tensorboard: true
  progress: true
  log_every: 1000

hydra:
  run:
    dir: outputs/train/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [seed, total_steps, resume, init_from, hydra.run.dir]
