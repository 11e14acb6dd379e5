"""A signed distance field on a grid: cheap clearance and repulsion for many queries per step.

Built once per episode from the exact shapes, then looked up by bilinear interpolation, which
costs the same whatever the number of obstacles.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from sacnav.sim.geometry import Shapes, rasterize


class DistanceField:
    """Signed distance (m) to the nearest obstacle over ``[0, size_x] x [0, size_y]``.

    Positive in free space, negative inside obstacles, ``error`` (m) the worst-case gap to the
    exact distance: a lookup minus ``error`` is a safe lower bound on the true clearance.
    """

    def __init__(self, shapes: Shapes, size: tuple[float, float], resolution: float = 0.05):
        self.resolution = res = resolution
        self.size = size
        occupied = rasterize(shapes, size, resolution)
        # Everything outside the grid counts as obstacle: pad with one occupied ring.
        padded = np.pad(occupied, 1, constant_values=True)
        outside = ndimage.distance_transform_edt(~padded) * res
        inside = ndimage.distance_transform_edt(padded) * res
        field = np.where(padded, -inside, outside)[1:-1, 1:-1]
        # Distances are between cell centres; the boundary lies half a cell from them.
        self.field = field - 0.5 * res
        self.grad_y, self.grad_x = np.gradient(self.field, res)
        # Cell-centre sampling of the boundary (half a cell diagonal) plus, for a query anywhere in
        # a cell, the same again between the query and the cell centre: the field is 1-Lipschitz.
        self.error = 1.5 * res
        self._lower = self.field - self.error
        self._inv_res = 1.0 / res

    def _bilinear(self, grid: np.ndarray, points: np.ndarray) -> np.ndarray:
        ny, nx = grid.shape
        u = np.clip(points[:, 0] / self.resolution - 0.5, 0.0, nx - 1.000001)
        v = np.clip(points[:, 1] / self.resolution - 0.5, 0.0, ny - 1.000001)
        j, i = u.astype(np.int64), v.astype(np.int64)
        fu, fv = u - j, v - i
        return ((grid[i, j] * (1 - fu) + grid[i, j + 1] * fu) * (1 - fv)
                + (grid[i + 1, j] * (1 - fu) + grid[i + 1, j + 1] * fu) * fv)

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Interpolated signed distance (m) at points (N, 2); points off the map are clamped."""
        return self._bilinear(self.field, np.asarray(points, float).reshape(-1, 2))

    def lower_bound(self, points: np.ndarray) -> np.ndarray:
        """A distance (m) at points (N, 2) never above the exact one: the value of the cell the
        point lies in minus :attr:`error`. One gather, for hard constraints in hot loops."""
        ny, nx = self.field.shape
        j = np.minimum(np.maximum((points[:, 0] * self._inv_res).astype(np.int64), 0), nx - 1)
        i = np.minimum(np.maximum((points[:, 1] * self._inv_res).astype(np.int64), 0), ny - 1)
        return self._lower[i, j]

    def gradient(self, points: np.ndarray) -> np.ndarray:
        """Unit direction (N, 2) of increasing distance, away from the nearest obstacle."""
        points = np.asarray(points, float).reshape(-1, 2)
        g = np.stack([self._bilinear(self.grad_x, points), self._bilinear(self.grad_y, points)], 1)
        return g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-9)
