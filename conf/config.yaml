# Training: python -m sacnav.train [+experiment=NAME] [key=value ...]
# Every key and its default: TrainConfig (sacnav/training/config.py), SACConfig (sacnav/agents/sac.py),
# EnvConfig and its groups (sacnav/config.py); registered as schemas by sacnav/conf_store.py, so
# this file holds only the groups and Hydra's settings.
defaults:
  - train_schema
  - env: two_rooms
  - agent: sac
  - observation: thesis
  - action: coupled
  - reward: eq4_8
  - _self_

hydra:
  run:
    dir: outputs/train/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    name: train
    chdir: false
    config:
      override_dirname:
        exclude_keys: [seed, total_steps, resume, init_from, hydra.run.dir]
