# SAC with the thesis's hyperparameters (section 4.7): 512-256-128 ReLU MLPs, lr 1e-4,
# buffer 50 000, batch 128, gamma 0.995; one gradient step per environment step.
defaults:
  - schema
  - _self_
