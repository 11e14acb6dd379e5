"""Dynamic Window Approach (Fox, Burgard and Thrun 1997) local controller for the skid-steer robot,
with critics in the manner of Nav2's DWB.

Each control step:

1. *Dynamic window.* Forward speed ``v`` and yaw rate ``omega`` reachable within one control period
   from the current ``(v0, omega0)`` under the acceleration limits, ``v0 +- accel dt`` and
   ``omega0 +- yaw_accel dt``, intersected with ``[min_speed, max_speed]`` and ``[-max_yaw_rate,
   max_yaw_rate]``, sampled on a ``v_samples x omega_samples`` grid (0 and the current values are
   always among the samples when in the window). The skid-steer limit: both wheel speeds from
   :func:`sacnav.sim.kinematics.wheel_speeds` within ``max_wheel_speed``, i.e. ``|v| + |omega|
   chi B / 2 <= r w_max``; a sample outside it has its yaw rate clipped onto the limit.
   Near the end of the path the speed is capped at ``sqrt(2 accel d)`` so that the robot can stop
   at the goal.
2. *Rollout.* Every sample is held for ``horizon`` s from the current pose, the exact unicycle arc,
   evaluated every ``sim_dt`` s, all samples at once (numpy).
3. *Collision and clearance.* The obstacles are points in the world frame: the latest lidar end
   points (which include moving people), optionally with the occupied cells of a costmap near the
   robot. The clearance of a pose is the distance from its footprint to the nearest point: the
   circumscribed circle (``footprint="circle"``, the default: conservative, invariant under
   turning on the spot, the same radius as the global planner's inflation) or the chassis rectangle
   (``"rectangle"``, its exact signed distance). A trajectory whose clearance drops below
   ``safety_margin`` at any evaluated pose is rejected, unless the robot is already that close at
   the start and the trajectory never gets closer (so that it can always back away or turn).
   Clearances are computed up to ``clearance_scale + safety_margin`` (compiled with numba, points
   far from a rollout's bounding box skipped); beyond that they are reported as that cap.
4. *Local wavefront.* A ``local_size`` m square grid centred on the robot (``local_resolution``)
   blocks every cell whose centre is within the robot radius (less half a cell) of an obstacle
   point; an 8-connected Dijkstra from the *local target* gives every cell its distance (m) to it
   round the obstacles, the navigation function of Brock and Khatib's global dynamic window
   approach (1999) and the role of DWB's GoalDist critic. The local target is the path point
   ``lookahead`` m of arc length past the robot's projection on the path, moved on along the path
   while it is blocked (a person standing on the path), else back. Without it (straight-line
   distances, as the original DWA) a robot whose path runs into an obstacle that the global map
   does not hold stops in front of it: every way round starts by getting farther from the target.
5. *Scoring* (lower is better), every critic in its own unit, weighted:
   ``goal_weight`` x the wavefront distance (m) at the trajectory's end (bilinear; straight-line
   distance plus the grid's size where the wavefront does not reach), ``heading_weight`` x the
   angle (rad / pi) between the end heading and the wavefront's downhill direction there (towards
   the target where there is none), ``path_weight`` x the end point's distance (m) to the nearest
   unblocked point of the local stretch of path, ``clearance_weight`` x ``max(0, 1 - c /
   clearance_scale)`` for the trajectory's smallest clearance ``c``, and ``speed_weight`` x
   ``(max_speed - v) / max_speed``. The best admissible sample is the command.

When no sample is admissible (the robot is fast and boxed in) the command brakes as hard as the
window allows, straight on. Within ``goal_tolerance`` of the path's end it returns ``(0, 0)``.
The controller keeps no state between calls apart from the diagnostics in ``last``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from sacnav.config import ConfigError, RobotConfig, check_non_negative, check_positive
from sacnav.planning.path import cumulative_length, point_at, project
from sacnav.sim.geometry import wrap_angle

FOOTPRINTS = ("circle", "rectangle")


@dataclass
class DWAConfig:
    """Options of :class:`DWAController` (m, s, rad). ``None`` limits come from the robot."""

    max_speed: float | None = None  # m/s; None: robot.max_speed (r w_max)
    min_speed: float = 0.0  # m/s; negative allows reversing
    max_yaw_rate: float | None = None  # rad/s; None: turning on the spot at w_max, 2 r w_max / (chi B)
    accel: float = 0.5  # m/s^2
    yaw_accel: float = 3.0  # rad/s^2
    v_samples: int = 11
    omega_samples: int = 21
    horizon: float = 1.5  # s
    sim_dt: float = 0.1  # s between evaluated poses of a rollout
    footprint: str = "circle"
    safety_margin: float = 0.03  # m, least clearance of an admissible trajectory
    lookahead: float = 1.0  # m of arc length from the robot's projection to the local target
    goal_tolerance: float = 0.1  # m, stop within this of the path's end
    goal_weight: float = 1.0
    heading_weight: float = 0.4
    path_weight: float = 0.6
    clearance_weight: float = 0.5
    clearance_scale: float = 0.3  # m, clearance above which the clearance critic is 0
    speed_weight: float = 0.3
    local_resolution: float = 0.05  # m, cells of the local wavefront grid
    local_size: float = 4.0  # m, side of the local grid, centred on the robot

    def validate(self) -> DWAConfig:
        """Check every value; raise :class:`~sacnav.config.ConfigError` naming the first bad one."""
        if self.footprint not in FOOTPRINTS:
            raise ConfigError(f"unknown dwa.footprint {self.footprint!r}; valid choices: {', '.join(FOOTPRINTS)}")
        for key in ("accel", "yaw_accel", "horizon", "sim_dt", "lookahead", "goal_tolerance", "clearance_scale",
                    "local_resolution", "local_size"):
            check_positive(f"dwa.{key}", getattr(self, key))
        for key in ("safety_margin", "goal_weight", "heading_weight", "path_weight", "clearance_weight",
                    "speed_weight"):
            check_non_negative(f"dwa.{key}", getattr(self, key))
        for key in ("max_speed", "max_yaw_rate"):
            if getattr(self, key) is not None:
                check_positive(f"dwa.{key}", getattr(self, key))
        if not isinstance(self.min_speed, (int, float)) or not math.isfinite(self.min_speed):
            raise ConfigError(f"dwa.min_speed must be a finite number (m/s), got {self.min_speed!r}")
        if self.max_speed is not None and self.min_speed >= self.max_speed:
            raise ConfigError(f"dwa.min_speed ({self.min_speed}) must be below dwa.max_speed ({self.max_speed})")
        for key in ("v_samples", "omega_samples"):
            value = getattr(self, key)
            if not isinstance(value, int) or value < 2:
                raise ConfigError(f"dwa.{key} must be an integer >= 2, got {value!r}")
        if self.lookahead >= 0.5 * self.local_size:
            raise ConfigError(
                f"dwa.lookahead ({self.lookahead}) must be below half of dwa.local_size ({self.local_size})")
        if self.sim_dt > self.horizon:
            raise ConfigError(f"dwa.sim_dt ({self.sim_dt}) must not exceed dwa.horizon ({self.horizon})")
        return self


@dataclass
class DWADebug:
    """The last control step: samples (S, 2) as (v, omega), their rollouts (S, T, 3) world poses,
    total costs (S,) (inf when rejected), smallest clearances (S,), the chosen index (-1: braking)
    and the local target (2,)."""

    samples: np.ndarray
    trajectories: np.ndarray
    costs: np.ndarray
    clearance: np.ndarray
    best: int
    target: np.ndarray


class DWAController:
    """Dynamic Window Approach; see the module docstring. ``compute`` returns ``(v m/s, omega rad/s)``."""

    def __init__(self, config: DWAConfig | None = None, robot: RobotConfig | None = None, control_dt: float = 0.2):
        self.config = cfg = (config or DWAConfig()).validate()
        self.robot = robot or RobotConfig()
        if not (math.isfinite(control_dt) and control_dt > 0):
            raise ConfigError(f"control_dt must be a positive number (s), got {control_dt!r}")
        self.control_dt = float(control_dt)
        r = self.robot
        self.half_track = 0.5 * r.slip_factor * r.track_width  # m, omega -> wheel speed difference
        self.wheel_limit = r.wheel_radius * r.max_wheel_speed  # m/s, |v| + |omega| h must stay below
        self.max_speed = min(cfg.max_speed if cfg.max_speed is not None else r.max_speed, self.wheel_limit)
        self.max_yaw_rate = min(cfg.max_yaw_rate if cfg.max_yaw_rate is not None else math.inf,
                                self.wheel_limit / self.half_track)
        if cfg.min_speed >= self.max_speed:
            raise ConfigError(f"dwa.min_speed ({cfg.min_speed}) must be below the top speed {self.max_speed:.3f} m/s")
        self.times = np.arange(1, math.floor(cfg.horizon / cfg.sim_dt + 1e-9) + 1) * cfg.sim_dt
        self.radius = r.circumscribed_radius
        self.half_extents = np.array([0.5 * r.length, 0.5 * r.width])
        self.reach = self.max_speed * cfg.horizon + self.radius + cfg.clearance_scale + cfg.safety_margin
        self.local_cells = math.ceil(cfg.local_size / cfg.local_resolution)
        self.path_window = cfg.lookahead + 0.5 * cfg.local_size
        self.last: DWADebug | None = None

    # ------------------------------------------------------------------ sampling
    def window(self, velocity) -> np.ndarray:
        """Samples (S, 2) of (v, omega) reachable from ``velocity`` in one control period."""
        cfg, dt = self.config, self.control_dt
        v0, w0 = float(velocity[0]), float(velocity[1])
        v_lo, v_hi = max(cfg.min_speed, v0 - cfg.accel * dt), min(self.max_speed, v0 + cfg.accel * dt)
        if v_lo > v_hi:  # outside the limits already (e.g. pushed): head back towards them
            v_lo = v_hi = min(max(v0, cfg.min_speed), self.max_speed)
        w_lo = max(-self.max_yaw_rate, w0 - cfg.yaw_accel * dt)
        w_hi = min(self.max_yaw_rate, w0 + cfg.yaw_accel * dt)
        if w_lo > w_hi:
            w_lo = w_hi = min(max(w0, -self.max_yaw_rate), self.max_yaw_rate)
        vs = np.linspace(v_lo, v_hi, cfg.v_samples)
        ws = np.linspace(w_lo, w_hi, cfg.omega_samples)
        extra_v = [x for x in (0.0, v0) if v_lo <= x <= v_hi]
        extra_w = [x for x in (0.0, w0) if w_lo <= x <= w_hi]
        vs = np.unique(np.concatenate([vs, extra_v]))
        ws = np.unique(np.concatenate([ws, extra_w]))
        grid_v, grid_w = np.meshgrid(vs, ws, indexing="ij")
        v, w = grid_v.ravel(), grid_w.ravel()
        # Skid-steer wheel limit: clip the yaw rate onto |v| + |omega| h <= r w_max.
        w_cap = np.maximum(self.wheel_limit - np.abs(v), 0.0) / self.half_track
        w = np.clip(w, -w_cap, w_cap)
        samples = np.unique(np.stack([v, w], 1), axis=0)
        return samples

    def rollout(self, pose, samples: np.ndarray) -> np.ndarray:
        """World poses (S, T, 3) of each (v, omega) sample held from ``pose`` (exact arcs)."""
        return arc_rollout(pose, samples, self.times)

    # ------------------------------------------------------------------ control
    def compute(self, pose, velocity, path, obstacle_points, costmap=None) -> tuple[float, float]:
        """Command ``(v m/s, omega rad/s)`` for the robot at ``pose`` (x, y, heading) moving at
        ``velocity`` (v, omega), to follow ``path`` (N, 2) world m, avoiding ``obstacle_points``
        (M, 2) world m (lidar end points; max-range rays left out). With a ``costmap``, its
        occupied cells within reach are obstacles too."""
        cfg = self.config
        pose = np.asarray(pose, float)
        path = np.asarray(path, float).reshape(-1, 2)
        if len(path) == 0:
            raise ValueError("path must have at least one point")
        points = np.asarray(obstacle_points, float).reshape(-1, 2)
        if costmap is not None:
            points = np.concatenate([points, self._costmap_points(costmap, pose)])
        d = np.abs(points - pose[:2])
        # Everything on the local grid shapes the wavefront; only points within reach of a
        # rollout can change a clearance.
        half_grid = 0.5 * self.local_cells * cfg.local_resolution + self.radius
        on_local = np.ascontiguousarray(points[(d <= half_grid).all(1)])
        d = on_local - pose[:2]
        near = np.ascontiguousarray(on_local[(d * d).sum(1) < self.reach**2])

        cum = cumulative_length(path)
        s0, _, _ = project(path, pose[:2], cum)
        to_goal = float(np.hypot(*(path[-1] - pose[:2])))
        remaining = max(cum[-1] - s0, to_goal)
        if to_goal < cfg.goal_tolerance:
            self.last = None
            return 0.0, 0.0

        # Local grid around the robot: cells whose centre a robot disc there would overlap a point
        # are blocked; wavefront distances (m) to the local target and to the path go round them.
        n = self.local_cells
        res = cfg.local_resolution
        corner = pose[:2] - 0.5 * n * res
        blocked = _blocked_cells(on_local, corner[0], corner[1], res, n, self.radius - 0.5 * res)
        s_hi = min(s0 + cfg.lookahead, cum[-1])
        s_local = np.arange(max(s0 - 0.5, 0.0), min(s0 + self.path_window, cum[-1]) + 0.5 * res, 0.5 * res)
        local = point_at(path, s_local, cum)
        cells = np.floor((local - corner) / res).astype(np.int64)[:, ::-1]
        inside = (cells >= 0).all(1) & (cells < n).all(1)
        free = inside.copy()
        free[inside] = ~blocked[cells[inside, 0], cells[inside, 1]]
        # The local target: the look-ahead point, moved on along the path while a person or an
        # unmapped obstacle blocks it (then back, if the path beyond is blocked or off the grid).
        ahead = free & (s_local >= s_hi - 1e-9)
        behind = free & (s_local < s_hi - 1e-9)
        if remaining <= cfg.lookahead and free.any() and free[-1] and s_local[-1] >= cum[-1] - 1e-9:
            k = len(s_local) - 1
        elif ahead.any():
            k = int(np.argmax(ahead))
        elif behind.any():
            k = int(np.flatnonzero(behind)[-1])
        else:
            k = -1
        if remaining <= cfg.lookahead and k == len(s_local) - 1:
            target = path[-1]
        else:
            target = local[k] if k >= 0 else point_at(path, s_hi, cum)
        goal_field = _wavefront(blocked, cells[k : k + 1] if k >= 0 else cells[:0], res)

        samples = self.window(velocity)
        # Stop at the goal: cap the speed so that braking at `accel` ends there.
        v_cap = math.sqrt(2.0 * cfg.accel * max(remaining - 0.5 * cfg.goal_tolerance, 0.0))
        v_cap = max(v_cap, samples[:, 0].min())
        traj = self.rollout(pose, samples)
        clear, start_clear = _clearance(traj, near, pose, self.radius, self.half_extents,
                                        cfg.footprint == "rectangle", cfg.clearance_scale + cfg.safety_margin)
        admissible = clear >= min(cfg.safety_margin, start_clear - 1e-9)
        admissible &= samples[:, 0] <= v_cap + 1e-9

        end = traj[:, -1]
        rel = target - end[:, :2]
        straight = np.hypot(rel[:, 0], rel[:, 1])
        uv = (end[:, :2] - corner) / res - 0.5  # continuous cell coordinates (x, y)
        goal_cost, descent = _field_lookup(goal_field, uv)
        # Unreachable on the local grid (boxed in, or the target cut off): straight-line distance
        # plus a penalty of the grid's size, so that reachable ends always win.
        reachable = np.isfinite(goal_cost)
        goal_cost = np.where(reachable, goal_cost, straight + n * res)
        # Heading: against the wavefront's downhill direction (round obstacles), else the target's.
        direction = np.where(reachable & np.isfinite(descent), descent, np.arctan2(rel[:, 1], rel[:, 0]))
        heading_err = np.abs(wrap_angle(direction - end[:, 2]))
        heading_err = np.where(straight < 1e-6, 0.0, heading_err)
        # Path distance: to the nearest path point that is not blocked (all of them if none is free).
        ref = local[free] if free.any() else local
        dp = end[:, None, :2] - ref[None]
        path_cost = np.sqrt((dp * dp).sum(-1).min(1))
        clear_cost = np.maximum(0.0, 1.0 - np.minimum(clear, 1e9) / cfg.clearance_scale)
        speed_cost = (self.max_speed - samples[:, 0]) / self.max_speed
        costs = (cfg.goal_weight * goal_cost + cfg.heading_weight * heading_err / np.pi
                 + cfg.path_weight * path_cost + cfg.clearance_weight * clear_cost + cfg.speed_weight * speed_cost)
        costs = np.where(admissible, costs, np.inf)
        if np.isfinite(costs).any():
            best = int(np.argmin(costs))
            v, w = float(samples[best, 0]), float(samples[best, 1])
        else:
            best = -1
            v = float(samples[:, 0][np.argmin(np.abs(samples[:, 0]))])
            w = 0.0
        self.last = DWADebug(samples, traj, costs, clear, best, np.asarray(target, float))
        return v, w

    def _costmap_points(self, costmap, pose) -> np.ndarray:
        """Centres of the costmap's occupied cells within reach of the robot."""
        lo = costmap.world_to_cell(pose[:2] - self.reach)
        hi = costmap.world_to_cell(pose[:2] + self.reach) + 1
        ny, nx = costmap.shape
        i0, j0 = max(lo[0], 0), max(lo[1], 0)
        i1, j1 = min(hi[0], ny), min(hi[1], nx)
        if i0 >= i1 or j0 >= j1:
            return np.zeros((0, 2))
        ij = np.argwhere(costmap.occupied[i0:i1, j0:j1]) + np.array([i0, j0])
        return costmap.cell_to_world(ij).reshape(-1, 2)

_NEIGHBOURS = np.array([[-1, -1], [-1, 0], [-1, 1], [0, -1], [0, 1], [1, -1], [1, 0], [1, 1]])
_NEIGHBOUR_STEP = np.hypot(_NEIGHBOURS[:, 0], _NEIGHBOURS[:, 1])
_NEIGHBOUR_ANGLE = np.arctan2(_NEIGHBOURS[:, 0], _NEIGHBOURS[:, 1])  # rows are y


def arc_rollout(pose, samples: np.ndarray, times: np.ndarray) -> np.ndarray:
    """World poses (S, T, 3) of each (v m/s, omega rad/s) sample of ``samples`` (S, 2) held from
    ``pose`` (x, y, heading) for each of ``times`` (T,) s: exact unicycle arcs."""
    x0, y0, th0 = (float(p) for p in pose[:3])
    v, w = samples[:, :1], samples[:, 1:]
    t = np.asarray(times, float)[None]
    th = th0 + w * t
    small = np.abs(w) < 1e-6
    safe_w = np.where(small, 1.0, w)
    x = np.where(small, x0 + v * t * np.cos(th0 + 0.5 * w * t), x0 + v / safe_w * (np.sin(th) - math.sin(th0)))
    y = np.where(small, y0 + v * t * np.sin(th0 + 0.5 * w * t), y0 - v / safe_w * (np.cos(th) - math.cos(th0)))
    return np.stack([x, y, th], -1)


def trajectory_clearance(traj: np.ndarray, points: np.ndarray, pose, robot: RobotConfig, footprint: str,
                         cap: float) -> tuple[np.ndarray, float]:
    """Smallest clearance (m) between the robot's footprint (``"circle"``: circumscribed, or
    ``"rectangle"``: the chassis) along each rollout of ``traj`` (S, T, 3) and ``points`` (M, 2),
    world frame, capped at ``cap``; and that of ``pose``. DWA's collision test, for other users."""
    if footprint not in FOOTPRINTS:
        raise ConfigError(f"unknown footprint {footprint!r}; valid choices: {', '.join(FOOTPRINTS)}")
    half = np.array([0.5 * robot.length, 0.5 * robot.width])
    clear, start = _clearance(np.ascontiguousarray(traj, dtype=np.float64),
                              np.ascontiguousarray(np.asarray(points, np.float64).reshape(-1, 2)),
                              np.asarray(pose, np.float64), robot.circumscribed_radius, half,
                              footprint == "rectangle", float(cap))
    return clear, float(start)


def _field_lookup(field: np.ndarray, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bilinear value of a wavefront ``field`` (n, n) at continuous cell coordinates ``uv`` (S, 2)
    (x, y; cell centres at integers), the nearest cell's value where a corner is unreachable or off
    the grid (inf off the grid), and the downhill direction (rad) from the nearest cell (nan at a
    seed or where no neighbour is lower)."""
    n = field.shape[0]
    j0 = np.floor(uv[:, 0]).astype(np.int64)
    i0 = np.floor(uv[:, 1]).astype(np.int64)
    fu, fv = uv[:, 0] - j0, uv[:, 1] - i0
    ok = (j0 >= 0) & (i0 >= 0) & (j0 < n - 1) & (i0 < n - 1)
    j0c, i0c = np.clip(j0, 0, n - 2), np.clip(i0, 0, n - 2)
    f00, f01 = field[i0c, j0c], field[i0c, j0c + 1]
    f10, f11 = field[i0c + 1, j0c], field[i0c + 1, j0c + 1]
    with np.errstate(invalid="ignore"):
        bil = (f00 * (1 - fu) + f01 * fu) * (1 - fv) + (f10 * (1 - fu) + f11 * fu) * fv
    jn, in_ = np.rint(uv[:, 0]).astype(np.int64), np.rint(uv[:, 1]).astype(np.int64)
    on = (jn >= 0) & (in_ >= 0) & (jn < n) & (in_ < n)
    jn, in_ = np.clip(jn, 0, n - 1), np.clip(in_, 0, n - 1)
    nearest = np.where(on, field[in_, jn], np.inf)
    value = np.where(ok & np.isfinite(bil), bil, nearest)
    ni = np.clip(in_[:, None] + _NEIGHBOURS[:, 0], 0, n - 1)
    nj = np.clip(jn[:, None] + _NEIGHBOURS[:, 1], 0, n - 1)
    with np.errstate(invalid="ignore"):
        slope = (field[ni, nj] - nearest[:, None]) / _NEIGHBOUR_STEP
    k = np.argmin(np.where(np.isfinite(slope), slope, np.inf), axis=1)
    best = slope[np.arange(len(k)), k]
    direction = np.where(on & np.isfinite(nearest) & (best < 0), _NEIGHBOUR_ANGLE[k], np.nan)
    return value, direction


@numba.njit(cache=True, nogil=True)
def _blocked_cells(points, x0, y0, res, n, radius):  # pragma: no cover - compiled
    """(n, n) bool, row y: cells whose centre lies within ``radius`` of a point."""
    blocked = np.zeros((n, n), np.bool_)
    reach = math.ceil(radius / res) + 1
    r2 = radius * radius
    for k in range(points.shape[0]):
        px, py = points[k, 0], points[k, 1]
        cj = math.floor((px - x0) / res)
        ci = math.floor((py - y0) / res)
        for i in range(max(ci - reach, 0), min(ci + reach + 1, n)):
            dy = y0 + (i + 0.5) * res - py
            for j in range(max(cj - reach, 0), min(cj + reach + 1, n)):
                dx = x0 + (j + 0.5) * res - px
                if dx * dx + dy * dy <= r2:
                    blocked[i, j] = True
    return blocked


@numba.njit(cache=True, nogil=True)
def _less(a, b, fkey, g):  # pragma: no cover - compiled
    fa, fb = fkey[a], fkey[b]
    return fa < fb or (fa == fb and g[a] > g[b])


@numba.njit(cache=True, nogil=True)
def _sift_up(heap, pos, k, fkey, g):  # pragma: no cover - compiled
    node = heap[k]
    while k > 0:
        parent = (k - 1) >> 1
        other = heap[parent]
        if _less(node, other, fkey, g):
            heap[k] = other
            pos[other] = k
            k = parent
        else:
            break
    heap[k] = node
    pos[node] = k


@numba.njit(cache=True, nogil=True)
def _sift_down(heap, pos, k, size, fkey, g):  # pragma: no cover - compiled
    node = heap[k]
    while True:
        child = 2 * k + 1
        if child >= size:
            break
        if child + 1 < size and _less(heap[child + 1], heap[child], fkey, g):
            child += 1
        other = heap[child]
        if _less(other, node, fkey, g):
            heap[k] = other
            pos[other] = k
            k = child
        else:
            break
    heap[k] = node
    pos[node] = k


@numba.njit(cache=True, nogil=True)
def _wavefront(blocked, seeds, res):  # pragma: no cover - compiled
    """8-connected Dijkstra distances (m) over unblocked cells from the ``seeds`` (K, 2) (i, j),
    inf where unreachable; no corner cutting past blocked cells."""
    ny, nx = blocked.shape
    n = ny * nx
    dist = np.full(n, np.inf)
    state = np.zeros(n, np.uint8)
    heap = np.empty(n, np.int32)
    pos = np.empty(n, np.int32)
    size = 0
    for k in range(seeds.shape[0]):
        i, j = seeds[k, 0], seeds[k, 1]
        if blocked[i, j]:
            continue
        node = i * nx + j
        if state[node] == 0:
            dist[node] = 0.0
            state[node] = 1
            heap[size] = node
            pos[node] = size
            size += 1
    diag = res * math.sqrt(2.0)
    while size > 0:
        node = heap[0]
        size -= 1
        if size > 0:
            heap[0] = heap[size]
            pos[heap[0]] = 0
            _sift_down(heap, pos, 0, size, dist, dist)
        state[node] = 2
        ci, cj = node // nx, node % nx
        for di in range(-1, 2):
            for dj in range(-1, 2):
                if di == 0 and dj == 0:
                    continue
                ni, nj = ci + di, cj + dj
                if ni < 0 or ni >= ny or nj < 0 or nj >= nx or blocked[ni, nj]:
                    continue
                if di != 0 and dj != 0 and (blocked[ci, nj] or blocked[ni, cj]):
                    continue
                nb = ni * nx + nj
                if state[nb] == 2:
                    continue
                d = dist[node] + (diag if di != 0 and dj != 0 else res)
                if state[nb] == 0:
                    dist[nb] = d
                    state[nb] = 1
                    heap[size] = nb
                    pos[nb] = size
                    size += 1
                    _sift_up(heap, pos, size - 1, dist, dist)
                elif d < dist[nb]:
                    dist[nb] = d
                    _sift_up(heap, pos, pos[nb], dist, dist)
    return dist.reshape(ny, nx)


@numba.njit(cache=True, nogil=True)
def _clearance(traj, points, pose, radius, half, rectangle, cap):  # pragma: no cover - compiled
    """Smallest footprint clearance (m) of each rollout (S,), capped at ``cap``, and that of the
    start pose. A point farther than ``cap`` from a rollout's bounding box is skipped for it."""
    n_s, n_t = traj.shape[0], traj.shape[1]
    n_p = points.shape[0]
    out = np.full(n_s, cap)
    start = _pose_clearance(pose[0], pose[1], pose[2], points, radius, half, rectangle, cap, 0, n_p)
    reach = cap + radius
    for s in range(n_s):
        x_lo, x_hi, y_lo, y_hi = np.inf, -np.inf, np.inf, -np.inf
        for t in range(n_t):
            x_lo = min(x_lo, traj[s, t, 0])
            x_hi = max(x_hi, traj[s, t, 0])
            y_lo = min(y_lo, traj[s, t, 1])
            y_hi = max(y_hi, traj[s, t, 1])
        best = cap
        for k in range(n_p):
            px, py = points[k, 0], points[k, 1]
            if px < x_lo - reach or px > x_hi + reach or py < y_lo - reach or py > y_hi + reach:
                continue
            for t in range(n_t):
                c = _pose_clearance(traj[s, t, 0], traj[s, t, 1], traj[s, t, 2], points, radius, half, rectangle,
                                    best, k, k + 1)
                if c < best:
                    best = c
        out[s] = best
    return out, start


@numba.njit(cache=True, nogil=True, inline="always")
def _pose_clearance(x, y, th, points, radius, half, rectangle, bound, k0, k1):  # pragma: no cover - compiled
    """Footprint clearance at pose (x, y, th) to points[k0:k1], at most ``bound``."""
    best = bound
    if rectangle:
        c, s = math.cos(th), math.sin(th)
        for k in range(k0, k1):
            dx, dy = points[k, 0] - x, points[k, 1] - y
            qx = abs(c * dx + s * dy) - half[0]
            qy = abs(-s * dx + c * dy) - half[1]
            ox, oy = max(qx, 0.0), max(qy, 0.0)
            d = math.sqrt(ox * ox + oy * oy) + min(max(qx, qy), 0.0)
            if d < best:
                best = d
    else:
        for k in range(k0, k1):
            dx, dy = points[k, 0] - x, points[k, 1] - y
            d2 = dx * dx + dy * dy
            reach = best + radius
            if d2 < reach * reach:
                best = math.sqrt(d2) - radius
    return best
