"""The policy's observation, built by the same code in simulation and on the robot.

One frame (see :class:`sacnav.config.ObservationConfig`)::

    x, y            goal position relative to the robot (m), robot frame (x forward, y left)
                    or world axes
    alpha | sin, cos  bearing of the goal in the robot frame (rad), counter-clockwise from forward
    e1..e4          wheel speeds (rad/s): front-left, rear-left, front-right, rear-right
    X1..Xn          minimum lidar range per bin (m), bin 0 straight ahead, counter-clockwise
    V1..Vn          with ``observation.motion``: per bin, the closing speed (m/s) of the nearest
                    moving thing the scan tracker sees there, 0 where none (:mod:`sacnav.envs.motion`)

The observation is the last ``frame_stack`` frames, newest first, flattened. With
``observation.scale`` the goal offset and the bins are divided by the lidar's ``range_max`` and
the wheel speeds by ``max_wheel_speed`` and the closing speeds by the tracker's ``max_speed``,
so that every entry is of order one.
"""

from __future__ import annotations

from collections import deque

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from sacnav.config import EnvConfig, LidarConfig, ObservationConfig
from sacnav.envs.motion import MotionBins
from sacnav.sim.lidar import pool_min_bins


def relative_goal(pose: np.ndarray, goal: np.ndarray, frame: str = "robot") -> tuple[np.ndarray, float]:
    """Goal offset (m) in ``frame`` and the goal bearing alpha (rad, robot frame, in [-pi, pi)).

    ``pose`` is (x, y, heading) in the world frame, ``goal`` (x, y) in the world frame.
    """
    dx, dy = goal[0] - pose[0], goal[1] - pose[1]
    c, s = np.cos(pose[2]), np.sin(pose[2])
    xr, yr = c * dx + s * dy, -s * dx + c * dy
    offset = np.array([xr, yr]) if frame == "robot" else np.array([dx, dy])
    return offset, float(np.arctan2(yr, xr))


class ObservationBuilder:
    """Turns pose, goal, wheel speeds and a scan into frames, and stacks them."""

    def __init__(self, config: ObservationConfig, lidar: LidarConfig, max_wheel_speed: float,
                 encoder_bound: float | None = None, goal_bound: float = 100.0):
        self.config = config
        self.goal_bound = goal_bound
        self.lidar = lidar
        self.max_wheel_speed = max_wheel_speed
        self.encoder_bound = encoder_bound if encoder_bound is not None else max_wheel_speed
        n_orient = 1 if config.orientation == "angle" else 2
        self.n_bins = lidar.n_bins if config.lidar else 0
        self.motion = MotionBins(lidar) if config.motion else None
        self.n_motion = lidar.n_bins if self.motion is not None else 0
        self.frame_size = 2 + n_orient + 4 + self.n_bins + self.n_motion
        self.size = self.frame_size * config.frame_stack
        self._stack: deque[np.ndarray] = deque(maxlen=config.frame_stack)
        # Per-entry divisor of one frame (ones unless observation.scale).
        self.divisor = np.ones(self.frame_size)
        if config.scale:
            self.divisor[:2] = lidar.range_max
            self.divisor[2 + n_orient:6 + n_orient] = max_wheel_speed
            self.divisor[6 + n_orient:6 + n_orient + self.n_bins] = lidar.range_max
            if self.motion is not None:
                self.divisor[6 + n_orient + self.n_bins:] = self.motion.bound

    @classmethod
    def from_env_config(cls, config: EnvConfig, goal_bound: float = 100.0) -> ObservationBuilder:
        """The builder of the env described by ``config``, as the env itself and the robot runtime
        use it: wheel speeds bounded by the robot's limit for the previous-command encoders, by
        twice that for measured wheel speeds, which can exceed the command briefly when something
        pushes the robot."""
        limit = config.robot.max_wheel_speed
        encoder_bound = limit if config.observation.encoders == "previous_action" else 2 * limit
        return cls(config.observation, config.lidar, limit, encoder_bound, goal_bound=goal_bound)

    def frame_names(self) -> list[str]:
        """Names of the entries of one frame, in order (for logs)."""
        orient = ["alpha"] if self.config.orientation == "angle" else ["sin_alpha", "cos_alpha"]
        return ["goal_x", "goal_y", *orient, "e_fl", "e_rl", "e_fr", "e_rr", *(f"bin_{k}" for k in range(self.n_bins)),
                *(f"motion_{k}" for k in range(self.n_motion))]

    def space(self) -> spaces.Box:
        """Observation space: goal offsets within ``goal_bound`` (m, the map's diagonal in
        simulation), the rest bounded by construction."""
        low = [-self.goal_bound] * 2
        high = [self.goal_bound] * 2
        if self.config.orientation == "angle":
            low += [0.0]
            high += [2 * np.pi]
        else:
            low += [-1.0, -1.0]
            high += [1.0, 1.0]
        low += [-self.encoder_bound] * 4
        high += [self.encoder_bound] * 4
        low += [self.lidar.range_min] * self.n_bins
        high += [self.lidar.range_max] * self.n_bins
        if self.motion is not None:
            low += [-self.motion.bound] * self.n_motion
            high += [self.motion.bound] * self.n_motion
        reps = self.config.frame_stack
        lo, hi = np.array(low) / self.divisor, np.array(high) / self.divisor
        return spaces.Box(np.tile(lo.astype(np.float32), reps), np.tile(hi.astype(np.float32), reps),
                          dtype=np.float32)

    def frame(self, pose: np.ndarray, goal: np.ndarray, wheels: np.ndarray, ranges: np.ndarray | None,
              time: float | None = None) -> np.ndarray:
        """One frame from the robot pose and the goal (world frame), the (left, right) wheel speeds
        (rad/s) and a full scan (m, robot frame, counter-clockwise from straight ahead), seen at
        ``time`` (s; needed with ``observation.motion``, whose tracker compares scans over time).

        The pooled bins are kept in :attr:`last_bins` for the reward."""
        offset, alpha = relative_goal(pose, goal, self.config.goal_frame)
        if self.config.orientation == "angle":
            # [0, 2 pi), with the wrap-around the thesis found harmful (its Fig. 4.4).
            orient = [alpha % (2 * np.pi)]
        else:
            orient = [np.sin(alpha), np.cos(alpha)]
        wl, wr = np.minimum(np.maximum(wheels, -self.encoder_bound), self.encoder_bound)
        parts: list[npt.ArrayLike] = [offset, orient, (wl, wl, wr, wr)]
        if self.n_bins:
            parts.append(self.pool(ranges))
        if self.motion is not None:
            if time is None:
                raise ValueError("observation.motion needs the scan's time (s): pass frame(..., time=...)")
            assert ranges is not None  # pool() checked it
            parts.append(self.motion(pose, ranges, time))
        frame = np.concatenate(parts)
        if self.config.scale:
            frame = frame / self.divisor
        return frame.astype(np.float32)

    def pool(self, ranges: np.ndarray | None) -> np.ndarray:
        """The lidar's minimum range per bin; also stored in :attr:`last_bins`."""
        if ranges is None or np.shape(ranges) != (self.lidar.n_rays,):
            shape = () if ranges is None else np.shape(ranges)  # np.shape(None) == ()
            raise ValueError(f"expected a scan of {self.lidar.n_rays} ranges, got shape {shape}")
        self.last_bins = pool_min_bins(ranges, self.lidar.n_bins)
        return self.last_bins

    def reset(self, frame: np.ndarray) -> np.ndarray:
        """Start a new episode: the stack is filled with copies of the first frame."""
        self._stack.clear()
        for _ in range(self.config.frame_stack):
            self._stack.append(frame)
        return self.observation()

    def push(self, frame: np.ndarray) -> np.ndarray:
        self._stack.appendleft(frame)
        return self.observation()

    def observation(self) -> np.ndarray:
        """Stacked frames, newest first."""
        return np.concatenate(self._stack)
