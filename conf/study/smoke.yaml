# A study in miniature, to check a set-up end to end in a few minutes (and the tests):
#   python -m sacnav.study smoke --results /tmp/smoke --report /tmp/smoke/report.md
# Its numbers mean nothing: 400-step runs of 32-32 networks.
name: smoke
seeds: [0, 1]
eval:
  episodes: 3
  seed: 1000000
order: [claim1, claim2, claim3, claim4]
claims:
  claim1:
    title: coupled against decoupled, in miniature
    thesis: none (a smoke test)
    world: empty, 5 Hz, 100-step episodes
    budget: 400
    milestones: 2
    arms: [coupled, decoupled]
    contrasts:
      - {better: coupled, worse: decoupled, label: coupled - decoupled, metrics: [final, mean, spread]}
  claim2:
    title: starting from another arm's weights, in miniature
    thesis: none (a smoke test)
    world: empty, 5 Hz
    budget: 400
    milestones: 2
    arms: [from_coupled, claim1/coupled]
    starts_from: {from_coupled: claim1/coupled}
    contrasts:
      - {better: from_coupled, worse: claim1/coupled, label: continued - fresh, direction: none}
  claim3:
    title: evaluating each seed's policy, in miniature
    thesis: none (a smoke test)
    world: empty, standard test set
    kind: evaluate
    policies: claim1/coupled
    controllers: [sac, sac_astar]
    overrides: [env=empty, episodes=2]
    contrasts:
      - {better: sac_astar, worse: sac, label: SAC + A* - SAC}
  claim4:
    title: choosing each seed's checkpoint by its deployed score, in miniature
    thesis: none (a smoke test)
    world: empty, standard test set
    kind: evaluate
    policies: claim1/coupled
    controllers: [sac_astar]
    overrides: [env=empty, episodes=2]
    select: {controller: sac_astar, scenario: standard, episodes: 2}
    contrasts:
      - {better: sac_astar, worse: claim3/sac_astar, label: chosen by validation - by held-out}
