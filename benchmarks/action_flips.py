"""How often a policy flips its wheel commands: the bang-bang behind long-range timeouts.

Drives each policy with A* via-points (``sac_astar``) through the first ``--episodes`` episodes of
the seeded long-range test set of ``sacnav.evaluate`` and counts, over all control steps, how often
an action (rad/s, the policy's own action space) changes by more than ``--threshold`` from one
step to the next, with the median of the largest change per step and the outcomes.

    python benchmarks/action_flips.py results/thesis/claim3/action_freq_5hz/seed0/actor.npz \\
        results/navigator/planner_in_loop_path/nav_planner_in_loop_path/seed0/actor.npz --episodes 10
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoints", nargs="+", help="policies (.pt, .npz or .onnx)")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--scenario", default="long_range")
    parser.add_argument("--world", default="two_rooms")
    parser.add_argument("--seed", type=int, default=2_000_000)
    parser.add_argument("--threshold", type=float, default=5.0, help="rad/s")
    args = parser.parse_args()

    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import make_controller
    from sacnav.navigation.evaluation import evaluation_env_config, run_episode
    from sacnav.navigation.scenarios import make_test_set
    from sacnav.policy import load_policy

    print(f"| policy | steps | median largest change (rad/s) | steps with a change > {args.threshold:g} rad/s | "
          "outcomes |")
    print("|---|---|---|---|---|")
    for path in args.checkpoints:
        policy = load_policy(path)
        env_config = evaluation_env_config({"world": args.world}, policy)
        env = SkidSteerNavEnv(config=env_config)
        controller = make_controller("sac_astar", env_config, policy)
        changes: list[float] = []
        outcomes: Counter[str] = Counter()
        for spec in make_test_set(env, args.scenario, args.episodes, args.seed):
            actions: list[np.ndarray] = []
            run = run_episode(env, controller, spec, args.scenario, 1.0,
                              on_step=lambda e, _c, acts=actions: acts.append(e.prev_action.copy()))
            # The first entry is the reset's (previous action 0): changes start from the first step.
            a = np.asarray(actions[1:])
            changes += list(np.abs(np.diff(a, axis=0)).max(axis=1))
            outcomes[run.record.outcome] += 1
        d = np.asarray(changes)
        print(f"| {path} | {len(d)} | {np.median(d):.2f} | {(d > args.threshold).mean():.2f} | "
              + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items())) + " |")


if __name__ == "__main__":
    main()
