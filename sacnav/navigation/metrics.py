"""Navigation metrics: per-episode records and their summary with 95 % confidence intervals.

Each evaluated episode becomes one :class:`EpisodeRecord` with exactly one outcome, decided in
the order of :func:`sacnav.envs.rollout.outcome_of`:

1. ``success``: the robot's centre came within the goal tolerance (where contact ends episodes
   the env reports no success on a step that also touches, so that step is a collision);
2. ``collision_static`` / ``collision_pedestrian``: a contact with a wall or furniture, or a
   person, ended the episode (the env reports which);
3. ``timeout``: neither before the episode's step limit (time-limit truncation).

Where contact does not end episodes (``task.terminate_on_collision=false``) an episode is a
success or a timeout, and its contacts are counted in ``contact_steps``.

The summary per controller and world (:func:`summarize`) gives rates with Wilson score
intervals and means with Student-t intervals:

- ``success_rate``, ``collision_rate`` (``collision_static_rate`` and
  ``collision_pedestrian_rate`` apart), ``timeout_rate``;
- ``navigation_time`` (s, successes only, with their count ``n_success``);
- ``path_length`` (m, all episodes: the distance the robot's centre travelled);
- ``spl``: success weighted by path length (Anderson et al., 2018),
  ``S_i * L_i / max(P_i, L_i)`` with ``L_i`` the reference length (A* on the true map inflated
  by the robot's radius) and ``P_i`` the travelled length;
- ``collision_pedestrian_active_rate``: the pedestrian collisions in which the robot drove into
  the person: the motion it commanded over its last control step (from the pose before it, the
  people held where they were at contact) brings its chassis more than ``ACTIVE_CLOSING`` = 1 mm
  closer to the nearest person; the rest are people walking into a robot that stood still, drove
  past them or backed away (random walkers do not avoid the robot);
- ``min_pedestrian_distance`` (m, the closest approach of the chassis to a person's edge over
  the episode; episodes without people are left out) and ``discomfort_frequency`` (share of an
  episode's steps closer than ``DISCOMFORT_DISTANCE`` = 0.25 m to a person, as in CrowdNav);
- ``contact_steps``, ``pedestrian_contacts_active``, ``plan_failures`` and ``plan_retries``:
  per-episode means of the steps with contact, of those with a person the robot drove towards,
  of the A* calls that found no path, and of the calls made to retry after one (see
  :class:`~sacnav.navigation.navigator.ViaPointNavigator`); ``relaxed_plans``: the paths found only
  with ``navigator.relaxed_margin`` (per episode in ``episodes.csv``, their mean in ``summary.json``);
- ``shield_steps``, ``fallback_steps`` and ``critic_picks``: per-episode means of the steps where
  the safety filter changed the policy's command, of those the recovery drove, and of those where
  the critics chose a drawn action over the policy's mean (``selection.*``; ``summary.json``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
from scipy.special import stdtrit

from sacnav.envs.rollout import OUTCOMES

LATER_FIELDS = ("contact_steps", "plan_failures", "plan_retries", "pedestrian_contacts_active", "shield_steps",
                "fallback_steps", "critic_picks", "relaxed_plans")
DISCOMFORT_DISTANCE = 0.25  # m
ACTIVE_CLOSING = 1e-3  # m: the commanded approach over a step that makes a contact with a person the robot's doing
Z95 = 1.959963984540054


@dataclass
class EpisodeRecord:
    """One evaluated episode (one CSV row)."""

    controller: str
    world: str
    scenario: str
    episode: int  # index in the test set
    seed: int  # the env's reset seed: the layout, start, goal and pedestrians
    outcome: str  # one of OUTCOMES
    steps: int  # control steps taken
    time: float  # s, simulated
    path_length: float  # m, travelled by the robot's centre
    reference_length: float  # m, A* on the true inflated map (straight line if none)
    start_goal_distance: float  # m, straight line
    min_pedestrian_distance: float  # m, inf without people
    discomfort_steps: int  # steps closer than DISCOMFORT_DISTANCE to a person
    replans: int = 0  # global plans made (0 for controllers without a planner)
    final_distance: float = math.nan  # m, from the goal at the end
    # Columns added later, written after spl and discomfort_frequency (see EpisodeRecord.columns).
    contact_steps: int = 0  # steps with contact (only the last one where contact ends episodes)
    plan_failures: int = 0  # global plans that found no path
    plan_retries: int = 0  # global plans made to retry after a failed one
    pedestrian_contacts_active: int = 0  # steps touching a person that the robot's commanded motion closed in on
    shield_steps: int = 0  # steps where a safety shield changed the policy's command (sac_astar_shield)
    fallback_steps: int = 0  # steps a recovery controller (DWA) drove instead of the policy (recovery.patience > 0)
    critic_picks: int = 0  # steps where the critics chose a drawn action over the mean (selection.candidates > 0)
    relaxed_plans: int = 0  # global plans found only with the smaller navigator.relaxed_margin

    @property
    def active_pedestrian_collision(self) -> bool:
        """Ended in a collision with a person that the robot drove (or turned) into."""
        return self.outcome == "collision_pedestrian" and self.pedestrian_contacts_active > 0

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ValueError(f"outcome must be one of {OUTCOMES}, got {self.outcome!r}")

    @property
    def success(self) -> bool:
        return self.outcome == "success"

    @property
    def spl(self) -> float:
        if not self.success:
            return 0.0
        return self.reference_length / max(self.path_length, self.reference_length)

    @property
    def discomfort_frequency(self) -> float:
        return self.discomfort_steps / self.steps if self.steps else 0.0

    @classmethod
    def columns(cls) -> list[str]:
        """CSV columns: the original fields, ``spl``, ``discomfort_frequency``, then the later ones."""
        names = [f.name for f in fields(cls)]
        return [*names[: -len(LATER_FIELDS)], "spl", "discomfort_frequency", *LATER_FIELDS]

    def row(self) -> dict:
        values = {**asdict(self), "spl": self.spl, "discomfort_frequency": self.discomfort_frequency}
        return {k: values[k] for k in self.columns()}

    @classmethod
    def from_row(cls, row: dict) -> EpisodeRecord:
        """The record of a CSV row; rows written before the later columns existed get their defaults."""
        kinds = {f.name: f.type for f in fields(cls)}
        values: dict[str, Any] = {}
        for name, kind in kinds.items():
            v = row.get(name)
            if name in LATER_FIELDS and v in (None, ""):
                continue
            if v is None:
                raise ValueError(f"episode row has no {name!r} column (columns: {', '.join(map(str, row))})")
            values[name] = int(v) if kind == "int" else float(v) if kind == "float" else str(v)
        return cls(**values)


@dataclass
class Estimate:
    """A point estimate with a 95 % interval ``[low, high]`` over ``n`` samples."""

    value: float
    low: float
    high: float
    n: int

    def __str__(self) -> str:
        if self.n == 0:
            return "-"
        return f"{self.value:.3g} [{self.low:.3g}, {self.high:.3g}]"


def wilson_interval(successes: int, n: int) -> Estimate:
    """Proportion ``successes / n`` with its 95 % Wilson score interval (good near 0 and 1)."""
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    p = successes / n
    z2 = Z95**2
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    # Exact ends at 0 and n (the formula gives them up to rounding).
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return Estimate(p, low, high, n)


def mean_interval(values: Sequence[float], bounds: tuple[float, float] = (-math.inf, math.inf)) -> Estimate:
    """Mean with its 95 % Student-t interval (zero width for one sample), the interval clipped to
    the metric's ``bounds`` (SPL and frequencies lie in [0, 1])."""
    x = np.asarray(values, dtype=np.float64)
    n = len(x)
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    m = float(x.mean())
    if n == 1:
        return Estimate(m, m, m, 1)
    half = float(stdtrit(n - 1, 0.975) * x.std(ddof=1) / math.sqrt(n))
    return Estimate(m, max(m - half, bounds[0]), min(m + half, bounds[1]), n)


RATE_METRICS = ("success_rate", "collision_rate", "collision_static_rate", "collision_pedestrian_rate",
                "collision_pedestrian_active_rate", "timeout_rate")
MEAN_METRICS = ("navigation_time", "path_length", "spl", "min_pedestrian_distance", "discomfort_frequency",
                "contact_steps", "plan_failures", "plan_retries", "pedestrian_contacts_active")


def summarize(records: Iterable[EpisodeRecord]) -> dict[str, Estimate]:
    """All metrics of the module docstring for one controller in one world and scenario."""
    recs = list(records)
    n = len(recs)
    count = {o: sum(r.outcome == o for r in recs) for o in OUTCOMES}
    with_people = [r for r in recs if math.isfinite(r.min_pedestrian_distance)]
    return {
        "success_rate": wilson_interval(count["success"], n),
        "collision_rate": wilson_interval(count["collision_static"] + count["collision_pedestrian"], n),
        "collision_static_rate": wilson_interval(count["collision_static"], n),
        "collision_pedestrian_rate": wilson_interval(count["collision_pedestrian"], n),
        "collision_pedestrian_active_rate": wilson_interval(sum(r.active_pedestrian_collision for r in recs), n),
        "timeout_rate": wilson_interval(count["timeout"], n),
        "navigation_time": mean_interval([r.time for r in recs if r.success]),
        "path_length": mean_interval([r.path_length for r in recs]),
        "spl": mean_interval([r.spl for r in recs], (0.0, 1.0)),
        "min_pedestrian_distance": mean_interval([r.min_pedestrian_distance for r in with_people]),
        "discomfort_frequency": mean_interval([r.discomfort_frequency for r in with_people], (0.0, 1.0)),
        **{name: mean_interval([getattr(r, name) for r in recs], (0.0, math.inf)) for name in LATER_FIELDS},
    }


@dataclass
class PairedComparison:
    """Success of controller ``a`` against ``b`` on the same episodes (McNemar's exact test).

    ``only_a``: episodes ``a`` solved and ``b`` did not; ``p_value``: two-sided exact binomial test
    of ``only_a`` against ``only_b`` (the discordant episodes), the chance of a split at least this
    uneven if both controllers were equally good."""

    a: str
    b: str
    episodes: int
    both: int
    only_a: int
    only_b: int
    neither: int
    p_value: float


def mcnemar_exact_p(only_a: int, only_b: int) -> float:
    """McNemar's exact two-sided p-value from the discordant counts: the binomial tail at 1/2."""
    n, k = only_a + only_b, min(only_a, only_b)
    return min(1.0, 2.0 * sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n) if n else 1.0


def paired_success(a: Sequence[EpisodeRecord], b: Sequence[EpisodeRecord]) -> PairedComparison:
    """Compare two controllers episode by episode; both lists must hold the same episodes."""
    by_episode = {(r.seed, r.episode): r for r in b}
    if len(a) != len(b) or any((r.seed, r.episode) not in by_episode for r in a):
        raise ValueError("paired comparison needs the same episodes (seed, index) for both controllers")
    pairs = [(r.success, by_episode[(r.seed, r.episode)].success) for r in a]
    only_a = sum(x and not y for x, y in pairs)
    only_b = sum(y and not x for x, y in pairs)
    both = sum(x and y for x, y in pairs)
    p = mcnemar_exact_p(only_a, only_b)
    return PairedComparison(a[0].controller if a else "", b[0].controller if b else "", len(a), both, only_a,
                            only_b, len(a) - both - only_a - only_b, p)


def summary_json(summary: dict[str, Estimate]) -> dict[str, dict]:
    return {k: asdict(v) for k, v in summary.items()}
