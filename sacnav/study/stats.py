"""Numbers of a study: per-run metrics from ``eval.csv``, differences between arms with 95 %
intervals over seeds, and the verdict read from the interval.

Intervals are Welch's (two independent samples of seeds, unequal variances, Welch-Satterthwaite
degrees of freedom) for training claims, and Student's one-sample t on the per-policy paired
differences for evaluation claims. A verdict is never written by hand:

- **holds**: the interval excludes 0 in the thesis's direction;
- **contradicted**: it excludes 0 the other way;
- **inconclusive**: it contains 0 (a tie included).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.special import stdtrit

from sacnav.errors import SacnavError

VERDICTS = ("holds", "contradicted", "inconclusive")


class StudyError(SacnavError, ValueError):
    """Results are missing or do not fit together (e.g. a seed absent from one arm)."""


@dataclass(frozen=True)
class Difference:
    """``mean(better) - mean(worse)`` with its 95 % interval, over ``n_better`` and ``n_worse`` seeds."""

    value: float
    low: float
    high: float
    n_better: int
    n_worse: int
    method: str

    def __str__(self) -> str:
        return f"{self.value:+.2f} [{self.low:+.2f}, {self.high:+.2f}]"

    def negated(self) -> Difference:
        """``worse - better``: how a lower-is-better metric is read for a verdict."""
        return Difference(-self.value, -self.high, -self.low, self.n_better, self.n_worse, self.method)


def welch_difference(better: Sequence[float], worse: Sequence[float]) -> Difference:
    """Difference of means with Welch's 95 % interval; zero spread in both gives a point."""
    a, b = np.asarray(better, dtype=np.float64), np.asarray(worse, dtype=np.float64)
    if len(a) < 2 or len(b) < 2:
        raise StudyError(f"a Welch interval needs at least 2 seeds per arm, got {len(a)} and {len(b)}")
    d = float(a.mean() - b.mean())
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    se = math.sqrt(va + vb)
    if se == 0.0:
        return Difference(d, d, d, len(a), len(b), "welch")
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    half = float(stdtrit(df, 0.975)) * se
    return Difference(d, d - half, d + half, len(a), len(b), "welch")


def paired_difference(differences: Sequence[float]) -> Difference:
    """Mean of per-unit paired differences with a one-sample Student-t 95 % interval."""
    x = np.asarray(differences, dtype=np.float64)
    if len(x) < 2:
        raise StudyError(f"a paired interval needs at least 2 pairs, got {len(x)}")
    m = float(x.mean())
    half = float(stdtrit(len(x) - 1, 0.975) * x.std(ddof=1) / math.sqrt(len(x)))
    return Difference(m, m - half, m + half, len(x), len(x), "paired t")


def verdict(diff: Difference, direction: str = "positive") -> str:
    """``holds`` / ``contradicted`` / ``inconclusive`` from the interval; ``no claim`` when the
    thesis states no direction. Lower-is-better metrics are passed negated."""
    if direction == "none":
        return "no claim"
    if diff.low > 0:
        return "holds"
    if diff.high < 0:
        return "contradicted"
    return "inconclusive"


def seeded_values(arm: str, values: Mapping[int, float], seeds: Sequence[int]) -> list[float]:
    """``values`` for exactly ``seeds``, in order; :class:`StudyError` naming any missing seed."""
    missing = [s for s in seeds if s not in values]
    if missing:
        have = ", ".join(str(s) for s in sorted(values)) or "none"
        raise StudyError(f"arm {arm}: seed(s) {', '.join(map(str, missing))} missing (have {have}); a verdict needs "
                         f"every seed of the study")
    return [values[s] for s in seeds]


# ---------------------------------------------------------------------- per-run metrics
@dataclass
class RunCurve:
    """The held-out evaluations of one run at its milestones."""

    milestones: np.ndarray  # env steps, budget / m, 2 budget / m, ..., budget
    success: np.ndarray
    collision: np.ndarray
    timeout: np.ndarray
    eval_step: np.ndarray  # the step each evaluation actually ran at (the next episode end)
    episodes: np.ndarray  # training episodes finished by then
    seconds: np.ndarray  # simulated seconds of training experience by then

    @property
    def final(self) -> float:
        return float(self.success[-1])

    @property
    def mean(self) -> float:
        """Success averaged over the milestones (the area under the learning curve)."""
        return float(self.success.mean())

    @property
    def spread(self) -> float:
        """Mean absolute change of success between consecutive milestones (lower is steadier)."""
        return float(np.abs(np.diff(self.success)).mean()) if len(self.success) > 1 else 0.0

    @property
    def drop(self) -> float:
        """Mean fall of success between consecutive milestones, rises counted as 0 (lower is
        steadier): unlike :attr:`spread` it does not count learning as unsteadiness, so a curve
        that climbs and one that stays flat both score 0."""
        return float(np.maximum(-np.diff(self.success), 0.0).mean()) if len(self.success) > 1 else 0.0


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def read_curve(run: Path, budget: int, milestones: int, control_hz: float) -> RunCurve:
    """One run's curve; evaluations run at the first episode end past each multiple of
    ``budget / milestones``, and each counts for the milestone it follows."""
    every = budget // milestones
    rows = _rows(run / "eval.csv")
    by_milestone: dict[int, dict[str, str]] = {}
    for r in rows:
        step = int(float(r["step"]))
        m = budget if step >= budget else (step // every) * every
        if m >= every:
            by_milestone[m] = r  # a re-evaluation of the same milestone replaces the earlier row
    wanted = [every * (i + 1) for i in range(milestones)]
    missing = [m for m in wanted if m not in by_milestone]
    if missing:
        raise StudyError(f"{run}: no evaluation for milestone(s) {missing} (eval.csv has steps "
                         f"{[int(float(r['step'])) for r in rows]})")
    train = _rows(run / "train.csv") if (run / "train.csv").exists() else []
    ep_steps = np.array([int(float(r["step"])) for r in train])
    eval_steps = np.array([int(float(by_milestone[m]["step"])) for m in wanted])
    col = {k: np.array([float(by_milestone[m][k]) for m in wanted]) for k in
           ("success_rate", "collision_rate", "timeout_rate")}
    return RunCurve(np.array(wanted), col["success_rate"], col["collision_rate"], col["timeout_rate"], eval_steps,
                    np.searchsorted(ep_steps, eval_steps, side="right"), eval_steps / control_hz)


def mean_band(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over seeds (axis 0) with a Student-t 95 % band, for learning-curve plots."""
    v = np.asarray(values, dtype=np.float64)
    m = v.mean(axis=0)
    if len(v) < 2:
        return m, m, m
    half = stdtrit(len(v) - 1, 0.975) * v.std(axis=0, ddof=1) / math.sqrt(len(v))
    return m, m - half, m + half


@dataclass
class Reach:
    """Where an arm's learning curve, averaged over seeds, first reaches a success level: the
    milestone's env steps, training episodes and simulated seconds (each averaged over seeds)."""

    steps: float
    episodes: float
    seconds: float
    at_first: bool  # reached by the first milestone, so perhaps sooner: the figures are upper bounds

    def axis(self, name: str) -> float:
        return float(getattr(self, name))


def reach(curves: Sequence[RunCurve], level: float) -> Reach | None:
    """The first milestone at which the mean success over ``curves`` is at least ``level``
    (within 1e-9), or None if it never is. Milestones are far apart (a quarter of the budget in
    the thesis study): the answer is only as fine as they are."""
    if not curves:
        raise StudyError("reach needs at least one run")
    success = np.mean([c.success for c in curves], axis=0)
    hits = np.flatnonzero(success >= level - 1e-9)
    if not len(hits):
        return None
    k = int(hits[0])
    return Reach(float(np.mean([c.milestones[k] for c in curves])), float(np.mean([c.episodes[k] for c in curves])),
                 float(np.mean([c.seconds[k] for c in curves])), k == 0)


@dataclass
class SpeedUp:
    """How many times sooner ``better`` reached ``worse``'s final success than ``worse`` did, per
    axis (env steps, episodes, simulated seconds). ``bound``: "=" at milestone resolution, ">="
    where ``better`` was there by its first milestone, "<=" where ``worse`` was and ``better`` was
    not, or where ``better`` never got there (then against its whole budget), None where both were
    there by their first milestone (no ratio)."""

    level: float  # the worse arm's final success, averaged over seeds
    better: Reach | None
    worse: Reach
    ratios: dict[str, float]
    bound: str | None


def speed_up(better: Sequence[RunCurve], worse: Sequence[RunCurve]) -> SpeedUp:
    """Time to the worse arm's final mean success, worse arm over better arm."""
    level = float(np.mean([c.final for c in worse]))
    w = reach(worse, level)
    assert w is not None  # its last milestone is at the level by construction
    b = reach(better, level)
    if b is None:  # never there: it would have needed more than its whole budget
        ends = Reach(float(np.mean([c.milestones[-1] for c in better])),
                     float(np.mean([c.episodes[-1] for c in better])),
                     float(np.mean([c.seconds[-1] for c in better])), at_first=False)
        return SpeedUp(level, None, w, _ratios(w, ends), "<=")
    if b.at_first and w.at_first:
        return SpeedUp(level, b, w, {}, None)
    # Reached by the first milestone means perhaps sooner: a bound on that side of the ratio.
    return SpeedUp(level, b, w, _ratios(w, b), ">=" if b.at_first else "<=" if w.at_first else "=")


def _ratios(num: Reach, den: Reach) -> dict[str, float]:
    return {a: num.axis(a) / den.axis(a) for a in ("steps", "episodes", "seconds") if den.axis(a) > 0}
