"""Does it learn? Success on held-out layouts against environment steps, over several seeds.

Runs the real training command once per seed (``python -m sacnav.train +experiment=... seed=S``),
each run evaluating the deterministic policy on the same held-out episodes (fixed seeds, so every
run and every checkpoint faces the same layouts, starts and goals), then tabulates the curves.

    python benchmarks/learning.py                                   # thesis: two_rooms at 5 Hz
    python benchmarks/learning.py --experiment action_freq_20hz
    python benchmarks/learning.py --gym Pendulum-v1 --steps 20000 --eval-every 2000 --eval-episodes 10

Results go to ``--out`` (default ``benchmarks/results/<name>``): one run directory per seed and a
``summary.json``. Each run can be resumed after a crash by running the same command again.
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_seed(args, seed: int, run_dir: Path) -> list[dict]:
    overrides = [f"seed={seed}", f"total_steps={args.steps}", f"eval.every={args.eval_every}",
                 f"eval.episodes={args.eval_episodes}", f"hydra.run.dir={run_dir}", "logging.progress=false",
                 *args.override]
    if args.gym:
        overrides += ["env=gym", f"env.id={args.gym}"]
    else:
        overrides.insert(0, f"+experiment={args.experiment}")
    if (run_dir / "checkpoints" / "last.pt").exists():
        overrides.append("resume=true")
    done = run_dir / "eval.csv"
    if done.exists():
        rows = list(csv.DictReader(done.open()))
        if rows and int(rows[-1]["step"]) >= args.steps:
            return rows
    cmd = [sys.executable, "-m", "sacnav.train", *overrides]
    print(" ".join(cmd[1:]), flush=True)
    subprocess.run(cmd, cwd=ROOT, check=True)
    return list(csv.DictReader(done.open()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiment", default="action_freq_5hz")
    parser.add_argument("--gym", help="train on this Gymnasium env id instead of a sacnav experiment")
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--steps", type=int, default=80_000, help="env steps per run (thesis: ~100 episodes)")
    parser.add_argument("--eval-every", type=int, default=20_000)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--override", nargs="*", default=[], help="extra Hydra overrides for every run")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    name = args.gym or args.experiment
    out = args.out or ROOT / "benchmarks" / "results" / name
    out.mkdir(parents=True, exist_ok=True)

    curves = {seed: run_seed(args, seed, out / f"seed{seed}") for seed in args.seeds}
    metric = "return" if args.gym else "success_rate"

    def milestone(step: int) -> int:
        # Evaluations run at the first episode end past each multiple of eval_every.
        return step if step >= args.steps else (step // args.eval_every) * args.eval_every

    for rows in curves.values():
        for r in rows:
            r["milestone"] = milestone(int(r["step"]))
    steps = sorted({r["milestone"] for rows in curves.values() for r in rows})
    table = []
    print(f"\n{name}: {metric} of the deterministic policy on {args.eval_episodes} held-out episodes")
    print("| env steps (evaluated at the next episode end) | " + " | ".join(f"seed {s}" for s in args.seeds)
          + " | median |")
    print("|---" * (len(args.seeds) + 2) + "|")
    for step in steps:
        values = []
        for seed in args.seeds:
            match = [float(r[metric]) for r in curves[seed] if r["milestone"] == step]
            values.append(match[0] if match else None)
        known = [v for v in values if v is not None]
        med = statistics.median(known) if known else None
        table.append({"step": step, "values": values, "median": med})
        cells = " | ".join("-" if v is None else f"{v:.3g}" for v in values)
        print(f"| {step} | {cells} | {'-' if med is None else f'{med:.3g}'} |")
    episodes = {}
    for seed in args.seeds:
        train_rows = list(csv.DictReader((out / f"seed{seed}" / "train.csv").open()))
        episodes[seed] = len(train_rows)
    print("training episodes per run: " + ", ".join(f"seed {s}: {n}" for s, n in episodes.items()))
    with (out / "summary.json").open("w") as f:
        json.dump({"name": name, "metric": metric, "args": {k: str(v) for k, v in vars(args).items()},
                   "table": table, "episodes": episodes}, f, indent=2)


if __name__ == "__main__":
    main()
