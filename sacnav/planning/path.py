"""Polyline paths: via-points by arc length, projection of a point onto a path, look-ahead points.

A path is an ``(N, 2)`` array of world points (m), traversed from ``path[0]`` to ``path[-1]``;
arc length ``s`` runs from 0 at ``path[0]`` to the path's length at ``path[-1]``.
"""

from __future__ import annotations

import numpy as np


def cumulative_length(path: np.ndarray) -> np.ndarray:
    """Arc length (m) at each vertex, shape (N,), starting at 0."""
    path = np.asarray(path, float)
    seg = np.hypot(*np.diff(path, axis=0).T) if len(path) > 1 else np.zeros(0)
    return np.concatenate([[0.0], np.cumsum(seg)])


def point_at(path: np.ndarray, s, cum: np.ndarray | None = None) -> np.ndarray:
    """Points (..., 2) at arc lengths ``s`` along ``path`` (clamped to ``[0, length]``)."""
    path = np.asarray(path, float)
    cum = cumulative_length(path) if cum is None else cum
    s = np.clip(np.asarray(s, float), 0.0, cum[-1])
    if len(path) == 1:
        return np.broadcast_to(path[0], (*s.shape, 2)).copy()
    return np.stack([np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])], axis=-1)


def via_points(path: np.ndarray, spacing: float = 4.0, min_last_gap: float = 0.0) -> np.ndarray:
    """Via-points (K, 2) every ``spacing`` m of arc length along ``path``, the last one exactly
    ``path[-1]`` (the goal).

    The k-th via-point is the path point at arc length ``k * spacing`` for every such length below
    the path's; then the goal. A via-point closer than ``min_last_gap`` (m, along the path) to the
    goal is dropped, so that the last leg is never a stub. A path of one point or of zero length
    gives just the goal.
    """
    path = np.asarray(path, float)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) == 0:
        raise ValueError(f"path must be a non-empty (N, 2) array, got shape {path.shape}")
    if not spacing > 0:
        raise ValueError(f"spacing must be positive (m), got {spacing!r}")
    cum = cumulative_length(path)
    total = cum[-1]
    n = int(np.floor(total / spacing))
    s = np.arange(1, n + 1) * spacing
    s = s[s < total - max(min_last_gap, 1e-9)]
    return np.concatenate([point_at(path, s, cum).reshape(-1, 2), path[-1:]])


def project(path: np.ndarray, point, cum: np.ndarray | None = None) -> tuple[float, float, int]:
    """Closest point of ``path`` to ``point``: (arc length s, distance m, segment index)."""
    path = np.asarray(path, float)
    p = np.asarray(point, float)[:2]
    cum = cumulative_length(path) if cum is None else cum
    if len(path) == 1:
        return 0.0, float(np.hypot(*(p - path[0]))), 0
    a, b = path[:-1], path[1:]
    ab = b - a
    den = np.maximum((ab * ab).sum(1), 1e-18)
    t = np.clip(((p - a) * ab).sum(1) / den, 0.0, 1.0)
    closest = a + t[:, None] * ab
    d = np.hypot(*(closest - p).T)
    k = int(np.argmin(d))
    return float(cum[k] + t[k] * np.sqrt(den[k])), float(d[k]), k


def distance_to_path(path: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance (m) from each point (M, 2) to the polyline ``path`` (N, 2)."""
    path = np.asarray(path, float)
    pts = np.asarray(points, float).reshape(-1, 2)
    if len(path) == 1:
        return np.hypot(*(pts - path[0]).T)
    a, b = path[:-1], path[1:]
    ab = b - a
    den = np.maximum((ab * ab).sum(1), 1e-18)
    rel = pts[:, None, :] - a[None]
    t = np.clip((rel * ab[None]).sum(-1) / den, 0.0, 1.0)
    diff = rel - t[..., None] * ab[None]
    return np.sqrt((diff * diff).sum(-1).min(1))
