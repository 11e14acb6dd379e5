"""Reading run directories for notebooks and scripts: ``train.csv`` and ``eval.csv`` as arrays."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class Run:
    """One training run: its directory, its composed config, and its CSV logs as column arrays."""

    path: Path
    config: dict
    train: dict[str, np.ndarray]
    eval: dict[str, np.ndarray]

    @property
    def name(self) -> str:
        return self.path.name


def _columns(path: Path) -> dict[str, np.ndarray]:
    if not path.exists():
        return {}
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    out: dict[str, np.ndarray] = {}
    for key in rows[0].keys() if rows else []:
        values = [r[key] for r in rows]
        try:
            out[key] = np.array(values, dtype=float)
        except ValueError:
            out[key] = np.array(values)
    return out


def load_run(path: str | Path) -> Run:
    """Load a run directory written by ``python -m sacnav.train``."""
    path = Path(path)
    if not (path / "train.csv").exists():
        raise FileNotFoundError(f"{path} is not a sacnav run directory (no train.csv)")
    config: dict = {}
    hydra_cfg = path / ".hydra" / "config.yaml"
    if hydra_cfg.exists():
        from omegaconf import OmegaConf

        container = OmegaConf.to_container(OmegaConf.load(hydra_cfg), resolve=False)
        if not isinstance(container, dict):
            raise ValueError(f"{hydra_cfg} does not hold a mapping")
        config = container
    return Run(path, config, _columns(path / "train.csv"), _columns(path / "eval.csv"))


def find_runs(root: str | Path) -> list[Run]:
    """Every run directory under ``root`` (e.g. a Hydra multirun sweep), oldest first."""
    dirs = sorted({p.parent for p in Path(root).rglob("train.csv")}, key=lambda p: p.stat().st_mtime)
    return [load_run(d) for d in dirs]


def rolling_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing mean over up to ``window`` values (shorter at the start), same length as input."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return values
    c = np.cumsum(np.insert(values, 0, 0.0))
    idx = np.arange(1, len(values) + 1)
    lo = np.maximum(idx - window, 0)
    return (c[idx] - c[lo]) / (idx - lo)
