"""Gradient updates per second of the thesis-sized SAC under the speed options we tried.

Variants, timed in interleaved blocks on the same filled buffer: eager fp32; eager with
``torch.set_float32_matmul_precision("medium")`` (bf16 matrix products, fp32 tensors); bfloat16
autocast around the whole update; ``torch.compile`` of the update. Medians over ``--repeats``.

    python benchmarks/sac_update_variants.py
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

from sacnav.agents.replay import ReplayBuffer
from sacnav.agents.sac import SAC, SACConfig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--updates", type=int, default=200, help="updates per timed block")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--no-compile", action="store_true", help="skip torch.compile (slow to build)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    obs_dim, act_dim = 104, 2  # the thesis observation (4 frames of 26) and action
    buf = ReplayBuffer(50_000, obs_dim, act_dim)
    for _ in range(10_000):
        buf.add(rng.normal(size=obs_dim), rng.uniform(-1, 1, act_dim), rng.normal(), rng.normal(size=obs_dim),
                False, False)
    agent = SAC(obs_dim, act_dim, -5 * np.ones(act_dim), 5 * np.ones(act_dim), SACConfig())

    def eager():
        return agent.update(buf.sample(128))

    def autocast():
        with torch.autocast("cpu", dtype=torch.bfloat16):
            return agent.update(buf.sample(128))

    variants = {"fp32 (highest)": ("highest", eager), "matmul precision medium": ("medium", eager),
                "bf16 autocast": ("highest", autocast)}
    if not args.no_compile:
        compiled = torch.compile(agent.update)
        t = time.perf_counter()
        compiled(buf.sample(128))
        print(f"torch.compile build: {time.perf_counter() - t:.0f} s")
        variants["torch.compile"] = ("highest", lambda: compiled(buf.sample(128)))

    results: dict[str, list[float]] = {k: [] for k in variants}
    for _ in range(args.repeats):
        for name, (precision, fn) in variants.items():
            torch.set_float32_matmul_precision(precision)
            for _ in range(10):
                fn()
            t = time.perf_counter()
            for _ in range(args.updates):
                fn()
            results[name].append(args.updates / (time.perf_counter() - t))
    base = statistics.median(results["fp32 (highest)"])
    print(f"| variant | updates/s (median of {args.repeats}) | vs fp32 |")
    print("|---|---|---|")
    for name, values in results.items():
        print(f"| {name} | {statistics.median(values):.1f} | {statistics.median(values) / base:.2f} |")


if __name__ == "__main__":
    main()
