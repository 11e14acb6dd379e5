"""Control steps per second of each sacnav world at 5 and 20 Hz, and through vector envs.

Random actions from a seeded generator, episodes reset as they end (reset time included), the
configurations interleaved round-robin so that machine noise hits them alike; medians over
``--repeats``. Run: ``python benchmarks/env_throughput.py`` (add ``--json FILE`` to save).
``--shield`` also runs each world behind the training-time safety filter (``shield.enabled=true``
with ``+deploy=hybrid``'s filter, as ``nav_restaurant_shielded`` trains), interleaved with the
plain world, for what the filter costs per step.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import gymnasium as gym
import numpy as np

import sacnav  # noqa: F401  (registers the envs)
from sacnav.envs import ENV_IDS


def run_single(env, steps: int, rng: np.random.Generator) -> tuple[float, int]:
    """(steps per second, resets) over ``steps`` control steps."""
    env.reset(seed=int(rng.integers(1 << 31)))
    resets = 0
    start = time.perf_counter()
    for _ in range(steps):
        action = rng.uniform(-5.0, 5.0, 2)
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
            resets += 1
    return steps / (time.perf_counter() - start), resets


def run_vector(vec, steps: int, rng: np.random.Generator) -> float:
    """Environment steps per second (summed over sub-envs); autoreset handles episode ends."""
    vec.reset(seed=int(rng.integers(1 << 31)))
    n = vec.num_envs
    start = time.perf_counter()
    for _ in range(steps // n):
        vec.step(rng.uniform(-5.0, 5.0, (n, 2)))
    return (steps // n) * n / (time.perf_counter() - start)


def make_world(world: str, control_hz: float, shielded: bool) -> gym.Env:
    env = gym.make(ENV_IDS[world], control_hz=control_hz)
    if shielded:
        import dataclasses

        from sacnav.navigation.evaluation import deploy_preset
        from sacnav.training import ShieldedEnv, TrainingShieldConfig

        hybrid = deploy_preset("hybrid").shield  # the filter the hybrid deploys, read from its preset
        keys = {f.name: getattr(hybrid, f.name) for f in dataclasses.fields(hybrid)}
        env = ShieldedEnv(env, TrainingShieldConfig(enabled=True, **keys))
    return env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=4000, help="control steps per measurement")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--worlds", nargs="+", default=list(ENV_IDS))
    parser.add_argument("--rates", nargs="+", type=float, default=[5.0, 20.0])
    parser.add_argument("--vector-envs", type=int, default=4, help="sub-envs of the vector benchmark (0: skip)")
    parser.add_argument("--shield", action="store_true", help="also each world behind the training shield")
    parser.add_argument("--json", help="write the results to this file")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    filters = (False, True) if args.shield else (False,)
    configs = [(w, hz, f) for w in args.worlds for hz in args.rates for f in filters]
    envs = {c: make_world(*c) for c in configs}
    for env in envs.values():  # warm-up
        run_single(env, 200, rng)
    samples: dict = {c: [] for c in configs}
    resets: dict = {c: 0 for c in configs}
    for _ in range(args.repeats):
        for c in configs:
            sps, n_resets = run_single(envs[c], args.steps, rng)
            samples[c].append(sps)
            resets[c] += n_resets

    results = {
        "machine": {"python": platform.python_version(), "processor": platform.processor() or platform.machine(),
                    "cpus": os.cpu_count()},
        "steps": args.steps, "repeats": args.repeats, "single": [], "vector": [],
    }
    print(f"| world | control Hz | filter | steps/s (median of {args.repeats}) | min | max | episodes |")
    print("|---|---|---|---|---|---|---|")
    for c in configs:
        s = samples[c]
        med = statistics.median(s)
        results["single"].append({"world": c[0], "control_hz": c[1], "shield": c[2], "median_sps": med,
                                  "samples": s, "episodes": resets[c]})
        print(f"| {c[0]} | {c[1]:g} | {'yes' if c[2] else 'no'} | {med:,.0f} | {min(s):,.0f} | {max(s):,.0f} | "
              f"{resets[c]} |")

    if args.vector_envs:
        n = args.vector_envs
        make = [lambda: gym.make(ENV_IDS["restaurant"], control_hz=5.0)] * n
        vectors = {"SyncVectorEnv": gym.vector.SyncVectorEnv(make),
                   "AsyncVectorEnv": gym.vector.AsyncVectorEnv(make)}
        print(f"\n| vector env ({n} x restaurant, 5 Hz) | env steps/s (median of {args.repeats}) |")
        print("|---|---|")
        for name, vec in vectors.items():
            run_vector(vec, 200, rng)
            s = [run_vector(vec, args.steps, rng) for _ in range(args.repeats)]
            results["vector"].append({"kind": name, "num_envs": n, "median_sps": statistics.median(s), "samples": s})
            print(f"| {name} | {statistics.median(s):,.0f} |")
            vec.close()

    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
