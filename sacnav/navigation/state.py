"""What a controller sees each control step, in simulation and on the robot."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sacnav.config import LidarConfig


@dataclass
class NavState:
    """The robot's state and its latest scan at one control step.

    Attributes:
        pose: (x m, y m, heading rad), world frame (from the simulator, or SLAM on the robot).
        wheels: (left, right) wheel speeds of the previous command, rad/s.
        velocity: (v m/s, omega rad/s), the robot-frame body velocity of that command.
        ranges: the full lidar scan (m), ray ``i`` at ``angles[i]`` (robot frame, counter-clockwise
            from straight ahead); rays that hit nothing read the lidar's maximum range.
        goal: (x, y) the final goal, world frame (m).
        time: s since the start of the episode.
    """

    pose: np.ndarray
    wheels: np.ndarray
    velocity: np.ndarray
    ranges: np.ndarray
    goal: np.ndarray
    time: float = 0.0


@dataclass(frozen=True)
class ScanGeometry:
    """Ray angles (rad, robot frame) and the range limits (m) of the lidar."""

    angles: np.ndarray
    range_min: float
    range_max: float

    @classmethod
    def uniform(cls, n_rays: int, range_min: float, range_max: float) -> ScanGeometry:
        """``n_rays`` rays evenly over 360 degrees, ray 0 straight ahead (the sacnav lidar)."""
        return cls(2 * np.pi * np.arange(n_rays) / n_rays, range_min, range_max)

    @classmethod
    def of(cls, lidar: LidarConfig) -> ScanGeometry:
        """The geometry of a simulated lidar (``env.lidar``)."""
        return cls.uniform(lidar.n_rays, lidar.range_min, lidar.range_max)
