"""Pure pursuit path follower (Coulter 1992), the obstacle-blind lower-bound baseline.

Each step the robot is projected onto the path and the *carrot* is the path point ``lookahead`` m
of arc length further on (the path's end once it is nearer than that). With ``alpha`` the carrot's
bearing in the robot frame and ``L`` its distance, the arc through it has curvature
``kappa = 2 sin(alpha) / L`` and the command is ``(v, v kappa)``:

- ``|alpha| > rotate_threshold`` (the carrot is behind or far to the side): turn on the spot,
  ``omega = clip(rotate_gain alpha, +-max_yaw_rate)``, ``v = 0``;
- otherwise ``v = max_speed min(1, d / slow_radius)`` (at least ``min_speed``), ``d`` the straight
  distance to the path's end, so that the robot slows down approaching the goal;
- within ``goal_tolerance`` of the end: ``(0, 0)``.

The command is scaled down, keeping its curvature, until both wheel speeds
(:func:`sacnav.sim.kinematics.wheel_speeds`) are within ``max_wheel_speed``. Obstacles are
ignored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sacnav.config import ConfigError, RobotConfig, check_positive
from sacnav.planning.path import cumulative_length, point_at, project


@dataclass
class PurePursuitConfig:
    """Options of :class:`PurePursuit` (m, s, rad). ``None`` limits come from the robot."""

    lookahead: float = 0.5  # m
    max_speed: float | None = None  # m/s; None: robot.max_speed
    min_speed: float = 0.03  # m/s, floor of the slow-down near the goal
    max_yaw_rate: float | None = None  # rad/s; None: the wheel limit on the spot
    rotate_threshold: float = math.radians(60.0)  # rad, turn on the spot beyond this bearing
    rotate_gain: float = 2.0  # 1/s, omega = gain * alpha when turning on the spot
    slow_radius: float = 0.6  # m, slow down linearly inside this distance to the goal
    goal_tolerance: float = 0.05  # m

    def validate(self) -> PurePursuitConfig:
        for key in ("lookahead", "rotate_gain", "slow_radius", "goal_tolerance"):
            check_positive(f"pure_pursuit.{key}", getattr(self, key))
        for key in ("max_speed", "max_yaw_rate"):
            if getattr(self, key) is not None:
                check_positive(f"pure_pursuit.{key}", getattr(self, key))
        if not (isinstance(self.min_speed, (int, float)) and 0 <= self.min_speed):
            raise ConfigError(f"pure_pursuit.min_speed must be a number >= 0, got {self.min_speed!r}")
        if not (isinstance(self.rotate_threshold, (int, float)) and 0 < self.rotate_threshold <= math.pi):
            raise ConfigError(f"pure_pursuit.rotate_threshold must be in (0, pi] rad, got {self.rotate_threshold!r}")
        return self


class PurePursuit:
    """Pure pursuit; ``compute(pose, path)`` returns ``(v m/s, omega rad/s)``."""

    def __init__(self, config: PurePursuitConfig | None = None, robot: RobotConfig | None = None):
        self.config = cfg = (config or PurePursuitConfig()).validate()
        self.robot = r = robot or RobotConfig()
        self.half_track = 0.5 * r.slip_factor * r.track_width
        self.wheel_limit = r.wheel_radius * r.max_wheel_speed
        self.max_speed = min(cfg.max_speed if cfg.max_speed is not None else r.max_speed, self.wheel_limit)
        self.max_yaw_rate = min(cfg.max_yaw_rate if cfg.max_yaw_rate is not None else math.inf,
                                self.wheel_limit / self.half_track)
        self.target: np.ndarray | None = None  # the last carrot, for plots

    def compute(self, pose, path) -> tuple[float, float]:
        cfg = self.config
        pose = np.asarray(pose, float)
        path = np.asarray(path, float).reshape(-1, 2)
        if len(path) == 0:
            raise ValueError("path must have at least one point")
        to_goal = float(np.hypot(*(path[-1] - pose[:2])))
        if to_goal < cfg.goal_tolerance:
            self.target = path[-1].copy()
            return 0.0, 0.0
        cum = cumulative_length(path)
        s0, _, _ = project(path, pose[:2], cum)
        target = path[-1] if to_goal <= cfg.lookahead else point_at(path, s0 + cfg.lookahead, cum)
        if float(np.hypot(*(target - pose[:2]))) < 1e-9:  # projection at the carrot: aim at the end
            target = path[-1]
        self.target = np.asarray(target, float).copy()
        dx, dy = target[0] - pose[0], target[1] - pose[1]
        alpha = (math.atan2(dy, dx) - pose[2] + math.pi) % (2 * math.pi) - math.pi
        if abs(alpha) > cfg.rotate_threshold:
            w = max(-self.max_yaw_rate, min(self.max_yaw_rate, cfg.rotate_gain * alpha))
            return 0.0, w
        dist = math.hypot(dx, dy)
        v = max(cfg.min_speed, self.max_speed * min(1.0, to_goal / cfg.slow_radius))
        v = min(v, self.max_speed)
        w = v * 2.0 * math.sin(alpha) / dist
        # Keep the curvature, respect the yaw-rate and wheel limits.
        scale = 1.0
        if abs(w) > self.max_yaw_rate:
            scale = self.max_yaw_rate / abs(w)
        need = abs(v) + abs(w) * self.half_track
        if need * scale > self.wheel_limit:
            scale = self.wheel_limit / need
        return v * scale, w * scale
