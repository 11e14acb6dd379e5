"""The runs of a study on disk: which are done, which to (re)launch, and how.

A training run ``results/<study>/<claim>/<arm>/seed<k>/`` is *complete* when its ``eval.csv``
reaches the claim's budget and ``actor.npz`` (the best actor, in the exporter's numpy format) is
there; anything else in the folder is a *partial* run, which the next launch continues from its
last checkpoint (``resume=auto``) or, without one, starts again. Complete runs are never re-run.

Runs are launched as Hydra multiruns of ``python -m sacnav.train`` (``+arm=<study>/<claim>/<arm>``
swept over arms and seeds) with whatever Hydra launcher is asked for: ``joblib`` runs jobs side by
side on this machine, ``submitit_local`` / ``submitit_slurm`` / ``ray`` hand them to those engines.
:class:`RecordRun`, a Hydra callback, writes ``actor.npz`` (and ``weights.pt`` where another claim
starts from the run) in the job's own process as soon as that job ends, so each finished run can
be committed while the rest go on. What is committed of a run (config, CSVs, ``run_info.json``,
``actor.npz``, ``weights.pt``) and what is not (checkpoints with replay buffers, TensorBoard
events, logs) is set in ``.gitignore``.
"""

from __future__ import annotations

import csv
import shutil
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback

from sacnav.study.spec import Claim, Study, split_arm

ROOT = Path(__file__).resolve().parents[2]
# Measured here (AMD EPYC, 2 jobs of 1 torch thread side by side): ~63 env steps/s per job for
# 5 Hz two_rooms training; evaluations add about a fifth. Used only until a study has runs of
# its own to time.
DEFAULT_STEPS_PER_SECOND = 50.0


@dataclass
class RunStatus:
    claim: str
    arm: str  # arm key "<claim>/<arm>"
    seed: int
    path: Path
    state: str  # "complete", "partial", "missing"
    last_eval_step: int = 0

    @property
    def label(self) -> str:
        return f"{self.arm}/seed{self.seed}"


def run_dir(results: Path, study: Study, arm: str, seed: int) -> Path:
    owner, key = split_arm(arm, study.name)
    return results / owner / key / f"seed{seed}"


def last_eval_step(path: Path) -> int:
    try:
        with (path / "eval.csv").open(newline="") as f:
            rows = list(csv.DictReader(f))
    except FileNotFoundError:
        return 0
    return int(float(rows[-1]["step"])) if rows else 0


def run_status(results: Path, study: Study, claim: Claim, arm: str, seed: int) -> RunStatus:
    path = run_dir(results, study, arm, seed)
    step = last_eval_step(path)
    if step >= claim.budget and (path / "actor.npz").exists():
        state = "complete"
    elif path.exists() and any(path.iterdir()):
        state = "partial"
    else:
        state = "missing"
    return RunStatus(claim.key, arm, seed, path, state, step)


def missing_inputs(results: Path, study: Study, claim: Claim, arms: list[str], seeds: list[int]) -> list[Path]:
    """The ``weights.pt`` files that runs of ``arms`` start from and that do not exist yet."""
    return [run_dir(results, study, claim.starts_from[arm], s) / "weights.pt" for arm in arms
            if arm in claim.starts_from for s in seeds
            if not (run_dir(results, study, claim.starts_from[arm], s) / "weights.pt").exists()]


def training_overrides(study: Study, claim: Claim, threads: int) -> list[str]:
    return [f"total_steps={claim.budget}", f"eval.every={claim.eval_every}", f"eval.episodes={study.eval_episodes}",
            f"eval.seed={study.eval_seed}", "eval.keep_weights=true", f"threads={threads}", "logging.progress=false",
            "resume=auto"]


def sweep_command(study: Study, claim: Claim, arms: list[str], seeds: list[int], results: Path, launcher: str,
                  jobs: int, threads: int, extra: Sequence[str] = ()) -> list[str]:
    """The Hydra multirun that trains ``arms`` x ``seeds`` of ``claim`` into ``results``."""
    keep = ",".join(study.arm_config(a) for a in sorted(study.kept_weights))
    cmd = [sys.executable, "-m", "sacnav.train", "-m",
           "+arm=" + ",".join(study.arm_config(a) for a in arms),
           "seed=" + ",".join(str(s) for s in seeds),
           *training_overrides(study, claim, threads),
           f"hydra/launcher={launcher}",
           f"hydra.sweep.dir={results.resolve()}",
           "hydra.sweep.subdir=${hydra:runtime.choices.arm}/seed${seed}",
           "+hydra.callbacks.record_run._target_=sacnav.study.runs.RecordRun",
           f"+hydra.callbacks.record_run.keep_weights=[{keep}]"]
    if launcher == "joblib":
        cmd.append(f"hydra.launcher.n_jobs={jobs}")
    return [*cmd, *extra]


def sweeps(statuses: list[RunStatus]) -> list[tuple[list[str], list[int]]]:
    """Group unfinished runs into as few (arms, seeds) products as cover exactly them."""
    by_arm: dict[str, set[int]] = {}
    for s in statuses:
        if s.state != "complete":
            by_arm.setdefault(s.arm, set()).add(s.seed)
    groups: dict[tuple[int, ...], list[str]] = {}
    for arm, seeds in by_arm.items():
        groups.setdefault(tuple(sorted(seeds)), []).append(arm)
    return [(arms, list(seeds)) for seeds, arms in groups.items()]


def clean_partial(status: RunStatus) -> None:
    """A partial run without a checkpoint is started again from nothing."""
    if status.state == "partial" and not (status.path / "checkpoints" / "last.pt").exists():
        shutil.rmtree(status.path)


def launch(cmd: list[str], log: Path) -> int:
    log.parent.mkdir(parents=True, exist_ok=True)
    with log.open("a") as f:
        f.write(f"\n# {time.strftime('%Y-%m-%d %H:%M:%S')} {' '.join(cmd[1:])}\n")
        f.flush()
        return subprocess.run(cmd, cwd=ROOT, stdout=f, stderr=subprocess.STDOUT).returncode


def write_weights(checkpoint: Path, out: Path) -> Path:
    """The networks of a training checkpoint without optimiser state or replay buffer: what
    ``init_from`` and :func:`sacnav.policy.load_policy` read, small enough for git."""
    from sacnav.training.checkpoint import load_checkpoint, networks_only, save_checkpoint

    return save_checkpoint(networks_only(load_checkpoint(checkpoint)), out)


def record_run(path: Path, keep_weights: bool) -> None:
    """``actor.npz`` (and ``weights.pt``) from the run's best checkpoint."""
    from sacnav.export import export

    best = path / "checkpoints" / "best.pt"
    if keep_weights:
        write_weights(best, path / "weights.pt")
    export(best, "npz", path / "actor.npz")


class RecordRun(Callback):
    """Hydra callback: after each completed training job, record its compact results."""

    def __init__(self, keep_weights: list[str] | None = None):
        self.keep = set(keep_weights or [])

    def on_job_end(self, config: Any, job_return: Any, **kwargs: Any) -> None:
        from hydra.core.hydra_config import HydraConfig
        from hydra.core.utils import JobStatus

        if job_return.status != JobStatus.COMPLETED:
            return
        hc = HydraConfig.get()
        arm = hc.runtime.choices.get("arm")
        record_run(Path(hc.runtime.output_dir), keep_weights=arm in self.keep)


def _seconds_per_step(paths: Sequence[Path]) -> list[float]:
    import json

    rates = []
    for path in paths:
        info = path / "run_info.json"
        if info.exists():
            data = json.loads(info.read_text())
            if data.get("wall_s") and data.get("steps"):
                rates.append(data["wall_s"] / data["steps"])
    return rates


def estimated_run_seconds(results: Path, study: Study, claim: Claim, statuses: list[RunStatus]) -> list[float]:
    """Wall time each unfinished run of ``statuses`` needs (s), at the median seconds per env step
    of this claim's finished runs; before the claim has any, of the whole study's finished runs
    (the SAC update, not the world, dominates a step), else :data:`DEFAULT_STEPS_PER_SECOND`."""
    import statistics

    rates = _seconds_per_step([s.path for s in statuses if s.state == "complete"])
    if not rates:
        rates = _seconds_per_step([p.parent for p in (results / study.name).glob("*/*/seed*/run_info.json")])
    rate = statistics.median(rates) if rates else 1.0 / DEFAULT_STEPS_PER_SECOND
    return [rate * (claim.budget - min(s.last_eval_step, claim.budget)) for s in statuses if s.state != "complete"]


def makespan(seconds: Sequence[float], jobs: int) -> float:
    """Wall time (s) of runs taking ``seconds`` each with ``jobs`` side by side, each run started
    in the first free slot, longest first (one run takes its own time, however many jobs)."""
    slots = [0.0] * max(jobs, 1)
    for s in sorted(seconds, reverse=True):
        slots[slots.index(min(slots))] += s
    return max(slots)
