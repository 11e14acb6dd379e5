"""Kill soak: one seeded, deterministic training run SIGKILLed at random moments and resumed each
time must end exactly as the same run left alone.

    .venv/bin/python benchmarks/kill_soak.py                  # 10 kills, seed 0, in a temporary dir
    .venv/bin/python benchmarks/kill_soak.py --kills 20 --seed 3 --dir /tmp/soak --keep

Every attempt runs ``python -m sacnav.train ... resume=auto`` in one run directory. The kill moments
are drawn from ``--seed``: during a gradient update (the n-th update of the attempt), during an
evaluation (the n-th evaluation env step), during a checkpoint write (the n-th checkpoint of the
attempt, after a drawn share of its bytes reached the temporary file), and at a drawn wall-clock
time after the launch (anything: start-up, log truncation, training). The first three kill the
process from inside with ``os.kill(os.getpid(), SIGKILL)`` at exactly that point, so nothing
(no ``finally``, no flush) runs afterwards; the last one is sent by this script. Optionally a
last kill comes after the final checkpoint, before the run writes its hyperparameter summary.

At the end the run directory is compared with an uninterrupted run's: every tensor and value of
``checkpoints/last.pt`` and ``best.pt`` (networks, optimiser, replay buffer, random generator
states, counters), every row of ``train.csv`` and ``eval.csv`` (all but the wall-clock column),
and every TensorBoard scalar as TensorBoard reads it (tag, step, value; values of the
``time/`` tags differ and only their steps are compared), each row and step exactly once. Exit
status 0 when all match.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]

# The empty world with short episodes and small networks: many episode ends, checkpoints and
# evaluations per second of CPU.
CONFIG = ["env=empty", "env.task.max_episode_steps=60", "agent.hidden=[64,64]", "agent.learning_starts=200",
          "agent.batch_size=64", "agent.buffer_size=5000", "checkpoint_every=150", "eval.every=400",
          "eval.episodes=3", "logging.log_every=50", "logging.progress=false", "deterministic=true", "threads=1"]


# ---------------------------------------------------------------------- the child: a run that dies
def _install_kill(spec: str) -> None:
    """Arrange for this process to SIGKILL itself at the moment ``spec`` names."""
    kind, *args = spec.split(":")
    n = int(args[0])
    die = lambda: os.kill(os.getpid(), signal.SIGKILL)  # noqa: E731
    count = [0]
    if kind == "update":
        from sacnav.agents.sac import SAC

        update = SAC.update

        def counted_update(self, batch):
            count[0] += 1
            if count[0] == n:
                die()
            return update(self, batch)

        SAC.update = counted_update
    elif kind == "eval":
        from sacnav.envs.nav_env import SkidSteerNavEnv
        from sacnav.training import Workspace

        evaluate, step = Workspace.evaluate, SkidSteerNavEnv.step
        in_eval = [False]

        def evaluating(self):
            in_eval[0] = True
            try:
                return evaluate(self)
            finally:
                in_eval[0] = False

        def counted_step(self, action):
            if in_eval[0]:
                count[0] += 1
                if count[0] == n:
                    die()
            return step(self, action)

        Workspace.evaluate, SkidSteerNavEnv.step = evaluating, counted_step
    elif kind == "checkpoint":
        import io

        import torch

        import sacnav.training.checkpoint as ckpt

        share = float(args[1])
        save = torch.save

        def partial_save(obj, f, *a, **k):
            count[0] += 1
            if count[0] != n:
                return save(obj, f, *a, **k)
            buf = io.BytesIO()
            save(obj, buf, *a, **k)
            data = buf.getvalue()
            f.write(data[: int(len(data) * share)])
            f.flush()
            os.fsync(f.fileno())
            die()

        ckpt.torch.save = partial_save
    elif kind == "finish":
        from sacnav.training.logger import Logger

        def dead_hparams(self, params, metrics):
            die()

        Logger.hparams = dead_hparams
    else:
        raise ValueError(f"unknown kill point {spec!r}")


def _child(spec: str | None, overrides: list[str]) -> None:
    import runpy

    if spec:
        _install_kill(spec)
    # As ``python -m sacnav.train``: run as __main__, so that Hydra finds conf/ beside the package.
    sys.argv = ["sacnav.train", *overrides]
    runpy.run_module("sacnav.train", run_name="__main__", alter_sys=True)


# ---------------------------------------------------------------------- the driver
def _launch(run_dir: Path, spec: str | None, total_steps: int, seed: int, delay: float | None = None) -> int:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", spec or "", "--",
           f"hydra.run.dir={run_dir}", *CONFIG, f"total_steps={total_steps}", f"seed={seed}", "resume=auto"]
    with (run_dir.parent / f"{run_dir.name}.log").open("a") as log:
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=log)
        try:
            proc.wait(timeout=delay)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
    return proc.returncode


def draw_kills(rng: random.Random, kills: int) -> list[str]:
    """``kills`` kill points, the four kinds in turn (shuffled), each with a drawn moment."""
    kinds = [["update", "eval", "checkpoint", "time"][i % 4] for i in range(kills)]
    rng.shuffle(kinds)
    out = []
    for kind in kinds:
        if kind == "update":
            out.append(f"update:{rng.randint(1, 400)}")
        elif kind == "eval":
            out.append(f"eval:{rng.randint(1, 180)}")
        elif kind == "checkpoint":
            out.append(f"checkpoint:{rng.randint(1, 3)}:{rng.uniform(0.05, 0.95):.2f}")
        else:
            out.append(f"time:{rng.uniform(1.0, 15.0):.1f}")
    return out


def soak(workdir: Path, kills: list[str], kill_at_finish: bool = True, total_steps: int = 3000,
         seed: int = 0) -> dict[str, Any]:
    """Run the straight and the killed run in ``workdir``; return what happened and what differs."""
    workdir = Path(workdir)
    straight, killed = workdir / "straight", workdir / "killed"
    for d in (straight, killed):
        d.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if _launch(straight, None, total_steps, seed) != 0:
        raise RuntimeError(f"the uninterrupted run failed; see {workdir / 'straight.log'}")
    straight_s = time.perf_counter() - t0

    events: list[dict[str, Any]] = []
    plan = [*kills, "finish:1"] if kill_at_finish else list(kills)
    t0 = time.perf_counter()
    for spec in plan:
        before = _checkpoint_step(killed)
        if spec.startswith("time:"):
            rc = _launch(killed, None, total_steps, seed, delay=float(spec.split(":")[1]))
        else:
            rc = _launch(killed, spec, total_steps, seed)
        events.append({"kill": spec, "killed": rc == -signal.SIGKILL, "returncode": rc,
                       "resumed_from": before, "checkpoint_after": _checkpoint_step(killed)})
        if rc == 0:
            break  # the run finished before this kill point came
        if rc != -signal.SIGKILL:
            raise RuntimeError(f"attempt {spec} failed with status {rc}; see {workdir / 'killed.log'}")
    attempts = 0
    while True:  # resume until finished
        attempts += 1
        rc = _launch(killed, None, total_steps, seed)
        if rc == 0:
            break
        if attempts > 3:
            raise RuntimeError(f"the last resume failed with status {rc}; see {workdir / 'killed.log'}")
    killed_s = time.perf_counter() - t0
    return {"kills": events, "kills_done": sum(e["killed"] for e in events), "straight_s": round(straight_s, 1),
            "killed_s": round(killed_s, 1), "mismatches": compare(straight, killed),
            "rows": {n: len(_rows(straight / n)) for n in ("train.csv", "eval.csv")},
            "scalars": sum(len(v) for v in _scalars(straight).values())}


def _checkpoint_step(run_dir: Path) -> int | None:
    from sacnav.training.checkpoint import CheckpointError, load_checkpoint

    try:
        return int(load_checkpoint(run_dir / "checkpoints" / "last.pt")["counters"]["step"])
    except CheckpointError:
        return None


# ---------------------------------------------------------------------- comparison
def _same(a: Any, b: Any, where: str, out: list[str]) -> None:
    import torch

    if isinstance(a, torch.Tensor):
        if not (isinstance(b, torch.Tensor) and a.dtype == b.dtype and a.shape == b.shape and torch.equal(a, b)):
            out.append(f"{where}: tensors differ")
    elif isinstance(a, dict):
        if not isinstance(b, dict) or set(a) != set(b):
            out.append(f"{where}: keys differ")
            return
        for k in a:
            _same(a[k], b[k], f"{where}/{k}", out)
    elif isinstance(a, (list, tuple)):
        if not isinstance(b, (list, tuple)) or len(a) != len(b):
            out.append(f"{where}: lengths differ")
            return
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]", out)
    elif a != b and not (a != a and b != b):  # NaN equals NaN here
        out.append(f"{where}: {a!r} != {b!r}")


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return [{k: v for k, v in r.items() if k != "wall_time"} for r in csv.DictReader(f)]


def _scalars(run_dir: Path) -> dict[str, list[tuple[int, float]]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir / "tb"), size_guidance={"scalars": 0, "tensors": 0})
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


def compare(straight: Path, killed: Path) -> list[str]:
    """Every difference between the two run directories (empty: identical)."""
    from sacnav.training.checkpoint import load_checkpoint

    out: list[str] = []
    for name in ("last.pt", "best.pt"):
        _same(load_checkpoint(straight / "checkpoints" / name), load_checkpoint(killed / "checkpoints" / name),
              name, out)
    leftovers = [p.name for p in (killed / "checkpoints").iterdir() if p.name not in ("last.pt", "best.pt")]
    if leftovers:
        out.append(f"checkpoints/: files left behind {leftovers}")
    for name in ("train.csv", "eval.csv"):
        a, b = _rows(straight / name), _rows(killed / name)
        steps = [r["step"] for r in b]
        if len(set(steps)) != len(steps):
            out.append(f"{name}: duplicated steps")
        if a != b:
            out.append(f"{name}: {len(a)} rows uninterrupted, {len(b)} after the kills, or values differ")
    sa, sb = _scalars(straight), _scalars(killed)
    if set(sa) != set(sb):
        out.append(f"tensorboard: tags differ {sorted(set(sa) ^ set(sb))}")
    for tag in sorted(set(sa) & set(sb)):
        steps = [s for s, _ in sb[tag]]
        if len(set(steps)) != len(steps):
            out.append(f"tensorboard {tag}: duplicated steps")
        if tag.startswith("time/"):
            if [s for s, _ in sa[tag]] != steps:
                out.append(f"tensorboard {tag}: steps differ")
        elif sa[tag] != sb[tag]:
            out.append(f"tensorboard {tag}: {len(sa[tag])} events uninterrupted, {len(sb[tag])} after the kills, "
                       f"or values differ")
    hp = list((killed / "tb" / "hparams").glob("events.out.tfevents.*"))
    if len(hp) != 1:
        out.append(f"tensorboard hparams: {len(hp)} event files")
    return out


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        spec, overrides = sys.argv[2], sys.argv[sys.argv.index("--") + 1:]
        _child(spec or None, overrides)
        return
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--kills", type=int, default=10, help="random kills (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the kill moments and of the run")
    parser.add_argument("--total-steps", type=int, default=3000)
    parser.add_argument("--no-finish-kill", action="store_true", help="no extra kill after the final checkpoint")
    parser.add_argument("--dir", type=Path, default=None, help="work directory (default: a temporary one)")
    parser.add_argument("--keep", action="store_true", help="keep the work directory")
    args = parser.parse_args()
    workdir = args.dir or Path(tempfile.mkdtemp(prefix="kill_soak_"))
    kills = draw_kills(random.Random(args.seed), args.kills)
    report = soak(workdir, kills, not args.no_finish_kill, args.total_steps, args.seed)
    report["workdir"] = str(workdir)
    print(json.dumps(report, indent=2))
    if not args.keep and args.dir is None:
        import shutil

        shutil.rmtree(workdir, ignore_errors=True)
    sys.exit(0 if not report["mismatches"] and report["kills_done"] >= args.kills else 1)


if __name__ == "__main__":
    main()
