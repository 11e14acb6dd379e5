"""Claims measured by ``python -m sacnav.evaluate`` on trained policies (e.g. the thesis's Fig. 4.13).

Each seed's policy (the ``weights.pt`` of that seed's run of ``claim.policies``) runs the claim's
controllers on the same seeded test set into ``results/<study>/<claim>/seed<k>/``; the reference
controllers, which use no policy, run once into ``results/<study>/<claim>/references/``. An
evaluation is complete when its ``summary.json`` holds every controller asked of it.
"""

from __future__ import annotations

import json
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
    checkpoint: Path | None
    state: str  # "complete", "missing", "blocked" (its policy is not trained yet)


def _complete(path: Path, controllers: list[str]) -> bool:
    summary = path / "summary.json"
    if not summary.exists():
        return False
    done = {e["controller"] for e in json.loads(summary.read_text())}
    return set(controllers) <= done


def evaluation_status(results: Path, study: Study, claim: Claim, seeds: list[int]) -> list[EvaluationStatus]:
    base = results / study.name / claim.key
    out = []
    for seed in seeds:
        weights = run_dir(results, study, claim.policies, seed) / "weights.pt"
        path = base / f"seed{seed}"
        state = "complete" if _complete(path, claim.controllers) else ("missing" if weights.exists() else "blocked")
        out.append(EvaluationStatus(f"{claim.key}/seed{seed}", path, claim.controllers, weights, state))
    if claim.references:
        path = base / "references"
        state = "complete" if _complete(path, claim.references) else "missing"
        out.append(EvaluationStatus(f"{claim.key}/references", path, claim.references, None, state))
    return out


def evaluate_command(claim: Claim, status: EvaluationStatus, workers: int) -> list[str]:
    cmd = [sys.executable, "-m", "sacnav.evaluate", f"controller=[{','.join(status.controllers)}]",
           *claim.overrides, f"out={status.path.resolve()}", "figures=false", f"workers={workers}"]
    if status.checkpoint is not None:
        cmd.append(f"checkpoint={status.checkpoint.resolve()}")
    return cmd


def run_evaluations(results: Path, study: Study, claim: Claim, seeds: list[int], workers: int, log: Path) -> int:
    """Run every missing evaluation of ``claim``; 1 if one failed."""
    for status in evaluation_status(results, study, claim, seeds):
        if status.state == "blocked":
            print(f"{claim.key}: skipped {status.label}: needs {status.checkpoint} (run {claim.policies} first)",
                  file=sys.stderr)
        elif status.state == "missing":
            print(f"{claim.key}: evaluating {status.label} (log: {log})", flush=True)
            if launch(evaluate_command(claim, status, workers), log):
                print(f"{claim.key}: evaluation {status.label} failed; see {log}", file=sys.stderr)
                return 1
    return 0
