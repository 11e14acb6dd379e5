"""The run's log: ``steps.csv`` (one row per control step) and ``run.json`` (what ran, and how it
ended) in a new folder per run."""

from __future__ import annotations

import csv
import json
import time
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from sacnav.robot.loop import RunResult


class StepLog:
    """``steps.csv`` (one row per control step, flushed at once) and ``run.json`` (config,
    policy metadata, calibration and, at the end, the result) in ``directory``."""

    def __init__(self, directory: str | Path, frame_names: list[str], header: dict[str, Any]):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.columns = ["step", "time_s", "status", "reason", "scan_age_s", "returns", "x", "y", "heading",
                        "goal_distance", "action_0", "action_1", "wheel_left", "wheel_right", "shielded", "pwm_left",
                        "pwm_right",
                        "model_left", "model_right", "compute_ms", "late_ms", *(f"obs_{n}" for n in frame_names)]
        self._file = (self.directory / "steps.csv").open("w", newline="", buffering=1)
        self._writer = csv.DictWriter(self._file, self.columns, restval="", extrasaction="raise")
        self._writer.writeheader()
        self.header = header
        self._write_json(None)

    def write(self, row: dict[str, Any]) -> None:
        self._writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})

    def close(self, result: RunResult) -> None:
        if not self._file.closed:
            self._file.close()
        self._write_json(result)

    def _write_json(self, result: RunResult | None) -> None:
        data = {**self.header, "result": asdict(result) if result else None}
        (self.directory / "run.json").write_text(json.dumps(data, indent=2, default=str) + "\n")


def new_log_dir(root: str | Path) -> Path:
    """``root/<date>_<time>`` (with a suffix if that exists)."""
    base = Path(root) / time.strftime("%Y-%m-%d_%H-%M-%S")
    path, n = base, 1
    while path.exists():
        path, n = base.with_name(f"{base.name}_{n}"), n + 1
    return path
