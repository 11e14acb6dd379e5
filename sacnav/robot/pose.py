"""Where the robot is: :class:`PoseEstimator` gives (x m, y m, heading rad) and takes the wheel
speeds the robot drives, so dead reckoning can integrate them; :class:`Odometry` (the robot's
estimate) and :class:`ReplayPose` (a recording's poses, for the dry run).

Unlike :class:`sacnav.planning.PoseSource`, which only gives a pose to the mapper, an estimator is
told every command the loop sends.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Protocol

import numpy as np

from sacnav.config import RobotConfig
from sacnav.sim.kinematics import body_velocity


class PoseEstimator(Protocol):
    """The robot's pose in the goal's frame, kept up to date with the wheel commands the loop sends."""

    def pose(self, now: float) -> np.ndarray:
        """(x m, y m, heading rad) at time ``now``."""
        ...

    def update(self, wheels: np.ndarray, now: float) -> None:
        """The (left, right) wheel speeds (rad/s) the robot drives from ``now`` on."""
        ...


class Odometry:
    """Dead reckoning from the wheel speeds the motors are expected to reach (the calibration's
    model of the sent PWM), with the simulator's skid-steer kinematics. Starts at ``start``.

    It drifts (wheel slip, the calibration's error): fine for short goals, not for long runs;
    a SLAM pose (the thesis used hector SLAM) can stand in by implementing :class:`PoseEstimator`.
    """

    def __init__(self, robot: RobotConfig, start: Sequence[float] = (0.0, 0.0, 0.0)):
        self.robot = robot
        self._pose = np.asarray(start, dtype=np.float64).copy()
        self._wheels = np.zeros(2)
        self._t: float | None = None

    def pose(self, now: float) -> np.ndarray:
        self._advance(now)
        return self._pose.copy()

    def update(self, wheels: np.ndarray, now: float) -> None:
        self._advance(now)
        self._wheels = np.asarray(wheels, dtype=np.float64).copy()

    def _advance(self, now: float) -> None:
        if self._t is not None and now > self._t:
            dt = now - self._t
            v, omega = (float(x) for x in body_velocity(self._wheels[0], self._wheels[1], self.robot))
            x, y, th = self._pose
            if abs(omega) < 1e-9:
                x, y = x + v * dt * math.cos(th), y + v * dt * math.sin(th)
            else:  # exact arc
                x += v / omega * (math.sin(th + omega * dt) - math.sin(th))
                y -= v / omega * (math.cos(th + omega * dt) - math.cos(th))
            self._pose = np.array([x, y, (th + omega * dt + math.pi) % (2 * math.pi) - math.pi])
        self._t = now if self._t is None else max(self._t, now)


class ReplayPose:
    """Poses of a recording, indexed like its scans (``index()`` gives the current scan)."""

    def __init__(self, poses: np.ndarray, index: Callable[[], int]):
        self.poses = np.asarray(poses, dtype=np.float64)
        self.index = index

    def pose(self, now: float) -> np.ndarray:
        return self.poses[min(max(self.index(), 0), len(self.poses) - 1)].copy()

    def update(self, wheels: np.ndarray, now: float) -> None:
        pass
