"""The thesis's upper-level controller: an online map, A*, and via-points for a local controller.

Each control step the scan is folded into a log-odds occupancy grid at the robot's pose (the
true pose in simulation, a SLAM pose on the robot). A* plans over that grid, inflated by the
robot's circumscribed radius plus a margin, with unknown cells counted as free (so the first plan
runs straight through unexplored space, as in the thesis). The grid is ``map_size`` centred on the
start, so by default A* may also route outside the building through a stretch of outer wall the
lidar has not seen yet (behind furniture, or beyond its range); ``bounds`` gives the known extent
of the workspace instead (the floor plan's outline, world frame), and the cells beyond it count as
occupied. The path is cut into via-points every
``via_spacing`` m of arc length, the last one the goal; the current via-point is the goal the
low-level controller sees.

Replanning happens

- when the robot comes within ``reach_radius`` of the current (not final) via-point: the map is
  updated, A* runs again from the robot's pose and the first via-point of the new path is taken
  (the thesis's rule);
- every ``check_every`` steps, if a cell of the rest of the path has become lethal in the
  freshly inflated map (the path turned out blocked, e.g. by a wall first seen now).

With ``lookahead`` > 0 the target is a carrot instead (pure pursuit's lookahead point): the
point of the current path ``lookahead`` m of arc length beyond the path point nearest the robot,
moved every control step, so the target never jumps behind the robot at a via-point switch. A*
then runs again after every ``via_spacing`` m of progress along the path (the via-point rule's
cadence), when the path is blocked, and when the robot is farther than ``max(lookahead,
reach_radius)`` from the rest of the path (reason ``"off_path"``; also after backing up that far).

A failed plan keeps the previous path (or, before any, heads for the goal directly) and is
counted in :attr:`ViaPointNavigator.plan_failures`; it never raises. A via-point reached when
planning fails is passed all the same: the next via-point of the previous path becomes the
target, so the robot goes on along the path it had instead of waiting at the point. After a
failure A* backs off: the next call waits ``retry_min_steps`` control steps, and each further
failure in a row doubles the wait up to ``retry_max_steps``; via-points reached meanwhile are
passed without planning, and a blocked path waits for the retry. Calls made after a failure are
counted in :attr:`ViaPointNavigator.plan_retries`. A robot stuck where A* cannot start (its cell
inside the inflated obstacles) thus costs at most one A* call per ``retry_max_steps`` steps, not
one per step. None of this changes an episode in which A* never fails.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field, replace

import numpy as np

from sacnav.config import ConfigError, RobotConfig, check_probability
from sacnav.errors import reset_first
from sacnav.navigation.state import ScanGeometry
from sacnav.planning import Costmap, CostmapConfig, GridConfig, OccupancyGrid, PlannerConfig, plan_path, via_points
from sacnav.planning.path import cumulative_length, point_at, project


@dataclass
class NavigatorConfig:
    """Map, planner and via-point settings of :class:`ViaPointNavigator`."""

    resolution: float = 0.05  # m per grid cell
    map_size: tuple[float, float] = (24.0, 24.0)  # m, the grid, centred on the start pose
    via_spacing: float = 4.0  # m of path between via-points (thesis: 4 m)
    reach_radius: float = 0.5  # m, a via-point closer than this counts as reached
    check_every: int = 5  # control steps between checks that the path is still free
    margin: float = 0.05  # m, added to the robot's circumscribed radius for the lethal zone
    inflation_radius: float = 0.6  # m, graded cost reaches this far from obstacles
    cost_scaling: float = 5.0  # 1/m, decay of the graded cost (Nav2's cost_scaling_factor)
    graded_cost: bool = True  # False: only lethal cells, shortest paths hug the inflated obstacles
    cost_weight: float = 2.0  # weight of the graded cost in A*'s step cost (0: shortest path)
    retry_min_steps: int = 1  # control steps before the first retry after a failed plan
    retry_max_steps: int = 32  # longest wait between retries (the wait doubles per failure)
    lookahead: float = 0.0  # m; > 0: the target slides along the path this far ahead (a carrot)
    # m, world frame (x_min, y_min, x_max, y_max): the known extent of the workspace; the grid
    # covers it and what lies beyond counts as occupied. None: map_size centred on the start (thesis).
    bounds: tuple[float, float, float, float] | None = None
    # m: where A* finds no path with ``margin``, it tries once more with this smaller one before
    # the plan counts as failed (a gap the robot fits through but the margin closes). None: no retry.
    relaxed_margin: float | None = None
    # The grid's inverse sensor model (GridConfig.p_hit, p_miss): the probability of occupancy
    # that a ray's end point adds to its cell, and that each cell a ray crosses adds. With the
    # defaults (Thrun et al.'s, OctoMap's) and map_server's occupied threshold of 0.65, one ray
    # crossing a cell that one ray hit clears it (log-odds 0.85 - 0.41 = 0.44, p 0.61): a ray
    # grazing the corner of a wall from a new viewpoint erases the wall's end cell, and a gap
    # beside it opens and shuts as the robot moves.
    hit_probability: float = 0.7
    miss_probability: float = 0.4

    def validate(self) -> NavigatorConfig:
        for name in ("resolution", "via_spacing", "reach_radius", "cost_scaling"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"navigator.{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("margin", "cost_weight", "lookahead"):
            if not getattr(self, name) >= 0:
                raise ConfigError(f"navigator.{name} must be >= 0, got {getattr(self, name)!r}")
        if len(self.map_size) != 2 or min(self.map_size) <= 0:
            raise ConfigError(f"navigator.map_size must be two positive lengths (m), got {self.map_size!r}")
        if self.relaxed_margin is not None and not 0 <= self.relaxed_margin < self.margin:
            raise ConfigError(f"navigator.relaxed_margin must be >= 0 and below navigator.margin ({self.margin!r}), "
                              f"or null, got {self.relaxed_margin!r}")
        if self.bounds is not None:
            b = self.bounds
            if (len(b) != 4 or not all(isinstance(v, (int, float)) and np.isfinite(v) for v in b)
                    or not (b[0] < b[2] and b[1] < b[3])):
                raise ConfigError("navigator.bounds must be [x_min, y_min, x_max, y_max] (m, world frame) with "
                                  f"x_min < x_max and y_min < y_max, got {b!r}")
        # The grid's own bounds (GridConfig.validate), named as navigator keys.
        check_probability("navigator.hit_probability", self.hit_probability, 0.5, 1.0)
        check_probability("navigator.miss_probability", self.miss_probability, 0.0, 0.5)
        if self.check_every < 1:
            raise ConfigError(f"navigator.check_every must be >= 1, got {self.check_every!r}")
        if self.retry_min_steps < 1:
            raise ConfigError(f"navigator.retry_min_steps must be >= 1, got {self.retry_min_steps!r}")
        if self.retry_max_steps < self.retry_min_steps:
            raise ConfigError(f"navigator.retry_max_steps ({self.retry_max_steps!r}) must be >= "
                              f"navigator.retry_min_steps ({self.retry_min_steps!r})")
        return self


@dataclass
class PlanEvent:
    """One planning call, for logs and figures."""

    time: float  # s, episode time
    reason: str  # "start", "reached", "blocked" or "off_path"; a retry after a failure keeps its own reason
    found: bool
    duration: float  # s, wall-clock time of the A* call with the costmap
    via_points: np.ndarray = field(repr=False)


class ViaPointNavigator:
    """Online occupancy grid + A* + via-points (see the module docstring)."""

    def __init__(self, config: NavigatorConfig, robot: RobotConfig, scan: ScanGeometry):
        self.config = config.validate()
        self.robot = robot
        self.scan = scan
        self.costmap_config = CostmapConfig(
            robot_radius=robot.circumscribed_radius, margin=config.margin,
            inflation_radius=max(config.inflation_radius, robot.circumscribed_radius + config.margin),
            cost_scaling=config.cost_scaling if config.graded_cost else 0.0, unknown_is_free=True)
        self.relaxed_config = (None if config.relaxed_margin is None
                               else replace(self.costmap_config, margin=config.relaxed_margin))
        self.planner_config = PlannerConfig(cost_weight=config.cost_weight if config.graded_cost else 0.0)
        self.grid: OccupancyGrid | None = None
        self.events: list[PlanEvent] = []
        self._outside: np.ndarray | None = None  # cells beyond config.bounds (None: no bounds)
        self.path = np.zeros((1, 2))
        self._along = np.zeros(1)  # m of arc length at each path point
        self._progress = 0.0  # m along the path the robot has reached (see _take_path)

    # ------------------------------------------------------------------ episode
    def reset(self, pose: np.ndarray, goal: np.ndarray, ranges: np.ndarray, t: float = 0.0) -> np.ndarray:
        """Start an episode at ``pose`` (world frame) towards ``goal``; returns the first target."""
        c = self.config
        if c.bounds is None:
            size = np.asarray(c.map_size, dtype=np.float64)
            origin = np.asarray(pose[:2], dtype=np.float64) - size / 2
        else:
            lo, hi = np.asarray(c.bounds[:2], np.float64), np.asarray(c.bounds[2:], np.float64)
            for name, point in (("start", pose[:2]), ("goal", goal)):
                if not (np.all(point >= lo) and np.all(point <= hi)):
                    raise ConfigError(f"navigator.bounds {list(c.bounds)!r} must contain the {name}, "
                                      f"got {np.round(np.asarray(point, float), 3).tolist()}")
            # A ring of cells beyond the bounds holds them occupied, so the costmap inflates them
            # as it does a wall.
            pad = 2 * c.resolution
            origin, size = lo - pad, hi - lo + 2 * pad
        self.grid = OccupancyGrid(GridConfig(resolution=c.resolution, size=tuple(size), origin=tuple(origin),
                                             p_hit=c.hit_probability, p_miss=c.miss_probability))
        if c.bounds is not None:
            centres = self.grid.cell_to_world(np.moveaxis(np.indices((self.grid.ny, self.grid.nx)), 0, -1))
            self._outside = np.any((centres < lo) | (centres > hi), axis=-1)
        self.goal = np.asarray(goal, dtype=np.float64)
        self.events = []
        self.plan_failures = 0
        self.plan_retries = 0
        self.relaxed_plans = 0  # paths found only with relaxed_margin
        self._wait = 0  # control steps of the current back-off (0: the last plan succeeded)
        self._retry_at = 0  # step count from which A* may run again
        self._take_path(np.asarray([pose[:2], self.goal], dtype=np.float64))
        self.vias = self.goal[None].copy()
        self._steps = 0
        self.grid.update(np.asarray(pose, np.float64), ranges, self.scan.angles, self.scan.range_max)
        self._replan(pose, "start", t)
        return self.target

    @property
    def target(self) -> np.ndarray:
        """The current via-point (x, y), world frame: the goal the low-level controller sees."""
        return self.vias[0]

    @property
    def replans(self) -> int:
        """A* calls this episode, failed ones included."""
        return len(self.events)

    @property
    def paths_found(self) -> int:
        """A* calls this episode that found a path (each replaced the path followed)."""
        return self.replans - self.plan_failures

    def remaining_path(self, pose: np.ndarray) -> np.ndarray:
        """The path (N, 2) from its point nearest the robot on."""
        i = int(np.argmin(np.hypot(*(self.path - pose[:2]).T)))
        return self.path[i:]

    def remaining_length(self, pose: np.ndarray) -> float:
        """Path left to the goal from ``pose`` (m): to the nearest point of the stretch of path the
        robot has reached (see :meth:`_advance`), then along it. The whole path's nearest point
        would not do: where the path folds back past the robot (round a wall end), a step sideways
        would land on the return leg and read as metres of progress."""
        s, off = self._advance(np.asarray(pose, np.float64))
        return float(self._along[-1] - s + off)

    def update(self, pose: np.ndarray, ranges: np.ndarray, t: float = 0.0) -> np.ndarray:
        """Fold in a scan taken at ``pose``; replan if a via-point was reached or the path is
        blocked. Returns the current target."""
        if self.grid is None:
            raise RuntimeError("call reset() before update()")
        pose = np.asarray(pose, np.float64)
        self.grid.update(pose, ranges, self.scan.angles, self.scan.range_max)
        self._steps += 1
        if self.config.lookahead > 0:
            return self._follow_carrot(pose, t)
        final = len(self.vias) == 1
        may_plan = self._steps >= self._retry_at
        if not final and np.hypot(*(self.target - pose[:2])) < self.config.reach_radius:
            if not (may_plan and self._replan(pose, "reached", t)):
                self._pass_via_point(pose)
        elif may_plan and self._steps % self.config.check_every == 0 and self._blocked(pose):
            self._replan(pose, "blocked", t)
        return self.target

    # ------------------------------------------------------------------ carrot following
    def _follow_carrot(self, pose: np.ndarray, t: float) -> np.ndarray:
        c = self.config
        _, off = self._advance(pose)
        if self._steps >= self._retry_at:
            if self._progress >= c.via_spacing:
                self._replan(pose, "reached", t)
            elif off > max(c.lookahead, c.reach_radius):
                self._replan(pose, "off_path", t)
            elif self._steps % c.check_every == 0 and self._blocked(pose):
                self._replan(pose, "blocked", t)
        self._place_carrot()
        return self.target

    def _advance(self, pose: np.ndarray) -> tuple[float, float]:
        """Move the robot's progress along the path (m of arc length) to its nearest point, never
        back and at most a lookahead plus a metre at a time, so a path that folds back past the
        robot is not skipped. Returns that point's arc length (m) and the robot's distance (m) from
        that stretch of the path."""
        along = self._along
        first = max(int(np.searchsorted(along, self._progress, side="right")) - 1, 0)
        last = int(np.searchsorted(along, self._progress + self.config.lookahead + 1.0, side="right")) + 1
        s, distance, _ = project(self.path[first:last], pose[:2], along[first:last])
        self._progress = max(self._progress, s)
        return s, distance

    def _place_carrot(self) -> None:
        s = self._progress + self.config.lookahead
        if s >= self._along[-1]:
            self.vias = self.goal[None].copy()
        else:
            self.vias = np.asarray([point_at(self.path, s, self._along), self.goal], dtype=np.float64)

    def _take_path(self, path: np.ndarray) -> None:
        self.path = path
        self._along = cumulative_length(path)
        # m of arc length from the path's start that the robot has reached; never decreases (the
        # carrot's base in lookahead mode, the start of the remaining path in both modes)
        self._progress = 0.0

    # ------------------------------------------------------------------ planning
    def _grid(self) -> OccupancyGrid:
        return reset_first(self.grid)

    def _occupied(self) -> np.ndarray:
        """The grid's occupied cells, and those beyond ``bounds``."""
        occupied = self._grid().occupied()
        return occupied if self._outside is None else occupied | self._outside

    def _costmap(self, config: CostmapConfig | None = None) -> Costmap:
        """The costmap A* plans on (unknown cells free: only the occupied ones are obstacles)."""
        grid = self._grid()
        return Costmap(self._occupied(), grid.resolution, grid.origin, config or self.costmap_config)

    def _pass_via_point(self, pose: np.ndarray) -> None:
        """Take the next via-point of the current path beyond reach (A* failed or backs off)."""
        vias = self.vias[1:]
        while len(vias) > 1 and np.hypot(*(vias[0] - pose[:2])) < self.config.reach_radius:
            vias = vias[1:]
        self.vias = vias

    def _replan(self, pose: np.ndarray, reason: str, t: float) -> bool:
        """Run A* from ``pose``; whether it found a path."""
        if self._wait:
            self.plan_retries += 1
        t0 = time.perf_counter()
        result = plan_path(self._costmap(), pose[:2], self.goal, self.planner_config)
        if not result.found and self.relaxed_config is not None:
            result = plan_path(self._costmap(self.relaxed_config), pose[:2], self.goal, self.planner_config)
            self.relaxed_plans += result.found
        duration = time.perf_counter() - t0
        if result.found:
            self._take_path(result.path)
            if self.config.lookahead > 0:
                self._place_carrot()
            else:
                vias = via_points(result.path, self.config.via_spacing)
                # A via-point already within reach would be "reached" at once; skip it.
                while len(vias) > 1 and np.hypot(*(vias[0] - pose[:2])) < self.config.reach_radius:
                    vias = vias[1:]
                self.vias = vias
            self._wait = 0
        else:
            self.plan_failures += 1
            c = self.config
            self._wait = min(2 * self._wait, c.retry_max_steps) if self._wait else c.retry_min_steps
            self._retry_at = self._steps + self._wait
        self.events.append(PlanEvent(t, reason, result.found, duration, self.vias.copy()))
        return result.found

    def _blocked(self, pose: np.ndarray) -> bool:
        """Whether an occupied cell lies within the lethal radius of the rest of the path.

        The same test as the costmap's lethal zone, but only around the path's cells, so the check
        costs a gather instead of a distance transform of the whole map."""
        ahead = self.remaining_path(pose)
        r = self.costmap_config.inscribed
        # The cells right around the robot may be lethal while it squeezes past an obstacle;
        # only the path beyond the robot's own footprint counts.
        ahead = ahead[np.hypot(*(ahead - pose[:2]).T) > r]
        if not len(ahead):
            return False
        grid = self._grid()
        cells = grid.world_to_cell(ahead)
        cells = cells[grid.in_bounds(cells)]
        occupied = self._occupied()
        # Costmap.lethal: clearance (centre distance less half a cell) below the inscribed radius.
        idx = cells[:, None, :] + self._disc(r + 0.5 * grid.resolution, grid.resolution)[None]
        ny, nx = occupied.shape
        idx = idx.reshape(-1, 2)
        idx = idx[(idx[:, 0] >= 0) & (idx[:, 0] < ny) & (idx[:, 1] >= 0) & (idx[:, 1] < nx)]
        return bool(occupied[idx[:, 0], idx[:, 1]].any())

    @staticmethod
    @functools.lru_cache(maxsize=8)
    def _disc(radius: float, resolution: float) -> np.ndarray:
        """Cell offsets (K, 2) whose centres lie within ``radius`` (m) of a cell's centre."""
        n = int(np.ceil(radius / resolution))
        di, dj = np.mgrid[-n : n + 1, -n : n + 1]
        inside = np.hypot(di, dj) * resolution < radius
        return np.stack([di[inside], dj[inside]], axis=1)
