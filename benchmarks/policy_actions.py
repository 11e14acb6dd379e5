"""How hard a policy drives: its raw actions under ``sac_astar``, binned by the nearest scan range.

Runs a coupled-action policy with A* via-points on seeded episodes (by default the validation seeds
from 3,000,000, apart from the test sets) and records each step's deterministic action before it
becomes wheel speeds. For coupled actions the forward speed is ``wheel_radius * A1`` while neither
wheel saturates, so ``|A1| / max_wheel_speed`` is the share of the top speed the policy asks
for; the table bins it by the nearest lidar range of the step (m).

    python benchmarks/policy_actions.py --checkpoint policies/thesis_5hz_restaurant.npz --episodes 20
"""

from __future__ import annotations

import argparse
from collections import Counter
from itertools import pairwise

import numpy as np

from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.navigation.controllers import make_controller
from sacnav.navigation.evaluation import evaluation_env_config, run_episode
from sacnav.navigation.navigator import NavigatorConfig
from sacnav.navigation.scenarios import make_test_set
from sacnav.policy import load_policy
from sacnav.sim.kinematics import action_to_wheels

BINS = (0.0, 0.5, 1.0, 2.0, np.inf)  # m, nearest scan range


class RecordingPolicy:
    """The policy, with every action it returns kept beside the nearest range of that step's scan."""

    def __init__(self, policy, env: SkidSteerNavEnv):
        self.inner, self.env = policy, env
        self.actions: list[np.ndarray] = []
        self.nearest: list[float] = []

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        action = self.inner(obs)
        self.actions.append(np.array(action, dtype=np.float64))
        self.nearest.append(float(self.env.ranges.min()))
        return action


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--checkpoint", required=True)
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=3_000_000)
    parser.add_argument("--via-spacing", type=float, default=0.5, help="m (the benchmark claims' 0.5)")
    parser.add_argument("--reach-radius", type=float, default=0.25, help="m")
    args = parser.parse_args()
    policy = load_policy(args.checkpoint)
    if policy.env_config is None or policy.env_config.action.mode != "coupled":
        raise SystemExit(f"{args.checkpoint}: the table reads A1 as the forward command, which needs a "
                         "coupled-action policy trained in a sacnav world")
    config = evaluation_env_config(policy.env_raw, policy)
    env = SkidSteerNavEnv(config=config)
    controller = make_controller("sac_astar", config, policy,
                                 NavigatorConfig(via_spacing=args.via_spacing, reach_radius=args.reach_radius))
    recorder = RecordingPolicy(controller.policy, env)
    controller.policy = recorder
    outcomes: Counter[str] = Counter()
    starts = []  # index of each episode's first action
    for spec in make_test_set(env, "standard", args.episodes, args.seed):
        starts.append(len(recorder.actions))
        outcomes[run_episode(env, controller, spec, "standard", 1.0).record.outcome] += 1
    limit = config.robot.max_wheel_speed
    # Clipped as the env clips them: with action.headroom > 1 an action beyond the limit drives as it.
    actions, nearest = np.clip(np.array(recorder.actions), -limit, limit), np.array(recorder.nearest)
    print(f"{args.checkpoint}, {config.world}, {args.episodes} episodes from seed {args.seed}: "
          f"{dict(outcomes)}; {len(actions)} policy steps")
    print("| nearest range (m) | steps | median abs(A1) / limit | mean abs(A1) / limit | share at the limit (>= 0.98) "
          "| mean abs(A2) / limit | share of steps reversing (A1 < 0) |")
    print("|---|---|---|---|---|---|---|")
    for lo, hi in pairwise(BINS):
        sel = (nearest >= lo) & (nearest < hi)
        if not sel.any():
            continue
        a1, a2 = actions[sel, 0] / limit, actions[sel, 1] / limit
        print(f"| {lo:.1f}-{hi:.1f} | {sel.sum()} | {np.median(np.abs(a1)):.2f} | {np.abs(a1).mean():.2f} "
              f"| {np.mean(np.abs(a1) >= 0.98):.2f} | {np.abs(a2).mean():.2f} | {np.mean(a1 < 0):.2f} |")
    # A sign change counts only within an episode, and only between turns of at least 0.1 L.
    same_episode = np.ones(len(actions), dtype=bool)
    same_episode[starts] = False
    a2 = actions[:, 1]
    flips = same_episode[1:] & (np.sign(a2[1:]) != np.sign(a2[:-1])) & (np.abs(a2[1:]) >= 0.1 * limit) \
        & (np.abs(a2[:-1]) >= 0.1 * limit)
    wheels = np.array([action_to_wheels(a, "coupled", limit) for a in actions])
    radius = config.robot.wheel_radius
    print()
    print("| steps | mean abs(A2) / limit | share of steps A2 changes sign (both >= 0.1 limit) | median forward "
          "speed of the wheels (m/s) | median r A1 (m/s) | top speed r L (m/s) |")
    print("|---|---|---|---|---|---|")
    print(f"| {len(actions)} | {np.abs(a2).mean() / limit:.2f} | {flips.sum() / max(same_episode.sum(), 1):.2f} "
          f"| {np.median(radius * wheels.mean(axis=1)):.3f} | {np.median(radius * actions[:, 0]):.3f} "
          f"| {radius * limit:.3f} |")


if __name__ == "__main__":
    main()
