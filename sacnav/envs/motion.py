"""People's motion per lidar bin, an optional part of the observation (``observation.motion``).

Each scan's end points (world frame) go through the same
:class:`~sacnav.navigation.tracking.ClusterTracker` as the safety filter's people prediction:
small clusters matched from one scan to the next, each with a velocity. For every pooled lidar
bin the entry is the *closing speed* (m/s) of the moving cluster whose return is nearest in that
bin: the component of its world-frame velocity along the line from it to the robot, positive
when it walks towards the robot, negative away; 0 where no moving cluster shows. It is the
person's own motion: the robot's is in the encoder entries. A frame stack already holds the bins
of four scans, from which an MLP could difference ranges itself; this hands it the tracked
velocity instead, which a moving robot's own range changes do not blur.

Built from the scan, the pose and the scan's time alone, so the simulator and the robot runtime
compute it with the same code, as every other entry of the observation.
"""

from __future__ import annotations

import numpy as np

from sacnav.config import LidarConfig
from sacnav.navigation.state import ScanGeometry
from sacnav.navigation.tracking import ClusterTracker, TrackingConfig
from sacnav.planning.grid import scan_hits, scan_to_points
from sacnav.sim.lidar import bin_ray_order


class MotionBins:
    """Closing speed (m/s) per pooled bin of ``lidar`` (see the module docstring); bounded by
    the tracker's ``max_speed``. Time must increase within an episode; a time earlier than the
    last one (a new episode, whose clock restarts) forgets the previous scan."""

    def __init__(self, lidar: LidarConfig, tracking: TrackingConfig | None = None):
        self.lidar = lidar
        self.tracker = ClusterTracker(tracking or TrackingConfig())
        self.bound = self.tracker.config.max_speed
        self.angles = ScanGeometry.of(lidar).angles
        # Each ray's pooled bin, as pool_min_bins groups them.
        per_bin = lidar.n_rays // lidar.n_bins
        self.ray_bin = np.empty(lidar.n_rays, np.intp)
        self.ray_bin[bin_ray_order(lidar.n_rays, lidar.n_bins)] = np.repeat(np.arange(lidar.n_bins), per_bin)
        self._time: float | None = None

    def reset(self) -> None:
        self.tracker.reset()
        self._time = None

    def __call__(self, pose: np.ndarray, ranges: np.ndarray, time: float) -> np.ndarray:
        """(n_bins,) closing speeds (m/s) for the scan ``ranges`` (m, robot frame, ray order) seen
        from ``pose`` (x m, y m, heading rad; world frame) at ``time`` s."""
        if self._time is not None and time < self._time:
            self.reset()
        self._time = time
        pose = np.asarray(pose, np.float64)
        ranges = np.asarray(ranges, np.float64)
        # The rays scan_to_points keeps, in its order, so that cluster indices map back to rays.
        rays = np.flatnonzero(scan_hits(ranges, self.lidar.range_max))
        points = scan_to_points(pose, ranges, self.angles, self.lidar.range_max)
        moving, _ = self.tracker.update(points, float(time))
        out = np.zeros(self.lidar.n_bins)
        if not moving:
            return out
        nearest = np.full(self.lidar.n_bins, np.inf)
        for cluster in moving:  # a few people at most; the per-point work is vectorised
            assert cluster.indices is not None
            r = rays[cluster.indices]
            towards = pose[:2] - cluster.points.mean(0)
            closing = float(cluster.velocity @ towards) / max(float(np.hypot(*towards)), 1e-9)
            mine = np.full(self.lidar.n_bins, np.inf)
            np.minimum.at(mine, self.ray_bin[r], ranges[r])
            closer = mine < nearest
            nearest[closer] = mine[closer]
            out[closer] = np.clip(closing, -self.bound, self.bound)
        return out
