# The study "thesis": every claim of the thesis's chapter 4 re-tested over 5 seeds.
#   python -m sacnav.study thesis               # run what is missing, then write the report
#   python -m sacnav.study thesis --dry-run     # list what would run, with the estimated time
#   python -m sacnav.study thesis --report-only # rebuild docs/reproduction.md from results/
# Each training arm is a Hydra config, conf/arm/thesis/<claim>/<arm>.yaml; a run of arm A with
# seed k lives in results/thesis/<claim>/<arm>/seed<k>/. Budgets were fixed before any result.
name: thesis
report: docs/reproduction.md   # written by every run of the study and by --report-only
seeds: [0, 1, 2, 3, 4]
eval:
  episodes: 100      # the held-out set of benchmarks/learning.py
  seed: 1000000      # episode i resets with seed + i
# Claims run in this order: claim 4 starts from claim 3's 5 Hz weights, claim 5 evaluates them.
order: [claim3, claim4, claim5, claim1, claim2, claim1_extended]
claims:
  claim1:
    title: sin/cos removes the 0 / 2 pi instability
    thesis: >-
      Section 4.4, Fig. 4.4 against Fig. 4.6: with the goal bearing as one angle in [0, 2 pi)
      learning started after ~500 of 2,000 episodes and stayed unstable, which the thesis put down
      to the jump at 0 / 2 pi; with (sin, cos) it started after ~170.
    world: empty, 20 Hz
    budget: 60000
    milestones: 4
    arms: [setup1_angle_decoupled, setup2_sincos_decoupled]
    contrasts:
      - {better: setup2_sincos_decoupled, worse: setup1_angle_decoupled, label: sin/cos - angle, metrics: [final, mean, spread, drop]}
  # Claim 1 extended once, by the issue's rule, every arm together. At 60,000 steps its arms had
  # neither separated nor plateaued: both stayed at 0.00-0.04 success at every milestone, after
  # 77-82 episodes. That is before the ~170 episodes at which the thesis saw sin/cos start.
  claim1_extended:
    title: sin/cos removes the 0 / 2 pi instability (budget extended once, 4x)
    thesis: >-
      Section 4.4, Fig. 4.4 against Fig. 4.6: with the goal bearing as one angle in [0, 2 pi)
      learning started after ~500 of 2,000 episodes and stayed unstable, which the thesis put down
      to the jump at 0 / 2 pi; with (sin, cos) it started after ~170.
    note: >-
      Extended from claim1's 60,000 steps, at which neither arm had separated from the other or
      plateaued (both 0.00-0.04 at every milestone, 77-82 episodes, before the thesis's ~170 for
      sin/cos). The extension is fixed before any extended run: 4x, 240,000 steps, every arm
      together, once. That is about 330 episodes, past the thesis's sin/cos onset and short of
      its ~500 for the angle. claim1 keeps the 60,000-step runs.
    world: empty, 20 Hz
    budget: 240000
    milestones: 8
    arms: [setup1_angle_decoupled, setup2_sincos_decoupled]
    contrasts:
      - {better: setup2_sincos_decoupled, worse: setup1_angle_decoupled, label: sin/cos - angle, metrics: [final, mean, spread, drop]}
  claim2:
    title: coupled actions learn better than decoupled
    thesis: >-
      Section 4.4, Fig. 4.6 against Fig. 4.7: setup 3 (coupled wheel speeds, previous action as
      encoders, distance-only reward) started learning after ~120 episodes and was stable after
      ~1,550, setup 2 (decoupled) after ~170 and still unstable.
    world: empty, 20 Hz
    budget: 60000
    milestones: 4
    arms: [claim1/setup2_sincos_decoupled, setup3_sincos_coupled, setup2_coupled_only]
    contrasts:
      - {better: setup3_sincos_coupled, worse: claim1/setup2_sincos_decoupled, label: setup 3 - setup 2 (the thesis's contrast)}
      - {better: setup2_coupled_only, worse: claim1/setup2_sincos_decoupled, label: coupled - decoupled (single factor)}
  claim3:
    title: 5 Hz learns ~10x faster and steadier than 20 Hz
    thesis: >-
      Fig. 4.11a/b: in the static two-room world the 5 Hz agent learned in ~100 episodes of 800
      steps, ten times faster and more stably than at 20 Hz.
    world: two_rooms
    budget: 80000
    milestones: 4
    arms: [action_freq_5hz, action_freq_20hz, action_freq_20hz_matched_horizon]
    # "drop" was added on 2026-12-17, after the 20 Hz arm's results: "spread" (the issue's measure,
    # kept) counts a rising curve as unsteady and a flat one as steady; "drop" counts only falls.
    contrasts:
      - {better: action_freq_5hz, worse: action_freq_20hz, label: 5 Hz - 20 Hz (the thesis's contrast), metrics: [final, mean, spread, drop]}
      - {better: action_freq_5hz, worse: action_freq_20hz_matched_horizon, label: 5 Hz - 20 Hz at the same horizon (control rate), metrics: [final, mean, spread, drop]}
      - {better: action_freq_20hz_matched_horizon, worse: action_freq_20hz, label: 20 Hz long horizon - 20 Hz (horizon), direction: none}
  claim4:
    title: transfer static -> dynamic learns in ~70 episodes, from scratch learns nothing
    thesis: >-
      Fig. 4.11c and section 4.8: the static-world policy trained on in the restaurant with 5
      walking people was stable after ~70 episodes; trained from scratch there it learned nothing.
    world: restaurant, 5 Hz
    budget: 56000
    milestones: 4
    arms: [transfer_from_5hz, scratch]
    # init_from in conf/arm/thesis/claim4/transfer_from_5hz.yaml: seed k starts from seed k's weights
    starts_from: {transfer_from_5hz: claim3/action_freq_5hz}
    contrasts:
      - {better: transfer_from_5hz, worse: scratch, label: transfer - scratch}
  claim5:
    title: SAC + A* via-points reaches long-range goals that SAC alone does not
    thesis: >-
      Fig. 4.13: goals in the other room, which the policy alone did not reach, were reached
      with the A* planner handing it via-points 4 m apart.
    world: two_rooms, long-range test set
    kind: evaluate
    policies: claim3/action_freq_5hz
    controllers: [sac, sac_astar]
    references: [dwa_astar, pure_pursuit_astar]
    scenarios: [long_range]
    overrides: [env=two_rooms, episodes=100]
    contrasts:
      - {better: sac_astar, worse: sac, label: SAC + A* - SAC alone}
