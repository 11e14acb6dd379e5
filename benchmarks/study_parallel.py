"""Two runs side by side with one torch thread each, or one after the other with two threads?

Times the same two seeded training runs (two_rooms at 5 Hz, the thesis SAC, ``--steps`` env steps
each, no evaluation) launched as one Hydra multirun both ways:

- ``joblib``: ``hydra/launcher=joblib hydra.launcher.n_jobs=2 threads=1`` (the study's default);
- ``basic``: ``hydra/launcher=basic threads=2`` (one run at a time).

    python benchmarks/study_parallel.py --steps 4000 --repeats 2

Run it on a quiet machine: it measures the machine, nothing else may train meanwhile.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODES = {"joblib": ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "threads=1"],
         "basic": ["hydra/launcher=basic", "threads=2"]}


def timed(mode: str, steps: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "sacnav.train", "-m", "+experiment=action_freq_5hz", "seed=0,1",
               f"total_steps={steps}", "eval.every=0", "eval.episodes=0", "logging.progress=false",
               "logging.tensorboard=false", f"hydra.sweep.dir={tmp}", *MODES[mode]]
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
        return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=4000)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    from sacnav.provenance import cpu_model

    times: dict[str, list[float]] = {m: [] for m in MODES}
    for _ in range(args.repeats):
        for mode in MODES:  # interleaved, so that drifts of the machine hit both
            times[mode].append(timed(mode, args.steps))
    print(f"CPU: {cpu_model()}; 2 runs x {args.steps} env steps (two_rooms 5 Hz, thesis SAC), "
          f"median of {args.repeats}")
    print("| launcher | wall time for both runs (s) | env steps/s, both runs together |")
    print("|---|---|---|")
    for mode, t in times.items():
        med = statistics.median(t)
        print(f"| {mode} ({' '.join(MODES[mode])}) | {med:.1f} | {2 * args.steps / med:.0f} |")
    print(f"joblib / basic throughput: {statistics.median(times['basic']) / statistics.median(times['joblib']):.2f}x")


if __name__ == "__main__":
    main()
