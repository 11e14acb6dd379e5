# @package _global_
# Navigator lever: nav_smooth deploying a running average of the actor's weights instead of the
# online actor (agent.actor_average, sacnav/agents/sac.py). Training is nav_smooth's, random number
# for random number: the online actor acts and learns as before; the average, updated after each
# gradient step at rate 2e-4 (about 5,000 updates, half a 10,000-step milestone interval), is what
# the held-out evaluations, best.pt and the exported actor use. Against the swings of the deployed
# score from one milestone to the next (docs/training.md). The rate was fixed before any run.
#   python -m sacnav.train +experiment=nav_smooth_average
defaults:
  - /experiment/nav_smooth

agent:
  actor_average: 2.0e-4
