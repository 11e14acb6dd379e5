# Any Gymnasium env with a continuous action space, e.g. env=gym env.id=Pendulum-v1.
# The observation, action and reward groups apply to the sacnav worlds only.
defaults:
  - gym_schema
  - _self_

id: Pendulum-v1
