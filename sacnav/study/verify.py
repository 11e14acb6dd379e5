"""Does this code still give the committed evaluation rows? ``python -m sacnav.study <study> --verify``.

A study skips what is done, so a result stays in ``results/`` after the code that produced it has
changed. :func:`verify_claim` re-runs some episodes of each complete evaluation of a claim (every
episode that any controller failed, which are the ones that decide the success rates, plus the
first ``first`` of the test set) with the claim's own command into a scratch folder, and compares
each new row with the committed one: outcome and steps exactly, every other number to 1e-6
relative. A row that differs means the committed result is not this code's: re-run it (delete its
``seed<k>/`` folder and run the claim again).

The comparison holds on the machine that re-runs it; a policy's floating point may differ in the
last bits on another CPU, which a long episode can amplify.
"""

from __future__ import annotations

import csv
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from sacnav.study.evaluation import (
    EvaluationStatus,
    RecordedRates,
    evaluate_command,
    evaluation_status,
    recorded_commits,
)
from sacnav.study.runs import launch
from sacnav.study.spec import Claim, Study

EXACT = ("controller", "world", "scenario", "episode", "seed", "outcome", "steps")
RELATIVE = 1e-6


@dataclass
class Verification:
    """One evaluation folder and scenario, re-run on ``episodes``."""

    label: str
    scenario: str
    episodes: list[int]
    recorded_at: str  # the short commit(s) that wrote the committed rows ("" if not recorded)
    differences: list[str] = field(default_factory=list)

    def line(self) -> str:
        where = f" (recorded at {self.recorded_at})" if self.recorded_at else ""
        head = f"{self.label} {self.scenario}: {len(self.episodes)} episode(s) re-run{where}"
        if not self.episodes:
            return f"{head}: every episode succeeded, none chosen (--verify N re-runs the first N)"
        if not self.differences:
            return f"{head}: every row reproduces"
        return f"{head}: {len(self.differences)} row(s) differ\n" + "\n".join(f"    {d}" for d in self.differences)


def read_rows(path: Path, scenario: str) -> dict[tuple[str, int], dict[str, str]]:
    """``episodes.csv`` rows of ``scenario``, keyed by (controller, episode)."""
    with path.open() as f:
        return {(r["controller"], int(r["episode"])): r for r in csv.DictReader(f) if r["scenario"] == scenario}


def episodes_to_check(rows: dict[tuple[str, int], dict[str, str]], first: int) -> list[int]:
    """Every episode some controller did not succeed in, and the first ``first`` episodes."""
    episodes = {k for _, k in rows}
    failed = {k for (_, k), r in rows.items() if r["outcome"] != "success"}
    return sorted(failed | {k for k in episodes if k < first})


def _same(a: str, b: str) -> bool:
    try:
        x, y = float(a), float(b)
    except ValueError:
        return a == b
    if math.isinf(x) or math.isinf(y) or math.isnan(x) or math.isnan(y):
        return a == b
    return abs(x - y) <= RELATIVE * max(abs(x), abs(y), 1e-3)


def row_differences(old: dict[str, str], new: dict[str, str]) -> list[str]:
    """``column old -> new`` for each column (of those both rows have) that does not match."""
    out = []
    for column in old:
        if column not in new:
            continue
        a, b = old[column], new[column]
        if (a != b) if column in EXACT else not _same(a, b):
            out.append(f"{column} {a} -> {b}")
    return out


def planned_checks(claim: Claim, status: EvaluationStatus, first: int
                   ) -> list[tuple[Verification, dict[tuple[str, int], dict[str, str]]]]:
    """Per scenario of one complete evaluation folder: what would be re-run, with its committed rows."""
    out = []
    for scenario in claim.scenarios:
        rows = read_rows(status.path / "episodes.csv", scenario)
        recorded = ", ".join(sorted(recorded_commits(status.path, [scenario])))
        out.append((Verification(status.label, scenario, episodes_to_check(rows, first), recorded), rows))
    return out


def committed_steps(check: Verification, rows: dict[tuple[str, int], dict[str, str]]
                    ) -> dict[tuple[str, str], int]:
    """Controller steps the committed rows took over the episodes ``check`` re-runs, by
    (controller, world)."""
    chosen, steps = set(check.episodes), dict[tuple[str, str], int]()
    for (name, k), r in rows.items():
        if k in chosen:
            steps[(name, r["world"])] = steps.get((name, r["world"]), 0) + int(r["steps"])
    return steps


def verify_status(claim: Claim, status: EvaluationStatus, first: int, workers: int, log: Path) -> list[Verification]:
    """Re-run the checked episodes of one complete evaluation folder, scenario by scenario."""
    out = []
    for check, rows in planned_checks(claim, status, first):
        scenario, episodes = check.scenario, check.episodes
        if not episodes:  # every episode a success and first = 0: nothing chosen to re-run
            out.append(check)
            continue
        with tempfile.TemporaryDirectory(prefix="sacnav-verify-") as scratch:
            cmd = evaluate_command(claim, status, scenario, workers, out=Path(scratch))
            cmd.append(f"only=[{','.join(map(str, episodes))}]")
            if launch(cmd, log):
                check.differences.append(f"the re-run failed; see {log}")
                out.append(check)
                continue
            new = read_rows(Path(scratch) / "episodes.csv", scenario)
        for (name, k), row in sorted(new.items()):
            old = rows.get((name, k))
            if old is None:
                check.differences.append(f"episode {k}, {name}: not in the committed rows")
                continue
            diff = row_differences(old, row)
            if diff:
                check.differences.append(f"episode {k}, {name}: " + ", ".join(diff))
        out.append(check)
    return out


def verify_plan(results: Path, study: Study, claim: Claim, seeds: list[int], first: int, rates: RecordedRates
                ) -> list[tuple[Verification, int, float | None]]:
    """What ``--verify`` would re-run for ``claim``, without running it: each complete evaluation
    folder and scenario, with the controller steps its chosen episodes took when committed and the
    wall time (s) they would take at the study's recorded rates (None where a rate is missing)."""
    out: list[tuple[Verification, int, float | None]] = []
    for status in evaluation_status(results, study, claim, seeds):
        if status.state != "complete":
            continue
        for check, rows in planned_checks(claim, status, first):
            steps = committed_steps(check, rows)
            seconds: float | None = 0.0
            for (name, world), n in steps.items():
                rate = rates.per_step.get((name, world, check.scenario))
                seconds = None if rate is None or seconds is None else seconds + rate * n
            out.append((check, sum(steps.values()), seconds))
    return out


def verify_claim(results: Path, study: Study, claim: Claim, seeds: list[int], first: int, workers: int,
                 log: Path) -> list[Verification]:
    """Every complete evaluation of ``claim`` (its seeds' folders and its own references)."""
    checks = []
    for status in evaluation_status(results, study, claim, seeds):
        if status.state == "complete":
            checks += verify_status(claim, status, first, workers, log)
    return checks
