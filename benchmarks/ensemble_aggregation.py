"""How several policies' actions are combined into one: the median (what
:class:`sacnav.policy.PolicyEnsemble` does), the mean, or the medoid (the member's action nearest
the others), each driving ``sac_astar`` on the same episodes.

    python benchmarks/ensemble_aggregation.py a.npz b.npz c.npz --rules median,mean,medoid,alone \\
        --scenario long_range --episodes 150 --seed 3000050

The navigator is the mapped one of the study's benches (0.5 m via-points reached at 0.25 m, A*
bounded by the walls, relaxed margin, grid miss probability 0.45). Seed 3,000,050 on is validation
ground (the study's selections score seeds 3,000,000 on with 50 episodes; the test sets are
2,000,000 on), which is where the median was chosen (docs/training.md, "Three policies as one").
Prints success, collisions and SPL per rule (``alone``: each member by itself) and the failed
episodes.
"""

from __future__ import annotations

import argparse

import numpy as np
from episode_args import add_test_set_arguments


def _rule(name: str):
    """The combination of the members' (member, ..., act_dim) normalised actions."""
    if name == "median":
        return lambda a: np.median(a, axis=0)
    if name == "mean":
        return lambda a: a.mean(axis=0)
    if name == "medoid":
        # The member whose action is nearest (L1) the others'.
        return lambda a: a[int(np.argmin(np.abs(a[:, None] - a[None]).sum(-1).sum(1)))]
    raise SystemExit(f"unknown rule {name!r}; expected median, mean or medoid")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("members", nargs="+", help="policy files (.npz, .pt), 2 or more")
    parser.add_argument("--rules", default="median,mean,medoid")
    add_test_set_arguments(parser)
    args = parser.parse_args()

    import torch

    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import make_controller
    from sacnav.navigation.evaluation import evaluation_env_config, run_episode
    from sacnav.navigation.navigator import NavigatorConfig
    from sacnav.navigation.scenarios import make_test_set, reference_length
    from sacnav.policy import PolicyEnsemble, load_policy

    torch.set_num_threads(1)

    class Combined(PolicyEnsemble):
        def __init__(self, members, combine):
            super().__init__(members)
            self.combine = combine

        def normalised(self, obs):
            return self.combine(np.stack([np.asarray(m.normalised(obs), np.float64) for m in self.members]))

    members = [load_policy(p) for p in args.members]
    navigator = NavigatorConfig(via_spacing=args.via_spacing, reach_radius=args.reach_radius, bounds=(0, 0, 12, 6),
                                relaxed_margin=0.0, miss_probability=0.45)
    print("| rule | success | collisions | SPL | failed episodes |\n|---|---|---|---|---|")
    runs = [(name, Combined(members, _rule(name))) for name in args.rules.split(",") if name != "alone"]
    if "alone" in args.rules.split(","):  # each member by itself, for reference
        runs += [(f"alone: {path}", m) for path, m in zip(args.members, members, strict=True)]
    for name, policy in runs:
        env_config = evaluation_env_config({"world": args.world}, policy)
        env = SkidSteerNavEnv(config=env_config)
        controller = make_controller("sac_astar", env_config, policy, navigator)
        records = []
        for spec in make_test_set(env, args.scenario, args.episodes, args.seed):
            env.reset(seed=spec.seed, options=spec.options or None)
            ref = reference_length(env.layout, env_config.robot.circumscribed_radius)[0]
            records.append(run_episode(env, controller, spec, args.scenario, ref).record)
        n = len(records)
        failed = [f"{r.episode} ({r.outcome})" for r in records if r.outcome != "success"]
        print(f"| {name} | {sum(r.outcome == 'success' for r in records) / n:.3f} | "
              f"{sum(r.outcome.startswith('collision') for r in records) / n:.3f} | "
              f"{np.mean([r.spl for r in records]):.3f} | {', '.join(failed) or '-'} |", flush=True)


if __name__ == "__main__":
    main()
