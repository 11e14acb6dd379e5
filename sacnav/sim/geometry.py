"""Planar geometry of the worlds: oriented boxes and circles, vectorised with numpy.

All coordinates are in the world frame (m), angles in rad, counter-clockwise positive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles (rad) to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


@dataclass
class Shapes:
    """A set of oriented boxes and circles (world frame, m).

    ``box_centers`` (M, 2), ``box_half`` (M, 2) half extents along the box's own axes,
    ``box_angles`` (M,) rad; ``circle_centers`` (K, 2), ``circle_radii`` (K,).
    """

    box_centers: np.ndarray
    box_half: np.ndarray
    box_angles: np.ndarray
    circle_centers: np.ndarray
    circle_radii: np.ndarray

    @classmethod
    def empty(cls) -> Shapes:
        return cls(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0))

    @classmethod
    def concat(cls, parts: list[Shapes]) -> Shapes:
        if not parts:
            return cls.empty()
        return cls(
            np.concatenate([p.box_centers for p in parts]).reshape(-1, 2),
            np.concatenate([p.box_half for p in parts]).reshape(-1, 2),
            np.concatenate([p.box_angles for p in parts]),
            np.concatenate([p.circle_centers for p in parts]).reshape(-1, 2),
            np.concatenate([p.circle_radii for p in parts]),
        )

    @classmethod
    def boxes(cls, centers, half, angles=None) -> Shapes:
        centers = np.asarray(centers, float).reshape(-1, 2)
        half = np.asarray(half, float).reshape(-1, 2)
        angles = np.zeros(len(centers)) if angles is None else np.asarray(angles, float).reshape(-1)
        return cls(centers, half, angles, np.zeros((0, 2)), np.zeros(0))

    @classmethod
    def circles(cls, centers, radii) -> Shapes:
        centers = np.asarray(centers, float).reshape(-1, 2)
        radii = np.broadcast_to(np.asarray(radii, float), (len(centers),)).copy()
        return cls(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0), centers, radii)

    @property
    def n_boxes(self) -> int:
        return len(self.box_centers)

    @property
    def n_circles(self) -> int:
        return len(self.circle_centers)

    def box_corners(self) -> np.ndarray:
        """Corners (M, 4, 2), counter-clockwise."""
        signs = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], float)
        local = signs[None] * self.box_half[:, None, :]
        c, s = np.cos(self.box_angles), np.sin(self.box_angles)
        x = c[:, None] * local[..., 0] - s[:, None] * local[..., 1]
        y = s[:, None] * local[..., 0] + c[:, None] * local[..., 1]
        return np.stack([x, y], axis=-1) + self.box_centers[:, None, :]

    def segments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Box edges as (start (S, 2), end (S, 2), outward unit normal (S, 2)), S = 4 M."""
        corners = self.box_corners()
        start = corners.reshape(-1, 2)
        end = np.roll(corners, -1, axis=1).reshape(-1, 2)
        edge = end - start
        # Corners run counter-clockwise, so the outward normal is the edge turned clockwise.
        normal = np.stack([edge[:, 1], -edge[:, 0]], axis=1)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        return start, end, normal

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance (m) from each point (N, 2) to the nearest shape; negative inside."""
        d, _ = self.distance_and_gradient(points, per_shape=False)
        return d

    def distance_and_gradient(
        self, points: np.ndarray, per_shape: bool = True
    ) -> tuple[np.ndarray, np.ndarray]:
        """Signed distances and their unit gradients (pointing away from the shape).

        With ``per_shape`` returns (N, M + K) distances and (N, M + K, 2) gradients, boxes first;
        otherwise the minimum over shapes, (N,) and (N, 2). Points with no shapes get +inf.
        """
        points = np.asarray(points, float).reshape(-1, 2)
        n = len(points)
        dists, grads = [], []
        if self.n_boxes:
            c, s = np.cos(self.box_angles), np.sin(self.box_angles)
            rel = points[:, None, :] - self.box_centers[None]
            # Into each box's own frame.
            qx = c * rel[..., 0] + s * rel[..., 1]
            qy = -s * rel[..., 0] + c * rel[..., 1]
            dx = np.abs(qx) - self.box_half[:, 0]
            dy = np.abs(qy) - self.box_half[:, 1]
            ox, oy = np.maximum(dx, 0.0), np.maximum(dy, 0.0)
            outside = np.hypot(ox, oy)
            inside = np.minimum(np.maximum(dx, dy), 0.0)
            dists.append(outside + inside)
            sx, sy = np.where(qx >= 0, 1.0, -1.0), np.where(qy >= 0, 1.0, -1.0)
            safe = np.where(outside > 0, outside, 1.0)
            gx = np.where(outside > 0, ox / safe, (dx >= dy).astype(float)) * sx
            gy = np.where(outside > 0, oy / safe, (dx < dy).astype(float)) * sy
            grads.append(np.stack([c * gx - s * gy, s * gx + c * gy], axis=-1))
        if self.n_circles:
            rel = points[:, None, :] - self.circle_centers[None]
            norm = np.linalg.norm(rel, axis=-1)
            dists.append(norm - self.circle_radii)
            safe = np.where(norm > 1e-12, norm, 1.0)[..., None]
            grads.append(np.where(norm[..., None] > 1e-12, rel / safe, np.array([1.0, 0.0])))
        if not dists:
            if per_shape:
                return np.zeros((n, 0)), np.zeros((n, 0, 2))
            return np.full(n, np.inf), np.zeros((n, 2))
        d = np.concatenate(dists, axis=1)
        g = np.concatenate(grads, axis=1)
        if per_shape:
            return d, g
        i = np.argmin(d, axis=1)
        return d[np.arange(n), i], g[np.arange(n), i]

    def bounding_radii(self) -> np.ndarray:
        """Radius of each shape's circumscribed circle about its centre, boxes first."""
        return np.concatenate([np.linalg.norm(self.box_half, axis=1), self.circle_radii])

    def centers(self) -> np.ndarray:
        return np.concatenate([self.box_centers, self.circle_centers]).reshape(-1, 2)


def box_signed_distance(points: np.ndarray, center, half, angle: float) -> np.ndarray:
    """Signed distance (m) from points (N, 2) to one oriented box."""
    c, s = np.cos(angle), np.sin(angle)
    rx, ry = points[:, 0] - center[0], points[:, 1] - center[1]
    dx = np.abs(c * rx + s * ry) - half[0]
    dy = np.abs(-s * rx + c * ry) - half[1]
    return np.hypot(np.maximum(dx, 0.0), np.maximum(dy, 0.0)) + np.minimum(np.maximum(dx, dy), 0.0)


def rasterize(shapes: Shapes, size: tuple[float, float], resolution: float, inflation: float = 0.0) -> np.ndarray:
    """Boolean grid (ny, nx), True where a cell centre lies within ``inflation`` (m) of a shape.

    Cell ``(i, j)`` has its centre at ``((j + 0.5) res, (i + 0.5) res)`` in the world frame and the
    grid covers ``[0, size_x] x [0, size_y]``. Shapes are evaluated only over the cells of their
    inflated bounding boxes; circles, the many small shapes (table legs), all in one batch.
    """
    nx, ny = int(np.ceil(size[0] / resolution)), int(np.ceil(size[1] / resolution))
    grid = np.zeros((ny, nx), bool)

    def window(center: np.ndarray, reach: np.ndarray):
        """First cell index (x, y) and cell count of windows of half-size ``reach`` (K, 2)."""
        lo = np.floor((center - reach) / resolution - 0.5).astype(int)
        hi = np.ceil((center + reach) / resolution - 0.5).astype(int) + 1
        lo = np.clip(lo, 0, (nx, ny))
        return lo, np.clip(hi, 0, (nx, ny)) - lo

    c, s = np.abs(np.cos(shapes.box_angles)), np.abs(np.sin(shapes.box_angles))
    hx, hy = shapes.box_half[:, 0], shapes.box_half[:, 1]
    # Axis-aligned half extents of each rotated box, inflated.
    extents = np.stack([c * hx + s * hy, s * hx + c * hy], 1) + inflation
    for k in range(shapes.n_boxes):
        (j0, i0), (wj, wi) = window(shapes.box_centers[k], extents[k])
        if wj <= 0 or wi <= 0:
            continue
        xs = (np.arange(j0, j0 + wj) + 0.5) * resolution
        ys = (np.arange(i0, i0 + wi) + 0.5) * resolution
        pts = np.stack(np.broadcast_arrays(xs[None, :], ys[:, None]), -1).reshape(-1, 2)
        d = box_signed_distance(pts, shapes.box_centers[k], shapes.box_half[k], shapes.box_angles[k])
        grid[i0 : i0 + wi, j0 : j0 + wj] |= (d < inflation).reshape(wi, wj)

    if shapes.n_circles:
        reach = shapes.circle_radii + inflation
        lo, width = window(shapes.circle_centers, np.stack([reach, reach], 1))
        w = max(int(width.max()), 1)
        steps = np.arange(w)
        jj = lo[:, 0, None] + steps  # (K, w) column indices
        ii = lo[:, 1, None] + steps  # (K, w) row indices
        valid = (steps < width[:, 0, None])[:, None, :] & (steps < width[:, 1, None])[:, :, None]
        dx = (jj + 0.5) * resolution - shapes.circle_centers[:, 0, None]
        dy = (ii + 0.5) * resolution - shapes.circle_centers[:, 1, None]
        inside = dx[:, None, :] ** 2 + dy[:, :, None] ** 2 < reach[:, None, None] ** 2
        hit, a, b = np.nonzero(inside & valid)
        grid[ii[hit, a], jj[hit, b]] = True

    # A shape thinner than a cell may cover no cell centre: keep at least the cell of its centre.
    cells = np.floor(shapes.centers() / resolution).astype(int)
    on_grid = (cells >= 0).all(1) & (cells < (nx, ny)).all(1)
    grid[cells[on_grid, 1], cells[on_grid, 0]] = True
    return grid
