"""Claims measured by ``python -m sacnav.evaluate`` on trained policies (e.g. the thesis's Fig. 4.13).

Each seed's policy (the ``actor.npz`` of that seed's run of ``claim.policies``, the file the robot
would run) drives the claim's controllers on the same seeded test sets into
``results/<study>/<claim>/seed<k>/``, one evaluation per scenario merged into one folder; the
reference controllers, which use no policy, run once into ``results/<study>/<claim>/references/``.
An evaluation is complete when its ``summary.json`` holds every controller for every scenario.
"""

from __future__ import annotations

import json
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path

from sacnav.study.runs import launch, run_dir
from sacnav.study.spec import Claim, Study


@dataclass
class EvaluationStatus:
    label: str
    path: Path
    controllers: list[str]
    policy: Path | None
    missing: list[str]  # scenarios still to evaluate
    state: str  # "complete", "missing", "blocked" (its policy, or the file of its critics, is not there yet)
    critic: Path | None = None  # the run's file holding the critics (claim.critic)


def recorded_commits(path: Path, scenarios: list[str]) -> set[str]:
    """The short commits that wrote the ``summary.json`` entries of ``scenarios`` in ``path``
    (empty where none is recorded)."""
    summary = path / "summary.json"
    if not summary.exists():
        return set()
    commits = {e.get("code", {}).get("commit", "")[:7] for e in json.loads(summary.read_text())
               if e.get("scenario") in scenarios}
    return commits - {""}


@dataclass
class RecordedRates:
    """Median wall seconds per episode and per controller step, by (controller, world, scenario),
    of every evaluation in a study that recorded its time (``summary.json``'s ``compute``)."""

    per_episode: dict[tuple[str, str, str], float]
    per_step: dict[tuple[str, str, str], float]


def recorded_rates(results: Path, study: Study) -> RecordedRates:
    """The rates recorded by every evaluation folder of ``study`` under ``results``."""
    episode: dict[tuple[str, str, str], list[float]] = {}
    step: dict[tuple[str, str, str], list[float]] = {}
    for path in sorted((results / study.name).glob("*/*/summary.json")):
        for e in json.loads(path.read_text()):
            compute = e.get("compute")
            if not compute or not e.get("episodes") or not compute.get("steps"):
                continue
            key = (e["controller"], e["world"], e["scenario"])
            episode.setdefault(key, []).append(compute["seconds"] / e["episodes"])
            step.setdefault(key, []).append(compute["seconds"] / compute["steps"])
    return RecordedRates({k: statistics.median(v) for k, v in episode.items()},
                         {k: statistics.median(v) for k, v in step.items()})


def _override(claim: Claim, key: str) -> str | None:
    """The value of the last ``key=...`` among the claim's overrides."""
    values = [o.split("=", 1)[1] for o in claim.overrides if o.split("=", 1)[0] == key]
    return values[-1] if values else None


def estimated_evaluation_seconds(claim: Claim, status: EvaluationStatus, rates: RecordedRates
                                 ) -> tuple[float, list[str]]:
    """Wall time (s, one process) the missing scenarios of ``status`` need, at the recorded rates,
    and the (controller, world, scenario) of each that has no recorded rate (not counted)."""
    from sacnav.navigation.evaluation import EvaluateConfig

    world = _override(claim, "env") or ""
    episodes = int(_override(claim, "episodes") or EvaluateConfig.episodes)
    seconds, unknown = 0.0, []
    for scenario in status.missing:
        for controller in status.controllers:
            rate = rates.per_episode.get((controller, world, scenario))
            if rate is None:
                unknown.append(f"{controller} on {world} {scenario}")
            else:
                seconds += rate * episodes
    return seconds, unknown


def _done_scenarios(path: Path, controllers: list[str]) -> set[str]:
    summary = path / "summary.json"
    if not summary.exists():
        return set()
    have: dict[str, set[str]] = {}
    for e in json.loads(summary.read_text()):
        have.setdefault(e["scenario"], set()).add(e["controller"])
    return {s for s, names in have.items() if set(controllers) <= names}


def evaluation_status(results: Path, study: Study, claim: Claim, seeds: list[int]) -> list[EvaluationStatus]:
    base = results / study.name / claim.key
    out = []
    for seed in seeds:
        policy = run_dir(results, study, claim.policies, seed) / "actor.npz"
        critic = policy.parent / claim.critic if claim.critic else None
        path = base / f"seed{seed}"
        missing = [s for s in claim.scenarios if s not in _done_scenarios(path, claim.controllers)]
        ready = policy.exists() and (critic is None or critic.exists())
        state = "complete" if not missing else ("missing" if ready else "blocked")
        out.append(EvaluationStatus(f"{claim.key}/seed{seed}", path, claim.controllers, policy, missing, state,
                                    critic))
    if claim.references:
        path = base / "references"
        missing = [s for s in claim.scenarios if s not in _done_scenarios(path, claim.references)]
        out.append(EvaluationStatus(f"{claim.key}/references", path, claim.references, None, missing,
                                    "missing" if missing else "complete"))
    return out


def evaluate_command(claim: Claim, status: EvaluationStatus, scenario: str, workers: int,
                     out: Path | None = None) -> list[str]:
    """The ``sacnav.evaluate`` command of one scenario, writing into ``out`` (default: the
    status's own folder)."""
    out = status.path if out is None else out
    cmd = [sys.executable, "-m", "sacnav.evaluate", f"controller=[{','.join(status.controllers)}]",
           *claim.overrides, *claim.controller_overrides, f"scenario={scenario}", f"out={out.resolve()}",
           "figures=false", f"workers={workers}"]
    if status.policy is not None:
        cmd.append(f"checkpoint={status.policy.resolve()}")
    if status.critic is not None:
        cmd.append(f"selection.critic={status.critic.resolve()}")
    return cmd


def run_evaluations(results: Path, study: Study, claim: Claim, seeds: list[int], workers: int, log: Path) -> int:
    """Run every missing evaluation of ``claim``; 1 if one failed."""
    for status in evaluation_status(results, study, claim, seeds):
        if status.state == "blocked":
            print(f"{claim.key}: skipped {status.label}: needs {status.policy} (run {claim.policies} first)",
                  file=sys.stderr)
            continue
        for scenario in status.missing:
            print(f"{claim.key}: evaluating {status.label} on {scenario} (log: {log})", flush=True)
            if launch(evaluate_command(claim, status, scenario, workers), log):
                print(f"{claim.key}: evaluation {status.label} failed; see {log}", file=sys.stderr)
                return 1
    return 0
