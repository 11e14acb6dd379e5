"""A log-odds occupancy grid built from 2D lidar scans, and its ROS ``nav_msgs/OccupancyGrid`` form.

Frames and indices. The grid covers the world-frame rectangle
``[x0, x0 + nx res) x [y0, y0 + ny res)`` with ``origin = (x0, y0)`` the *corner* of cell
``(0, 0)`` (as ROS's ``info.origin``, with zero yaw). Arrays are ``(ny, nx)``: cell ``(i, j)`` is
row ``i`` (y) and column ``j`` (x), its centre at ``(x0 + (j + 0.5) res, y0 + (i + 0.5) res)``.
:meth:`OccupancyGrid.world_to_cell` returns ``(i, j)`` pairs, :meth:`OccupancyGrid.cell_to_world`
takes them; ``(ny, nx)`` arrays flattened row-major (``data[i * nx + j]``) are exactly ROS's
``data``, which runs along x first, rows of increasing y, starting at the origin cell.

Update rule (the inverse sensor model of Thrun, Burgard and Fox, *Probabilistic Robotics*, ch. 9,
with OctoMap's per-scan bookkeeping). Each cell stores the log-odds ``l = log(p / (1 - p))`` of
being occupied, 0 (p = 0.5) before anything is seen. For one scan taken at pose ``(x, y, heading)``
every ray ``k`` runs from the sensor at world angle ``heading + angles[k]`` to its range:

- a *hit* (range below ``range_max``) adds ``l_occ`` to the cell holding the end point;
- every cell the ray crosses before its end point gets ``l_free``;
- a *max-range* ray (range >= ``range_max``, or not finite) marks no hit but still clears the cells
  up to ``range_max`` (``GridConfig.clear_max_range``; switch it off for sensors whose "no return"
  also means "absorbed").

Within one scan each cell is updated at most once, and a cell that is a hit of any ray of the scan
gets only the hit update: rays grazing a wall would otherwise erase the wall cells their
neighbours just hit, and the cells next to the sensor, crossed by hundreds of rays, would jump to
the clamp at once. Log-odds are clamped to ``[l_min, l_max]`` so that the map can still change
when the world does (a person walks away). The end point is moved ``1e-4`` m further along its ray
before it is binned, so that a hit on a wall face that lies exactly on a cell boundary lands in
the wall's cell. Ray traversal is the exact grid walk of Amanatides and Woo (1987), compiled with
numba; one 360-ray scan of an 8 m lidar takes well under a millisecond.

The pose comes from a :class:`PoseSource`: in simulation the true pose, on the robot a SLAM
estimate (Hector SLAM) that provides the same ``pose()`` call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numba
import numpy as np

from sacnav.config import ConfigError, check_positive, check_probability
from sacnav.sim.geometry import Shapes, rasterize


def logit(p: float) -> float:
    """Log-odds ``log(p / (1 - p))`` of a probability in (0, 1)."""
    return math.log(p / (1.0 - p))


@dataclass
class GridConfig:
    """Geometry and sensor model of an :class:`OccupancyGrid`.

    ``size`` is the extent (m) along x and y; the grid has ``ceil(size / resolution)`` cells each
    way. Probabilities are those of the inverse sensor model: ``p_hit`` for the end cell of a
    hit, ``p_miss`` for the cells a ray crosses, clamped to ``[p_min, p_max]``. A cell counts as
    occupied above ``occupied_threshold`` (0.65, map_server's) and free below ``free_threshold``:
    with the defaults one hit makes a cell occupied (p 0.7), one crossing leaves it undecided
    (0.4) and two make it free (0.31).
    """

    resolution: float = 0.05  # m per cell
    size: tuple[float, float] = (20.0, 20.0)  # m, (x extent, y extent)
    origin: tuple[float, float] = (0.0, 0.0)  # m, world position of the corner of cell (0, 0)
    p_hit: float = 0.7
    p_miss: float = 0.4
    p_min: float = 0.12
    p_max: float = 0.97
    occupied_threshold: float = 0.65
    free_threshold: float = 0.35
    clear_max_range: bool = True  # max-range rays clear the cells up to range_max

    def validate(self) -> GridConfig:
        """Check every value; raise :class:`~sacnav.config.ConfigError` naming the first bad one."""
        check_positive("grid.resolution", self.resolution)
        if len(self.size) != 2 or not all(math.isfinite(s) and s >= self.resolution for s in self.size):
            raise ConfigError(f"grid.size must be two extents (m) of at least one cell, got {self.size!r}")
        if len(self.origin) != 2 or not all(math.isfinite(o) for o in self.origin):
            raise ConfigError(f"grid.origin must be two finite coordinates (m), got {self.origin!r}")
        check_probability("grid.p_min", self.p_min, 0.0, 0.5)
        check_probability("grid.p_max", self.p_max, 0.5, 1.0)
        check_probability("grid.p_hit", self.p_hit, 0.5, 1.0)
        check_probability("grid.p_miss", self.p_miss, 0.0, 0.5)
        check_probability("grid.free_threshold", self.free_threshold, 0.0, 1.0)
        check_probability("grid.occupied_threshold", self.occupied_threshold, self.free_threshold, 1.0)
        return self

    @property
    def shape(self) -> tuple[int, int]:
        """``(ny, nx)`` cells."""
        nx = math.ceil(self.size[0] / self.resolution - 1e-9)
        ny = math.ceil(self.size[1] / self.resolution - 1e-9)
        return ny, nx



@runtime_checkable
class PoseSource(Protocol):
    """Where the mapper gets the sensor pose from: ``pose()`` -> ``(x m, y m, heading rad)``, world
    frame. In simulation :class:`EnvPoseSource` (the true pose); on the robot a SLAM estimate."""

    def pose(self) -> np.ndarray: ...


class StaticPoseSource:
    """A pose set by hand (``set``), e.g. from a log or a test."""

    def __init__(self, pose=(0.0, 0.0, 0.0)):
        self._pose = np.asarray(pose, float).copy()

    def set(self, pose) -> None:
        self._pose = np.asarray(pose, float).copy()

    def pose(self) -> np.ndarray:
        return self._pose.copy()


class EnvPoseSource:
    """The true robot pose of a sacnav environment (``env.unwrapped.physics.pose``)."""

    def __init__(self, env):
        self._env = env.unwrapped if hasattr(env, "unwrapped") else env

    def pose(self) -> np.ndarray:
        return np.asarray(self._env.physics.pose, float).copy()


@dataclass
class RosOccupancyGrid:
    """The fields of a ROS ``nav_msgs/OccupancyGrid`` (its ``info`` flattened).

    ``data`` int8, length ``width * height``, row-major from the origin cell (x fastest, rows of
    increasing y); -1 unknown, 0 to 100 occupancy probability in percent. ``origin`` is the pose
    ``(x, y, yaw)`` of the corner of cell (0, 0); this package writes and reads yaw 0 only.
    """

    resolution: float
    width: int
    height: int
    origin: tuple[float, float, float]
    data: np.ndarray = field(repr=False)
    frame_id: str = "map"

    def grid(self) -> np.ndarray:
        """``data`` as a (height, width) int8 array, row ``i`` at y index ``i``."""
        return np.asarray(self.data, np.int8).reshape(self.height, self.width)

    def to_dict(self) -> dict:
        """A plain dict shaped like the ROS message (``info`` and ``data``)."""
        return {
            "header": {"frame_id": self.frame_id},
            "info": {"resolution": self.resolution, "width": self.width, "height": self.height,
                     "origin": {"position": {"x": self.origin[0], "y": self.origin[1], "z": 0.0},
                                "orientation": _yaw_quaternion(self.origin[2])}},
            "data": np.asarray(self.data, np.int8).tolist(),
        }

    @classmethod
    def from_dict(cls, msg: dict) -> RosOccupancyGrid:
        """Inverse of :meth:`to_dict` (also takes a dict converted from a real ROS message)."""
        info = msg["info"]
        pos, q = info["origin"]["position"], info["origin"]["orientation"]
        yaw = 2.0 * math.atan2(q["z"], q["w"])
        return cls(float(info["resolution"]), int(info["width"]), int(info["height"]),
                   (float(pos["x"]), float(pos["y"]), yaw), np.asarray(msg["data"], np.int8),
                   msg.get("header", {}).get("frame_id", "map"))


def _yaw_quaternion(yaw: float) -> dict:
    return {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}


class CellFrame:
    """World <-> cell coordinates of a grid with ``origin`` (m, world position of the corner of
    cell (0, 0)), ``resolution`` (m per cell) and ``shape`` (ny, nx); cells are ``(i, j)`` =
    (row y, column x). Shared by :class:`OccupancyGrid` and the costmap built on it."""

    origin: np.ndarray
    resolution: float
    shape: tuple[int, int]

    def world_to_cell(self, xy) -> np.ndarray:
        """Integer ``(i, j)`` (row y, column x) of the cells holding world points ``xy`` (..., 2).

        Points off the grid give indices outside ``[0, ny) x [0, nx)``; see :meth:`in_bounds`.
        """
        xy = np.asarray(xy, float)
        jx = np.floor((xy[..., 0] - self.origin[0]) / self.resolution).astype(np.int64)
        iy = np.floor((xy[..., 1] - self.origin[1]) / self.resolution).astype(np.int64)
        return np.stack([iy, jx], axis=-1)

    def cell_to_world(self, ij) -> np.ndarray:
        """World ``(x, y)`` (m) of the centres of cells ``ij`` (..., 2) given as ``(i, j)``."""
        ij = np.asarray(ij, float)
        return np.stack([self.origin[0] + (ij[..., 1] + 0.5) * self.resolution,
                         self.origin[1] + (ij[..., 0] + 0.5) * self.resolution], axis=-1)

    def in_bounds(self, ij) -> np.ndarray:
        ij = np.asarray(ij)
        ny, nx = self.shape
        return (ij[..., 0] >= 0) & (ij[..., 0] < ny) & (ij[..., 1] >= 0) & (ij[..., 1] < nx)


class OccupancyGrid(CellFrame):
    """Log-odds occupancy grid over a world-frame rectangle; see the module docstring."""

    def __init__(self, config: GridConfig | None = None):
        self.config = cfg = (config or GridConfig()).validate()
        self.resolution = float(cfg.resolution)
        self.origin = np.asarray(cfg.origin, float)
        self.shape = cfg.shape
        self.logodds = np.zeros(self.shape, np.float32)
        self.seen = np.zeros(self.shape, bool)
        self.l_hit, self.l_miss = logit(cfg.p_hit), logit(cfg.p_miss)
        self.l_min, self.l_max = logit(cfg.p_min), logit(cfg.p_max)
        self.l_occupied, self.l_free = logit(cfg.occupied_threshold), logit(cfg.free_threshold)
        # Per-scan stamps: which scan last touched a cell (hit or crossed).
        self._stamp = np.zeros(self.shape, np.int32)
        self._scan_id = 0

    # ------------------------------------------------------------------ coordinates
    @property
    def nx(self) -> int:
        return self.shape[1]

    @property
    def ny(self) -> int:
        return self.shape[0]

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(x_min, x_max, y_min, y_max)`` in m, for ``imshow(..., origin="lower", extent=...)``."""
        x0, y0 = self.origin
        return x0, x0 + self.nx * self.resolution, y0, y0 + self.ny * self.resolution

    # ------------------------------------------------------------------ update
    def update(self, pose, ranges, angles, range_max: float) -> None:
        """Fuse one scan taken at ``pose`` (x, y, heading); ``angles`` in the robot frame (rad).

        Ranges >= ``range_max`` (or NaN/inf) are max-range rays: no hit, clearing up to
        ``range_max`` when ``config.clear_max_range``. Sensor positions off the grid are fine:
        only the cells on the grid are updated.
        """
        pose = np.asarray(pose, np.float64)
        ranges = np.ascontiguousarray(ranges, np.float64)
        angles = np.ascontiguousarray(angles, np.float64)
        if ranges.shape != angles.shape or ranges.ndim != 1:
            raise ValueError(f"ranges {ranges.shape} and angles {angles.shape} must be matching 1-D arrays")
        if not (math.isfinite(range_max) and range_max > 0):
            raise ValueError(f"range_max must be a positive number, got {range_max!r}")
        self._scan_id += 1
        if self._scan_id == np.iinfo(np.int32).max:
            self._stamp[:] = 0
            self._scan_id = 1
        _update_scan(self.logodds, self.seen, self._stamp, self._scan_id,
                     float(pose[0]), float(pose[1]), float(pose[2]), ranges, angles, float(range_max),
                     self.origin[0], self.origin[1], self.resolution,
                     self.l_hit, self.l_miss, self.l_min, self.l_max, bool(self.config.clear_max_range))

    def reset(self) -> None:
        """Forget everything (all cells unknown)."""
        self.logodds[:] = 0.0
        self.seen[:] = False

    # ------------------------------------------------------------------ queries
    def probability(self) -> np.ndarray:
        """Occupancy probability (ny, nx), 0.5 where nothing was seen."""
        return 1.0 / (1.0 + np.exp(-self.logodds.astype(np.float64)))

    def known(self) -> np.ndarray:
        """Cells that at least one ray has updated (or that a loaded map gives a value)."""
        return self.seen.copy()

    def occupied(self) -> np.ndarray:
        """Known cells with probability above ``occupied_threshold``."""
        return self.seen & (self.logodds > self.l_occupied)

    def free(self) -> np.ndarray:
        """Known cells with probability below ``free_threshold``."""
        return self.seen & (self.logodds < self.l_free)

    def copy(self) -> OccupancyGrid:
        out = OccupancyGrid(self.config)
        out.logodds[:] = self.logodds
        out.seen[:] = self.seen
        return out

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_occupied(cls, occupied: np.ndarray, config: GridConfig, known: np.ndarray | None = None) -> OccupancyGrid:
        """A grid whose ``occupied`` cells (ny, nx) are certain obstacles and the rest certain free
        space (or unknown where ``known`` is False), e.g. the true map of a layout."""
        grid = cls(config)
        occupied = np.asarray(occupied, bool)
        if occupied.shape != grid.shape:
            raise ValueError(f"occupied mask has shape {occupied.shape}, the grid {grid.shape} (ny, nx)")
        grid.logodds[:] = np.where(occupied, grid.l_max, grid.l_min)
        grid.seen[:] = True if known is None else np.asarray(known, bool)
        grid.logodds[~grid.seen] = 0.0
        return grid

    @classmethod
    def from_shapes(cls, shapes: Shapes, config: GridConfig) -> OccupancyGrid:
        """The true map of ``shapes`` (e.g. ``layout.static_solids``): a cell is occupied when its
        centre is inside a shape (or it holds the centre of a shape thinner than a cell), as
        :func:`sacnav.sim.geometry.rasterize`; everything else known free."""
        return cls.from_occupied(rasterize_shapes(shapes, config), config)

    @classmethod
    def from_layout(cls, layout, resolution: float = 0.05, border: float = 0.5) -> OccupancyGrid:
        """True map of a :class:`sacnav.sim.layouts.Layout`: its interior plus ``border`` (m) all
        round, so that the walls (outside ``[0, size]``) are on the map."""
        config = GridConfig(resolution=resolution, size=(layout.size[0] + 2 * border, layout.size[1] + 2 * border),
                            origin=(-border, -border))
        return cls.from_shapes(layout.static_solids, config)

    def to_ros(self, frame_id: str = "map") -> RosOccupancyGrid:
        """The map as ROS ``nav_msgs/OccupancyGrid`` fields: -1 unknown, else round(100 p)."""
        p = self.probability()
        data = np.where(self.seen, np.clip(np.rint(100.0 * p), 0, 100), -1).astype(np.int8)
        return RosOccupancyGrid(self.resolution, self.nx, self.ny, (float(self.origin[0]), float(self.origin[1]), 0.0),
                                data.reshape(-1), frame_id)

    @classmethod
    def from_ros(cls, msg: RosOccupancyGrid | dict, config: GridConfig | None = None) -> OccupancyGrid:
        """A grid from ROS fields (or their dict form); ``config`` supplies the sensor model (its
        geometry is replaced by the message's). Values 0 to 100 become probabilities clamped to
        ``[p_min, p_max]``; -1 unknown. Origins with a yaw are refused."""
        if isinstance(msg, dict):
            msg = RosOccupancyGrid.from_dict(msg)
        if abs(msg.origin[2]) > 1e-9:
            raise ValueError(f"only maps with origin yaw 0 are supported, got yaw {msg.origin[2]!r}")
        base = config or GridConfig()
        res = float(msg.resolution)
        cfg = GridConfig(**{**base.__dict__, "resolution": res, "size": (msg.width * res, msg.height * res),
                            "origin": (float(msg.origin[0]), float(msg.origin[1]))})
        grid = cls(cfg)
        if grid.shape != (msg.height, msg.width):
            raise ValueError(f"grid shape {grid.shape} does not match the message's {(msg.height, msg.width)}")
        values = msg.grid().astype(np.float64)
        if values.min(initial=0) < -1 or values.max(initial=0) > 100:
            raise ValueError("occupancy values must be -1 (unknown) or 0 to 100")
        grid.seen[:] = values >= 0
        p = np.clip(values / 100.0, 1e-6, 1 - 1e-6)
        grid.logodds[:] = np.where(grid.seen, np.clip(np.log(p / (1 - p)), grid.l_min, grid.l_max), 0.0)
        return grid


def rasterize_shapes(shapes: Shapes, config: GridConfig, inflation: float = 0.0) -> np.ndarray:
    """:func:`~sacnav.sim.geometry.rasterize` on the grid of ``config`` (any origin), (ny, nx)."""
    ny, nx = config.shape
    res = config.resolution
    shifted = Shapes(shapes.box_centers - np.asarray(config.origin), shapes.box_half, shapes.box_angles,
                     shapes.circle_centers - np.asarray(config.origin), shapes.circle_radii)
    mask = rasterize(shifted, (nx * res, ny * res), res, inflation)
    out = np.zeros((ny, nx), bool)
    h, w = min(ny, mask.shape[0]), min(nx, mask.shape[1])
    out[:h, :w] = mask[:h, :w]
    return out


def scan_hits(ranges, range_max: float | None = None) -> np.ndarray:
    """Boolean mask of the rays that hit something: a finite range below ``range_max``."""
    ranges = np.asarray(ranges, float)
    keep = np.isfinite(ranges)
    if range_max is not None:
        keep &= ranges < range_max - 1e-9
    return keep


def scan_to_points(pose, ranges, angles, range_max: float | None = None) -> np.ndarray:
    """World-frame end points (M, 2) of the rays that hit something (:func:`scan_hits`, in ray
    order), e.g. the obstacle points for :class:`~sacnav.planning.DWAController`."""
    pose = np.asarray(pose, float)
    ranges, angles = np.asarray(ranges, float), np.asarray(angles, float)
    keep = scan_hits(ranges, range_max)
    a = pose[2] + angles[keep]
    r = ranges[keep]
    return np.stack([pose[0] + r * np.cos(a), pose[1] + r * np.sin(a)], axis=1)


class ScanMapper:
    """An :class:`OccupancyGrid` fed from a :class:`PoseSource`: ``mapper.update(ranges)``."""

    def __init__(self, grid: OccupancyGrid, pose_source: PoseSource, angles: np.ndarray, range_max: float):
        self.grid, self.pose_source = grid, pose_source
        self.angles = np.ascontiguousarray(angles, np.float64)
        self.range_max = float(range_max)

    def update(self, ranges: np.ndarray) -> np.ndarray:
        """Fuse a scan at the source's current pose; returns that pose."""
        pose = self.pose_source.pose()
        self.grid.update(pose, ranges, self.angles, self.range_max)
        return pose


# ---------------------------------------------------------------------- numba kernel
@numba.njit(cache=True, nogil=True)
def _axis_crossing(d, g0, cell):  # pragma: no cover - compiled
    """Along one axis of a ray from ``g0`` (cells) in direction component ``d``: the ray length
    between two cell boundaries, and the length to the first boundary out of ``cell``."""
    if d == 0.0:
        return np.inf, np.inf
    t_d = abs(1.0 / d)
    return t_d, ((cell + 1 - g0) if d > 0 else (g0 - cell)) * t_d


@numba.njit(cache=True, nogil=True)
def _update_scan(logodds, seen, stamp, scan_id, px, py, heading, ranges, angles, range_max,
                 ox, oy, res, l_hit, l_miss, l_min, l_max, clear_max):  # pragma: no cover - compiled
    ny, nx = logodds.shape
    n = ranges.shape[0]
    inv = 1.0 / res
    # Hit cells first: they take precedence over crossings in this scan.
    for k in range(n):
        r = ranges[k]
        if not (r < range_max) or r != r:
            continue
        a = heading + angles[k]
        ex = px + (r + 1e-4) * math.cos(a)
        ey = py + (r + 1e-4) * math.sin(a)
        j = math.floor((ex - ox) * inv)
        i = math.floor((ey - oy) * inv)
        if 0 <= i < ny and 0 <= j < nx and stamp[i, j] != scan_id:
            stamp[i, j] = scan_id
            v = logodds[i, j] + l_hit
            logodds[i, j] = l_max if v > l_max else v
            seen[i, j] = True
    # Free space along each ray (Amanatides-Woo grid walk), stopping before the end cell.
    gx0 = (px - ox) * inv
    gy0 = (py - oy) * inv
    for k in range(n):
        r = ranges[k]
        hit = r < range_max and r == r
        if not hit:
            if not clear_max:
                continue
            r = range_max
        a = heading + angles[k]
        dx, dy = math.cos(a), math.sin(a)
        length = (r + 1e-4) * inv if hit else r * inv  # in cells
        j = math.floor(gx0)
        i = math.floor(gy0)
        ej = math.floor(gx0 + length * dx)
        ei = math.floor(gy0 + length * dy)
        step_j = 1 if dx > 0 else -1
        step_i = 1 if dy > 0 else -1
        t_dx, t_mx = _axis_crossing(dx, gx0, j)
        t_dy, t_my = _axis_crossing(dy, gy0, i)
        # At most |ej - j| + |ei - i| steps; cells with t < length are crossed.
        max_steps = abs(ej - j) + abs(ei - i)
        for _ in range(max_steps + 1):
            if i == ei and j == ej:
                if not hit and 0 <= i < ny and 0 <= j < nx and stamp[i, j] != scan_id:
                    # Max-range ray: its last cell is crossed too (no hit inside it).
                    stamp[i, j] = scan_id
                    v = logodds[i, j] + l_miss
                    logodds[i, j] = l_min if v < l_min else v
                    seen[i, j] = True
                break
            if 0 <= i < ny and 0 <= j < nx and stamp[i, j] != scan_id:
                stamp[i, j] = scan_id
                v = logodds[i, j] + l_miss
                logodds[i, j] = l_min if v < l_min else v
                seen[i, j] = True
            if t_mx < t_my:
                if t_mx > length:
                    break
                j += step_j
                t_mx += t_dx
            else:
                if t_my > length:
                    break
                i += step_i
                t_my += t_dy
