"""Ours: the wheel command scaled down near obstacles (``action.slow_clearance``).

At 5 Hz and top speed the robot moves 5.5 cm per control step, as much as the planner's margin
round an obstacle; the classic controllers thread tight gaps at a crawl. This makes slowing down
part of the actuation: the chassis clearance ``c`` is the smallest, over the lidar's rays, of the
range less the distance from the chassis centre to its rectangular outline along that ray (m,
robot frame; the lidar sits at the centre), and both wheel speeds are multiplied by

    s(c) = m + (1 - m) min(max(c / c_slow, 0), 1)

with ``c_slow`` = ``slow_clearance`` and ``m`` = ``slow_min_scale``: 1 in the open, ``m`` at
contact. Scaling both wheels (``slow_mode=both``) keeps the command's curvature, so the robot drives
the arc the policy chose, slower, and turns slower too. ``slow_mode=forward`` scales only the mean
of the two wheel speeds and keeps their half-difference,

    left' = s v + w,  right' = s v - w,  v = (left + right) / 2,  w = (left - right) / 2,

so near a wall the robot creeps forward but still turns away at the rate the policy asked. The
scan is the one the policy acted on (the observation's), so the limit is causal and the same in
simulation and on the robot.
"""

from __future__ import annotations

import numpy as np

from sacnav.config import ActionConfig, RobotConfig


def chassis_extent(angles: np.ndarray, robot: RobotConfig) -> np.ndarray:
    """Distance (m) from the chassis centre to its ``length x width`` rectangle along each
    robot-frame ``angles`` (rad, 0 ahead): ``min(L/2 / |cos|, W/2 / |sin|)``."""
    c, s = np.abs(np.cos(angles)), np.abs(np.sin(angles))
    with np.errstate(divide="ignore"):
        along = np.where(c > 0, 0.5 * robot.length / c, np.inf)
        across = np.where(s > 0, 0.5 * robot.width / s, np.inf)
    return np.minimum(along, across)


class SpeedLimit:
    """``action.slow_clearance`` for one scan geometry (``angles``, rad, robot frame); the values
    are checked by :meth:`~sacnav.config.EnvConfig.validate`."""

    def __init__(self, config: ActionConfig, robot: RobotConfig, angles: np.ndarray):
        self.clearance_slow = float(config.slow_clearance)
        self.min_scale = float(config.slow_min_scale)
        self.forward_only = config.slow_mode == "forward"
        self.extent = chassis_extent(np.asarray(angles, np.float64), robot)

    @property
    def enabled(self) -> bool:
        return self.clearance_slow > 0

    def clearance(self, ranges: np.ndarray) -> float:
        """The chassis clearance (m, >= 0) in a scan of ``ranges`` (m, one per angle)."""
        return max(float(np.min(np.asarray(ranges, np.float64) - self.extent)), 0.0)

    def scale(self, ranges: np.ndarray) -> float:
        """``s(c)`` of the module docstring, in ``[slow_min_scale, 1]``; 1 when off."""
        if not self.enabled:
            return 1.0
        return self.min_scale + (1.0 - self.min_scale) * min(self.clearance(ranges) / self.clearance_slow, 1.0)

    def __call__(self, wheels: np.ndarray, ranges: np.ndarray) -> np.ndarray:
        """``wheels`` (left, right, rad/s) with :meth:`scale` of ``ranges`` applied to both, or to
        their mean only (``slow_mode=forward``)."""
        wheels = np.asarray(wheels, np.float64)
        if not self.enabled:
            return wheels
        scale = self.scale(ranges)
        if not self.forward_only:
            return wheels * scale
        forward, turn = 0.5 * (wheels[0] + wheels[1]), 0.5 * (wheels[0] - wheels[1])
        return np.array([scale * forward + turn, scale * forward - turn])
