"""A planning costmap from an occupancy grid: lethal obstacles, the robot's inflated zone, and a
graded cost that decays away from obstacles, in the manner of Nav2's inflation layer.

Per cell (Nav2's cost values, 0 to 254):

- ``LETHAL`` (254): the cell is occupied (:meth:`OccupancyGrid.occupied`). Unknown cells are free
  when ``unknown_is_free`` (the thesis's A* and the default) and lethal otherwise.
- ``INSCRIBED`` (253): not occupied but closer than ``inscribed = robot_radius + margin`` to an
  occupied cell: the robot's circle centred there would touch an obstacle.
- otherwise ``252 exp(-cost_scaling (d - inscribed))`` (rounded down) for ``d <= inflation_radius``
  and 0 beyond (Nav2's ``InflationLayer::computeCost``); no graded cost when ``inflation_radius <=
  inscribed`` or ``cost_scaling == 0``.

``d`` is the clearance of the cell centre: the Euclidean distance from it to the centre of the
nearest occupied cell minus half a cell (that cell's obstacle may reach its near edge), from
``scipy.ndimage.distance_transform_edt``; occupied cells have clearance 0. The grid's border is not
an obstacle: cells off the grid are simply not part of the search.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from sacnav.config import ConfigError, RobotConfig
from sacnav.planning.grid import CellFrame, OccupancyGrid

LETHAL = 254
INSCRIBED = 253
MAX_NON_LETHAL = 252


@dataclass
class CostmapConfig:
    """Inflation of a :class:`Costmap` (m, 1/m)."""

    robot_radius: float = RobotConfig().circumscribed_radius  # m, circumscribed radius of the footprint
    margin: float = 0.05  # m, extra clearance added to the robot radius
    inflation_radius: float = 0.6  # m, graded cost out to here (<= robot_radius + margin: none)
    cost_scaling: float = 5.0  # 1/m, exponential decay rate of the graded cost
    unknown_is_free: bool = True  # unknown cells free (thesis) or lethal

    @classmethod
    def for_robot(cls, robot: RobotConfig, **overrides) -> CostmapConfig:
        """A config with ``robot_radius`` the robot's circumscribed radius."""
        return cls(robot_radius=robot.circumscribed_radius, **overrides)

    @property
    def inscribed(self) -> float:
        """Radius (m) of the lethal zone around each occupied cell."""
        return self.robot_radius + self.margin

    def validate(self) -> CostmapConfig:
        """Check every value; raise :class:`~sacnav.config.ConfigError` naming the first bad one."""
        for key in ("robot_radius", "margin", "inflation_radius", "cost_scaling"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ConfigError(f"costmap.{key} must be a number >= 0, got {value!r}")
        return self


class Costmap(CellFrame):
    """Costs (ny, nx) uint8 on an :class:`OccupancyGrid`'s cells; see the module docstring.

    Attributes: ``cost`` (uint8, 0 to 254), ``clearance`` (float64 m, 0 on occupied cells),
    ``occupied`` (bool: the lethal cells, unknown included when not ``unknown_is_free``),
    ``lethal`` (bool: cost >= INSCRIBED), ``resolution``, ``origin``, ``shape``.
    """

    def __init__(self, occupied: np.ndarray, resolution: float, origin, config: CostmapConfig | None = None):
        self.config = cfg = (config or CostmapConfig()).validate()
        self.resolution = float(resolution)
        self.origin = np.asarray(origin, float)
        self.occupied = np.ascontiguousarray(occupied, bool)
        self.shape = self.occupied.shape
        res = self.resolution
        if self.occupied.any():
            d = ndimage.distance_transform_edt(~self.occupied) * res - 0.5 * res
            self.clearance = np.where(self.occupied, 0.0, np.maximum(d, 0.0))
        else:
            self.clearance = np.full(self.shape, np.inf)
        cost = np.zeros(self.shape, np.uint8)
        r_in = cfg.inscribed
        if cfg.inflation_radius > r_in and cfg.cost_scaling > 0:
            band = self.clearance <= cfg.inflation_radius
            graded = np.floor(MAX_NON_LETHAL * np.exp(-cfg.cost_scaling * (self.clearance[band] - r_in)))
            cost[band] = np.minimum(graded, MAX_NON_LETHAL).astype(np.uint8)
        cost[self.clearance < r_in] = INSCRIBED
        cost[self.occupied] = LETHAL
        self.cost = cost
        self.lethal = cost >= INSCRIBED
        self._padded: tuple[np.ndarray, np.ndarray, int] | None = None
        self._labels: dict[str, np.ndarray] = {}

    def components(self, through_inflated: bool) -> np.ndarray:
        """Labels (ny, nx) int32 of the 8-connected components of the cells outside the inflated
        zone (``through_inflated=False``) or of all cells not occupied (True); 0 on the others.
        Two cells in different components have no path between them (the search's moves are
        8-neighbour moves within these sets), which lets a hopeless search stop at once.
        Computed once per costmap."""
        key = "inflated" if through_inflated else "free"
        if key not in self._labels:
            mask = self.cost != LETHAL if through_inflated else self.cost < INSCRIBED
            self._labels[key] = ndimage.label(mask, np.ones((3, 3), bool))[0].astype(np.int32)
        return self._labels[key]

    def padded(self) -> tuple[np.ndarray, np.ndarray, int]:
        """``cost`` and ``clearance`` with a one-cell LETHAL border, flattened, and their row
        length: the search's layout (computed once per costmap; do not modify ``cost`` after)."""
        if self._padded is None:
            cost = np.pad(self.cost, 1, constant_values=LETHAL).ravel()
            clear = np.pad(np.where(np.isfinite(self.clearance), self.clearance, 1e300), 1).ravel()
            self._padded = (cost, clear, self.shape[1] + 2)
        return self._padded

    @classmethod
    def from_grid(cls, grid: OccupancyGrid, config: CostmapConfig | None = None) -> Costmap:
        """Costmap of ``grid``'s occupied cells (and unknown ones unless ``unknown_is_free``)."""
        cfg = (config or CostmapConfig()).validate()
        occupied = grid.occupied()
        if not cfg.unknown_is_free:
            occupied = occupied | ~grid.known()
        return cls(occupied, grid.resolution, grid.origin, cfg)

    def clearance_at(self, xy) -> np.ndarray:
        """Clearance (m) of the cells holding world points ``xy`` (..., 2); 0 off the grid."""
        ij = self.world_to_cell(xy)
        ok = self.in_bounds(ij)
        out = np.zeros(ij.shape[:-1])
        out[ok] = self.clearance[ij[ok][:, 0], ij[ok][:, 1]]
        return out

    def cost_at(self, xy) -> np.ndarray:
        """Cost of the cells holding world points ``xy`` (..., 2); LETHAL off the grid."""
        ij = self.world_to_cell(xy)
        ok = self.in_bounds(ij)
        out = np.full(ij.shape[:-1], LETHAL, np.uint8)
        out[ok] = self.cost[ij[ok][:, 0], ij[ok][:, 1]]
        return out

    @property
    def extent(self) -> tuple[float, float, float, float]:
        ny, nx = self.shape
        x0, y0 = self.origin
        return x0, x0 + nx * self.resolution, y0, y0 + ny * self.resolution
