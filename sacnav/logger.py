"""Run logs: TensorBoard scalars and CSV rows in the run directory.

``train.csv`` has one row per training episode, ``eval.csv`` one row per evaluation; both carry
``step`` (environment steps so far), so notebooks can join them to TensorBoard curves.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any


class CSVLog:
    """Append-only CSV whose columns are fixed by its first row."""

    def __init__(self, path: Path, resume_step: int | None = None):
        self.path = path
        self.fields: list[str] | None = None
        if resume_step is not None and path.exists():
            self._truncate_after(resume_step)

    def _truncate_after(self, step: int) -> None:
        """Drop rows logged after ``step``: a resumed run writes them again."""
        with self.path.open(newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            return
        self.fields = list(rows[0].keys())
        kept = [r for r in rows if int(float(r["step"])) <= step]
        with self.path.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fields)
            writer.writeheader()
            writer.writerows(kept)

    def write(self, row: dict[str, Any]) -> None:
        new = self.fields is None and not (self.path.exists() and self.path.stat().st_size)
        if self.fields is None:
            self.fields = list(row.keys())
        with self.path.open("a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fields, extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow(row)


class Logger:
    """TensorBoard writer plus ``train.csv`` and ``eval.csv`` in ``run_dir``."""

    def __init__(self, run_dir: Path, tensorboard: bool = True, resume_step: int | None = None):
        self.run_dir = run_dir
        self.train = CSVLog(run_dir / "train.csv", resume_step)
        self.eval = CSVLog(run_dir / "eval.csv", resume_step)
        self.tb = None
        if tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            # purge_step hides events a crashed run logged after its last checkpoint.
            self.tb = SummaryWriter(str(run_dir / "tb"), purge_step=resume_step)

    def scalars(self, values: dict[str, float], step: int) -> None:
        if self.tb is not None:
            for key, value in values.items():
                self.tb.add_scalar(key, value, step)

    def text(self, tag: str, text: str) -> None:
        if self.tb is not None:
            self.tb.add_text(tag, text)

    def hparams(self, params: dict[str, Any], metrics: dict[str, float]) -> None:
        if self.tb is not None:
            self.tb.add_hparams(params, metrics, run_name="hparams")

    def close(self) -> None:
        if self.tb is not None:
            self.tb.close()
