"""A vectorised 2D lidar: exact ray casting against box edges and circles, and 18-bin pooling.

Instead of testing every ray against every shape, each edge and circle is projected onto the
lidar's angular grid: a shape not containing the sensor subtends an arc, and only the rays inside
that arc can hit it. The (shape, ray) pairs are built with one ``np.repeat`` and the nearest hit per
ray is a ``np.minimum.at``, so the cost grows with the number of rays that actually meet a shape,
not with rays x shapes.

Angle convention: robot frame, 0 = forward, counter-clockwise positive; ray ``i`` at
``i * 2 pi / n_rays``. See :class:`sacnav.config.LidarConfig` for the bin order.
"""

from __future__ import annotations

import functools

import numpy as np

from sacnav.config import LidarConfig
from sacnav.sim.geometry import Shapes

_TWO_PI = 2.0 * np.pi


class Lidar:
    """Casts ``n_rays`` rays from a pose against static segments and (moving) circles."""

    def __init__(self, config: LidarConfig):
        self.config = config
        self.n_rays = config.n_rays
        self.step = _TWO_PI / config.n_rays
        self._ray_offsets = np.arange(self.n_rays) * self.step
        doubled = np.arange(2 * self.n_rays) * self.step
        self._cos2, self._sin2 = np.cos(doubled), np.sin(doubled)
        self._seg = (np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)))
        self._static_circles = (np.zeros((0, 2)), np.zeros(0))

    def set_static(self, shapes: Shapes) -> None:
        """Register the static scene (boxes become their four edges)."""
        self._seg = shapes.segments()
        self._static_circles = (shapes.circle_centers.copy(), shapes.circle_radii.copy())

    def scan(
        self,
        origin: np.ndarray,
        heading: float,
        circles: tuple[np.ndarray, np.ndarray] | None = None,
        rng: np.random.Generator | None = None,
    ) -> np.ndarray:
        """Ranges (m), shape (n_rays,), from ``origin`` (world, m) with the robot at ``heading``.

        ``circles`` adds moving discs (centres (K, 2), radii (K,)), e.g. pedestrians. Noise and
        dropouts from the config are drawn from ``rng`` when given.
        """
        cfg = self.config
        ox, oy = float(origin[0]), float(origin[1])
        start, end, normal = self._seg
        centers, radii = self._static_circles
        if circles is not None and len(circles[1]):
            centers = np.concatenate([centers, circles[0]])
            radii = np.concatenate([radii, circles[1]])

        # Edges that face the sensor: the back faces of a closed box are always farther away.
        to_origin_x, to_origin_y = ox - start[:, 0], oy - start[:, 1]
        facing = normal[:, 0] * to_origin_x + normal[:, 1] * to_origin_y > 1e-12
        s0, s1, sn = start[facing], end[facing], normal[facing]
        a0 = np.arctan2(s0[:, 1] - oy, s0[:, 0] - ox)
        a1 = np.arctan2(s1[:, 1] - oy, s1[:, 0] - ox)
        # Edge arcs: from the endpoint angle going the short way round (< pi since the edge
        # does not contain the sensor).
        diff = (a1 - a0 + np.pi) % _TWO_PI - np.pi
        seg_lo = (np.minimum(a0, a0 + diff) - heading) / self.step

        rel = centers - (ox, oy)
        dist = np.hypot(rel[:, 0], rel[:, 1])
        near = dist - radii < cfg.range_max
        rel, dist, radii_n = rel[near], dist[near], radii[near]
        bearing = np.arctan2(rel[:, 1], rel[:, 0])
        half = np.arcsin(np.minimum(radii_n / np.maximum(dist, 1e-9), 1.0))
        circ_lo = (bearing - half - heading) / self.step

        lo = np.concatenate([seg_lo, circ_lo]) % self.n_rays
        width = np.concatenate([np.abs(diff), 2.0 * half]) / self.step
        owner, k = self._arc_rays(lo, width)
        n_seg_pairs = int(np.count_nonzero(owner < len(seg_lo)))

        # Arcs start in [0, n_rays) and span less than a half turn, so ray indices k stay below
        # 2 n_rays: work on a doubled ray table and fold it at the end instead of taking k % n.
        c, s = np.cos(heading), np.sin(heading)
        dir_x = c * self._cos2 - s * self._sin2
        dir_y = s * self._cos2 + c * self._sin2
        t = np.empty(len(k))
        # Edge: distance along the ray to the edge's line, n . (p - o) / (n . d).
        si, sk = owner[:n_seg_pairs], k[:n_seg_pairs]
        nx, ny = sn[:, 0], sn[:, 1]
        offset = nx * (s0[:, 0] - ox) + ny * (s0[:, 1] - oy)
        den = nx[si] * dir_x[sk] + ny[si] * dir_y[sk]
        t[:n_seg_pairs] = offset[si] / np.minimum(den, -1e-12)
        # Circle: nearer root of |o + t d - c|^2 = r^2.
        ci, ck = owner[n_seg_pairs:] - len(seg_lo), k[n_seg_pairs:]
        b = dir_x[ck] * rel[:, 0][ci] + dir_y[ck] * rel[:, 1][ci]
        cc = dist * dist - radii_n * radii_n
        t[n_seg_pairs:] = b - np.sqrt(np.maximum(b * b - cc[ci], 0.0))
        doubled = np.full(2 * self.n_rays, np.inf)
        np.minimum.at(doubled, k, t)
        ranges = np.minimum(doubled[: self.n_rays], doubled[self.n_rays :])

        hit = ranges <= cfg.range_max
        if rng is not None and cfg.noise_std > 0:
            ranges = ranges + np.where(hit, rng.normal(0.0, cfg.noise_std, self.n_rays), 0.0)
        if rng is not None and cfg.dropout_prob > 0:
            ranges = np.where(rng.random(self.n_rays) < cfg.dropout_prob, np.inf, ranges)
        # np.clip's Python-level overhead is several times that of two ufuncs on 360 values.
        return np.minimum(np.maximum(ranges, cfg.range_min), cfg.range_max)

    def _arc_rays(self, lo: np.ndarray, width: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(arc index, ray index) of every ray inside each arc ``[lo, lo + width]`` (ray units)."""
        first = np.ceil(lo)
        count = (np.floor(lo + width) - first + 1).astype(np.int64)
        np.maximum(count, 0, out=count)
        owner = np.repeat(np.arange(len(count)), count)
        start_minus_offset = first.astype(np.int64) - (np.cumsum(count) - count)
        return owner, np.arange(len(owner)) + start_minus_offset[owner]

    def ray_angles(self) -> np.ndarray:
        """Ray angles (rad) in the robot frame, shape (n_rays,)."""
        return self._ray_offsets.copy()


def pool_min_bins(ranges: np.ndarray, n_bins: int) -> np.ndarray:
    """Minimum range in each of ``n_bins`` equal sectors, bin 0 centred straight ahead.

    ``ranges`` (..., n_rays) ordered counter-clockwise from straight ahead. Bin ``k`` covers
    rays ``[k w - w/2, k w + w/2)`` with ``w = n_rays / n_bins`` rays.
    """
    ranges = np.asarray(ranges)
    n_rays = ranges.shape[-1]
    if n_rays % n_bins:
        raise ValueError(f"n_rays ({n_rays}) must be a multiple of n_bins ({n_bins})")
    per_bin = n_rays // n_bins
    order = bin_ray_order(n_rays, n_bins)
    return ranges[..., order].reshape(*ranges.shape[:-1], n_bins, per_bin).min(axis=-1)


@functools.lru_cache(maxsize=16)
def bin_ray_order(n_rays: int, n_bins: int) -> np.ndarray:
    """Ray indices grouped by bin: bin 0 starts half a bin clockwise of straight ahead."""
    return (np.arange(n_rays) - (n_rays // n_bins) // 2) % n_rays


def bin_center_angles(n_bins: int) -> np.ndarray:
    """Centre angle (rad, robot frame) of each pooled bin."""
    return np.arange(n_bins) * (_TWO_PI / n_bins)


def cast_reference(
    origin: np.ndarray, heading: float, shapes: Shapes, config: LidarConfig
) -> np.ndarray:
    """Slow per-ray reference caster (brute force over all edges and circles), for tests."""
    start, end, _ = shapes.segments()
    out = np.full(config.n_rays, np.inf)
    o = np.asarray(origin, float)
    for i in range(config.n_rays):
        ang = heading + i * _TWO_PI / config.n_rays
        d = np.array([np.cos(ang), np.sin(ang)])
        best = np.inf
        for p, q in zip(start, end, strict=True):
            e = q - p
            den = d[0] * e[1] - d[1] * e[0]
            if abs(den) < 1e-12:
                continue
            w = p - o
            t = (w[0] * e[1] - w[1] * e[0]) / den
            u = (w[0] * d[1] - w[1] * d[0]) / den
            if t >= 0 and -1e-9 <= u <= 1 + 1e-9:
                best = min(best, t)
        for c, r in zip(shapes.circle_centers, shapes.circle_radii, strict=True):
            rel = c - o
            b = d @ rel
            disc = b * b - (rel @ rel - r * r)
            if disc >= 0:
                t = b - np.sqrt(disc)
                if t >= 0:
                    best = min(best, t)
        out[i] = best
    return np.clip(out, config.range_min, config.range_max)
