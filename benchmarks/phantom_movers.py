"""How often the scan tracker calls a static thing moving, and how often it misses a walking person.

The safety filter's people prediction (``shield.predict_moving``) and the motion observation
(``observation.motion``) both take their moving clusters from
:class:`sacnav.navigation.tracking.ClusterTracker`. This drives seeded restaurant episodes (by
default the validation seeds from 3,000,000, apart from the test sets) with the hybrid
(``+deploy=hybrid``'s settings) and the shipped restaurant policy, keeps every step's scan, pose
and the true people, then replays the same scans through a fresh tracker for each setting of
``tracking.confirm``, so all settings see the same scans. Per step it counts

- clusters reported moving; those whose centroid lies within a person's radius + 0.15 m of a
  person are people, the rest phantoms (edges and legs whose visible part changes as the robot
  moves);
- phantoms within ``--near`` m of the robot (where the filter checks them);
- recall: of the people walking (>= the tracker's min_speed) within ``--near`` m and seen by at
  least ``min_points`` rays, the share with a moving cluster on them.

    python benchmarks/phantom_movers.py --episodes 20
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.navigation.controllers import make_controller
from sacnav.navigation.evaluation import deploy_preset, evaluation_env_config, run_episode
from sacnav.navigation.scenarios import make_test_set
from sacnav.navigation.state import ScanGeometry
from sacnav.navigation.tracking import ClusterTracker, TrackingConfig
from sacnav.planning.grid import scan_to_points
from sacnav.policy import load_policy

PERSON_MATCH = 0.15  # m beyond a person's radius that a cluster centroid still counts as on them


def record(args) -> tuple[list[list[tuple]], float, ScanGeometry]:
    """Per episode, per step: (pose, ranges, time, people positions, people velocities)."""
    policy = load_policy(args.checkpoint)
    config = evaluation_env_config(policy.env_raw, policy)
    if args.social:
        config = dataclasses.replace(config, pedestrians=dataclasses.replace(config.pedestrians, model="social_force"))
    env = SkidSteerNavEnv(config=config)
    hybrid = deploy_preset("hybrid")
    episodes: list[list[tuple]] = []
    for spec in make_test_set(env, "standard", args.episodes, args.seed):
        controller = make_controller(hybrid.controller, config, policy, hybrid.navigator, dwa=hybrid.dwa,
                                     shield=hybrid.shield, recovery=hybrid.recovery)
        steps: list[tuple] = []

        def keep(env, _controller, steps=steps) -> None:
            crowd = env.crowd
            steps.append((np.array(env.physics.pose), env.ranges.copy(), env.steps / env.config.control_hz,
                          crowd.position.copy(), crowd.velocity.copy()))

        run_episode(env, controller, spec, "standard", 1.0, on_step=keep)
        episodes.append(steps)
    return episodes, config.pedestrians.radius, ScanGeometry.of(config.lidar)


def replay(episodes, tracking: TrackingConfig, radius: float, scan: ScanGeometry, near: float):
    steps = moving = phantoms = phantoms_near = walkers = found = 0
    for episode in episodes:
        tracker = ClusterTracker(tracking)
        for pose, ranges, time, people, velocities in episode:
            points = scan_to_points(pose, ranges, scan.angles, scan.range_max)
            clusters, _ = tracker.update(points, time)
            steps += 1
            centroids = np.array([c.points.mean(0) for c in clusters]).reshape(-1, 2)
            on_person = np.zeros(len(centroids), bool)
            if len(people) and len(centroids):
                gap = np.hypot(*(centroids[:, None] - people[None]).transpose(2, 0, 1))
                on_person = (gap <= radius + PERSON_MATCH).any(1)
            moving += len(centroids)
            phantoms += int((~on_person).sum())
            if len(centroids):
                close = np.hypot(*(centroids - pose[:2]).T) <= near
                phantoms_near += int((~on_person & close).sum())
            for p, v in zip(people, velocities, strict=True):
                if np.hypot(*v) < tracking.min_speed or np.hypot(*(p - pose[:2])) > near:
                    continue
                rays_on = int((np.hypot(*(points - p).T) <= radius + 0.05).sum()) if len(points) else 0
                if rays_on < tracking.min_points:
                    continue
                walkers += 1
                if len(centroids) and (np.hypot(*(centroids - p).T) <= radius + PERSON_MATCH).any():
                    found += 1
    return {"steps": steps, "moving": moving / steps, "phantoms": phantoms / steps,
            "phantoms_near": phantoms_near / steps, "precision": (moving - phantoms) / max(moving, 1),
            "recall": found / max(walkers, 1), "walkers": walkers}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--checkpoint", default="policies/thesis_5hz_restaurant.npz")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=3_000_000)
    parser.add_argument("--social", action="store_true", help="social-force people instead of random walkers")
    parser.add_argument("--near", type=float, default=2.4, help="m: the filter's reach with a 2 s horizon")
    parser.add_argument("--confirm", default="1,2,3", help="tracking.confirm values to compare")
    parser.add_argument("--agree", type=float, default=TrackingConfig.agree, help="tracking.agree, m/s")
    args = parser.parse_args()
    episodes, radius, scan = record(args)
    people = "social-force people" if args.social else "random walkers"
    print(f"{args.checkpoint}, restaurant with {people}, hybrid, {args.episodes} episodes from seed {args.seed}; "
          f"within {args.near} m; agree {args.agree} m/s")
    print("| tracking.confirm | steps | moving clusters per step | phantoms per step | phantoms within reach "
          "per step | precision | recall of walkers within reach | walker sightings |")
    print("|---|---|---|---|---|---|---|---|")
    for confirm in (int(c) for c in args.confirm.split(",")):
        r = replay(episodes, TrackingConfig(confirm=confirm, agree=args.agree), radius, scan, args.near)
        print(f"| {confirm} | {r['steps']} | {r['moving']:.2f} | {r['phantoms']:.2f} | {r['phantoms_near']:.2f} "
              f"| {r['precision']:.2f} | {r['recall']:.2f} | {r['walkers']} |")


if __name__ == "__main__":
    main()
