"""Per-observation inference time of an exported policy: torch, onnxruntime and the numpy forward pass.

The robot runs one forward pass per control period (0.2 s at 5 Hz); this measures what that costs
on the machine at hand for each of the three ways sacnav can run a policy.

    python benchmarks/policy_inference.py CHECKPOINT [--calls 2000] [--repeats 5]

Writes the ONNX and npz exports of CHECKPOINT to a temporary directory, then times single
observations (batch 1) through each runtime in interleaved blocks; prints the median block's
microseconds per call.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint")
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    import torch

    from sacnav.policy import load_policy, member_paths
    from sacnav.robot.exported import load_exported

    torch.set_num_threads(1)
    tmp = Path(tempfile.mkdtemp())
    for fmt in ("onnx", "npz"):
        subprocess.run([sys.executable, "-m", "sacnav.export", f"checkpoint={args.checkpoint}", f"format={fmt}",
                        f"out={tmp / ('policy.' + fmt)}"], cwd=ROOT, check=True)
    # load_policy reads a checkpoint with torch, but an exported .npz (or an ensemble of them) with numpy.
    own = "load_policy (numpy)" if all(p.suffix == ".npz" for p in member_paths(args.checkpoint)) \
        else "load_policy (torch)"
    runtimes = {own: load_policy(args.checkpoint), "onnxruntime": load_exported(tmp / "policy.onnx"),
                "numpy": load_exported(tmp / "policy.npz")}
    obs = np.random.default_rng(0).normal(size=(args.calls, runtimes[own].obs_dim)).astype(np.float32)
    times: dict[str, list[float]] = {name: [] for name in runtimes}
    for policy in runtimes.values():  # warm-up
        for o in obs[:50]:
            policy(o)
    for _ in range(args.repeats):
        for name, policy in runtimes.items():
            t = time.perf_counter()
            for o in obs:
                policy(o)
            times[name].append((time.perf_counter() - t) / args.calls * 1e6)
    print("| runtime | us per observation (median of blocks) | min | max |")
    print("|---|---|---|---|")
    for name, ts in times.items():
        print(f"| {name} | {statistics.median(ts):.1f} | {min(ts):.1f} | {max(ts):.1f} |")


if __name__ == "__main__":
    main()
