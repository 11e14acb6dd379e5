"""Moving things in a lidar scan, from two consecutive scans: constant-velocity tracks of small
clusters of end points.

The scan's end points (world frame, in ray order) are split into clusters where consecutive
points are more than ``gap`` m apart. A cluster of ``min_points`` or more no wider than
``max_width`` m can be a person (a 0.2 m disc shows as an arc at most 0.4 m wide); longer ones
are walls and furniture edges. Each
such cluster's centroid is matched to the nearest centroid of the previous scan within
``max_speed`` x dt, and the displacement over dt is its velocity; clusters slower than
``min_speed`` (table legs, seen from a moving robot) stay static. This is the classic
segment-and-associate front end of lidar people tracking, without a filter. By default one scan
pair decides (``confirm=1``), so a person occluded for a scan is lost until the next pair. With
``confirm=k`` a cluster counts as moving only once it has been matched over ``k`` consecutive
pairs with velocities that agree within ``agree`` m/s: a person walking holds a velocity from one
scan to the next, while the visible part of a static edge, which changes with the viewpoint,
does not (``benchmarks/phantom_movers.py`` measures both).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sacnav.config import ConfigError, check_positive


@dataclass
class TrackingConfig:
    """Options of :class:`ClusterTracker` (m, m/s)."""

    gap: float = 0.15  # m between consecutive end points that splits a cluster
    max_width: float = 0.6  # m, the widest cluster that may be a person
    min_speed: float = 0.1  # m/s; slower clusters are static
    max_speed: float = 2.0  # m/s; a farther centroid in the previous scan is not the same thing
    # Fewer end points are not tracked: a lone return (a wall seen at a grazing angle) slides along
    # the wall as the robot moves and would read as a moving thing; a person within the filter's
    # reach (2.4 m at most, for a walker at 0.8 m/s over 2 s) shows as nine or more of 360 rays.
    min_points: int = 3
    confirm: int = 1  # consecutive scan pairs with agreeing velocities before a cluster is moving
    agree: float = 0.3  # m/s, the largest velocity change between pairs that still agrees

    def validate(self) -> TrackingConfig:
        """Check every value; raise :class:`~sacnav.config.ConfigError` naming the first bad one."""
        for key in ("gap", "max_width", "min_speed", "max_speed"):
            check_positive(f"tracking.{key}", getattr(self, key))
        if self.min_speed >= self.max_speed:
            raise ConfigError(f"tracking.min_speed ({self.min_speed}) must be below max_speed ({self.max_speed})")
        for key in ("min_points", "confirm"):
            value = getattr(self, key)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ConfigError(f"tracking.{key} must be an integer >= 1, got {value!r}")
        check_positive("tracking.agree", self.agree)
        return self


@dataclass
class MovingCluster:
    """End points (N, 2) world m of one moving thing and its velocity (2,) m/s, world frame;
    ``indices`` (N,) are the points' positions in the array given to :meth:`ClusterTracker.update`."""

    points: np.ndarray
    velocity: np.ndarray
    indices: np.ndarray | None = None


def split_clusters(points: np.ndarray, gap: float) -> list[np.ndarray]:
    """Index arrays of the runs of ``points`` (M, 2), in ray order around a full turn, whose
    consecutive points are at most ``gap`` m apart; the last run joins the first if it closes
    the turn."""
    n = len(points)
    if n == 0:
        return []
    step = np.hypot(*np.diff(points, axis=0).T) if n > 1 else np.zeros(0)
    breaks = np.flatnonzero(step > gap) + 1
    runs = np.split(np.arange(n), breaks)
    if len(runs) > 1 and np.hypot(*(points[0] - points[-1])) <= gap:
        runs = [np.concatenate([runs[-1], runs[0]]), *runs[1:-1]]
    return runs


class ClusterTracker:
    """Feed it each scan's end points with :meth:`update`; it returns the moving clusters and a
    mask of the points that are not in any (see the module docstring)."""

    def __init__(self, config: TrackingConfig):
        self.config = config.validate()
        self.reset()

    def reset(self) -> None:
        self._centroids = np.zeros((0, 2))
        # Per centroid of the last scan: its velocity (NaN where it had none) and how many
        # consecutive pairs, up to it, had agreeing velocities.
        self._velocities = np.zeros((0, 2))
        self._streaks = np.zeros(0, np.intp)
        self._time: float | None = None
        self._last: tuple[list[MovingCluster], np.ndarray] | None = None

    def update(self, points: np.ndarray, time: float) -> tuple[list[MovingCluster], np.ndarray]:
        """Moving clusters among ``points`` (M, 2) world m in ray order, seen at ``time`` s, and a
        boolean (M,) mask of the static points. The same ``time`` again (a scan seen twice, the
        lidar slower than the control loop) gives the same answer as before."""
        if self._last is not None and time == self._time and len(points) == len(self._last[1]):
            return self._last
        c = self.config
        points = np.asarray(points, np.float64).reshape(-1, 2)
        static = np.ones(len(points), bool)
        runs = [r for r in split_clusters(points, c.gap) if len(r) >= c.min_points and _width(points[r]) <= c.max_width]
        centroids = np.array([points[r].mean(0) for r in runs]).reshape(-1, 2)
        moving: list[MovingCluster] = []
        velocities = np.full((len(runs), 2), np.nan)
        streaks = np.zeros(len(runs), np.intp)
        dt = None if self._time is None else time - self._time
        if dt is not None and dt > 0 and len(self._centroids) and len(centroids):
            d = np.hypot(*(centroids[:, None] - self._centroids[None]).transpose(2, 0, 1))
            nearest = d.argmin(1)
            for i, run in enumerate(runs):
                j = nearest[i]
                if d[i, j] > c.max_speed * dt:
                    continue
                velocity = (centroids[i] - self._centroids[j]) / dt
                if np.hypot(*velocity) < c.min_speed:
                    continue
                before = self._velocities[j]
                agrees = bool(np.isfinite(before).all() and np.hypot(*(velocity - before)) <= c.agree)
                velocities[i], streaks[i] = velocity, self._streaks[j] + 1 if agrees else 1
                if streaks[i] >= c.confirm:
                    moving.append(MovingCluster(points[run], velocity, run))
                    static[run] = False
        self._centroids, self._time = centroids, time
        self._velocities, self._streaks = velocities, streaks
        self._last = (moving, static)
        return moving, static


def _width(points: np.ndarray) -> float:
    """Largest extent (m) of a run of points: the diagonal of its bounding box."""
    return float(np.hypot(*(points.max(0) - points.min(0))))
