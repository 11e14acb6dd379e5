"""Run logs: TensorBoard scalars and CSV rows in the run directory.

``train.csv`` has one row per training episode, ``eval.csv`` one row per evaluation; both carry
``step`` (environment steps so far), so notebooks can join them to TensorBoard curves. With their
columns given, both files exist with their header from the start of a run.

Resuming from a checkpoint taken at step ``S`` drops the CSV rows after ``S`` (the resumed run
writes them again) and hides the TensorBoard events after ``S`` (``purge_step = S + 1``), so a
run killed and resumed any number of times has each row and each scalar once. Every file is
rewritten through a temporary file and a rename, so a kill during the truncation loses nothing.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any


class CSVLog:
    """Append-only CSV with fixed columns: ``fields``, or else those of its first row."""

    def __init__(self, path: Path, resume_step: int | None = None, fields: Sequence[str] | None = None):
        self.path = path
        self.fields: list[str] | None = list(fields) if fields else None
        if resume_step is not None and path.exists():
            self._truncate_after(resume_step)
        if self.fields is not None and not (path.exists() and path.stat().st_size):
            self._rewrite([])

    def _truncate_after(self, step: int) -> None:
        """Drop rows logged after ``step`` (a resumed run writes them again) and any row cut short
        by a kill."""
        with self.path.open(newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = reader.fieldnames
        if not header:
            return
        self.fields = list(header)
        kept = [r for r in rows if _complete(r) and (n := _step(r)) is not None and n <= step]
        if len(kept) < len(rows):
            self._rewrite(kept)

    def _rewrite(self, rows: list[dict[str, Any]]) -> None:
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        with tmp.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fields or [])
            writer.writeheader()
            writer.writerows(rows)
        os.replace(tmp, self.path)

    def write(self, row: dict[str, Any]) -> None:
        new = self.fields is None and not (self.path.exists() and self.path.stat().st_size)
        if self.fields is None:
            self.fields = list(row.keys())
        with self.path.open("a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fields, extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow(row)


def _complete(row: dict[str, Any]) -> bool:
    # DictReader fills the missing fields of a short line with None and puts extra ones under None.
    return None not in row and all(v is not None for v in row.values())


def _step(row: dict[str, Any]) -> int | None:
    try:
        return int(float(row["step"]))
    except (KeyError, TypeError, ValueError):
        return None


class Logger:
    """TensorBoard writer plus ``train.csv`` and ``eval.csv`` in ``run_dir``.

    ``resume_step``: the step of the checkpoint a run resumes from; 0 for a fresh start that
    replaces a dead attempt's logs; None for a fresh start."""

    def __init__(self, run_dir: Path, tensorboard: bool = True, resume_step: int | None = None,
                 train_fields: Sequence[str] | None = None, eval_fields: Sequence[str] | None = None):
        self.run_dir = run_dir
        self.train = CSVLog(run_dir / "train.csv", resume_step, train_fields)
        self.eval = CSVLog(run_dir / "eval.csv", resume_step, eval_fields)
        self.tb = None
        if tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            # purge_step hides the events a crashed run logged at and after it; the checkpoint at
            # resume_step was written after that step's events, so they stay. A fresh start over a
            # dead attempt (resume_step 0) hides everything.
            purge = None if resume_step is None else (resume_step + 1 if resume_step else 0)
            self.tb = SummaryWriter(str(run_dir / "tb"), purge_step=purge)

    def scalars(self, values: dict[str, float], step: int) -> None:
        if self.tb is not None:
            for key, value in values.items():
                self.tb.add_scalar(key, value, step)

    def text(self, tag: str, text: str) -> None:
        if self.tb is not None:
            self.tb.add_text(tag, text)

    def hparams(self, params: dict[str, Any], metrics: dict[str, float]) -> None:
        """The HParams tab: written once per run, replacing what an earlier end of the run (a
        finished run continued with more steps, a kill after it) wrote."""
        if self.tb is not None:
            directory = Path(self.tb.log_dir) / "hparams"
            for old in directory.glob("events.out.tfevents.*"):
                old.unlink()
            self.tb.add_hparams(params, metrics, run_name="hparams")

    def flush(self) -> None:
        """Hand every pending TensorBoard event to the OS (before a checkpoint: a kill after the
        checkpoint must not lose the events it covers)."""
        if self.tb is not None:
            self.tb.flush()

    def close(self) -> None:
        if self.tb is not None:
            self.tb.close()
