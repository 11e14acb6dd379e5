"""A safety filter for a learned policy: the least change to its wheel command that keeps the
robot clear of what the lidar sees.

Each control step the policy's command (left, right wheel speeds, rad/s) is held for ``horizon``
s from the current pose, as an exact arc of its body velocity, and its footprint's clearance to
the latest scan's end points (people included, where they are now) is checked along it, the
test that :class:`~sacnav.planning.DWAController` applies to its own samples. A command whose
clearance stays at or above ``safety_margin`` (or, where the robot is already closer than that,
one that never gets closer) passes unchanged. Otherwise the filter takes, of a
``wheel_samples`` x ``wheel_samples`` grid of wheel commands over the robot's limits, the
admissible one nearest to the policy's in wheel-speed space (the policy still decides where to
go; the filter only removes what would hit something within the horizon); standing still is
always among them. This is action projection in the manner of a safety shield for
RL, not a second planner: it never steers towards a goal of its own.

Held arcs are a model: the policy changes its command every step, and by default the filter
sees only the current scan, with everything held where it is, so it removes imminent contacts,
not every collision. With ``predict_moving`` it also tracks small clusters of the scan from one
scan to the next (:class:`~sacnav.navigation.tracking.ClusterTracker`) and checks each command
against where the moving ones will be if they keep their velocity (a person walking at the robot
is checked where it will be, not where it is). Then standing still need not be admissible; if no
command is, the commands that keep clear the longest (the most checked poses of the horizon) are
the options, and the nearest to the policy's is sent, which may drive the robot out of a
walker's way. ``moving_horizon`` checks the moving clusters further ahead than the furniture, and
``moving_margin`` keeps a wider berth from them than ``safety_margin``; both are off by default
(docs/benchmarks.md, "the filter's escape and a berth from people").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sacnav.config import ConfigError, RobotConfig, check_non_negative, check_positive
from sacnav.navigation.state import NavState, ScanGeometry
from sacnav.navigation.tracking import ClusterTracker, MovingCluster, TrackingConfig
from sacnav.planning import scan_to_points
from sacnav.planning.dwa import FOOTPRINTS, arc_rollout, trajectory_clearance
from sacnav.sim.kinematics import body_velocity


@dataclass
class ShieldConfig:
    """Options of :class:`SafetyShield` (m, s)."""

    horizon: float = 1.0  # s a command is held for in the check
    sim_dt: float = 0.1  # s between checked poses
    safety_margin: float = 0.03  # m, least footprint clearance of an admissible command
    footprint: str = "rectangle"  # rectangle (the chassis) | circle (circumscribed, conservative)
    wheel_samples: int = 11  # per wheel: the grid of replacement commands, over [-max, max] rad/s
    predict_moving: bool = False  # check commands against moving scan clusters at constant velocity
    # s the moving clusters are checked over (None: ``horizon``). People close faster than the
    # robot can turn aside, so they may be looked at further ahead than the furniture.
    moving_horizon: float | None = None
    # m, least clearance kept from the moving clusters (None: ``safety_margin``): a berth for
    # people, who may turn towards the robot faster than it can leave.
    moving_margin: float | None = None
    tracking: TrackingConfig = field(default_factory=TrackingConfig)  # how moving clusters are found

    def validate(self) -> ShieldConfig:
        """Check every value; raise :class:`~sacnav.config.ConfigError` naming the first bad one."""
        for key in ("horizon", "sim_dt"):
            check_positive(f"shield.{key}", getattr(self, key))
        check_non_negative("shield.safety_margin", self.safety_margin)
        if self.moving_margin is not None:
            check_non_negative("shield.moving_margin", self.moving_margin)
        if self.moving_horizon is not None:
            check_positive("shield.moving_horizon", self.moving_horizon)
            if self.sim_dt > self.moving_horizon:
                raise ConfigError(f"shield.sim_dt ({self.sim_dt}) must not exceed shield.moving_horizon "
                                  f"({self.moving_horizon})")
        if self.sim_dt > self.horizon:
            raise ConfigError(f"shield.sim_dt ({self.sim_dt}) must not exceed shield.horizon ({self.horizon})")
        if self.footprint not in FOOTPRINTS:
            raise ConfigError(f"unknown shield.footprint {self.footprint!r}; valid choices: {', '.join(FOOTPRINTS)}")
        if not isinstance(self.wheel_samples, int) or isinstance(self.wheel_samples, bool) or self.wheel_samples < 2:
            raise ConfigError(f"shield.wheel_samples must be an integer >= 2, got {self.wheel_samples!r}")
        if not isinstance(self.predict_moving, bool):
            raise ConfigError(f"shield.predict_moving must be true or false, got {self.predict_moving!r}")
        try:
            self.tracking.validate()
        except ConfigError as e:
            raise ConfigError(f"shield.{e}") from None
        return self


class SafetyShield:
    """See the module docstring. :meth:`filter` returns the wheel speeds to send; ``interventions``
    counts the steps since :meth:`reset` where they differ from the policy's, ``escapes`` those
    where no command kept clear for the whole horizon (the longest-clear choice was made)."""

    def __init__(self, config: ShieldConfig, robot: RobotConfig, scan: ScanGeometry):
        self.config = config.validate()
        self.robot, self.scan = robot, scan
        moving_horizon = config.horizon if config.moving_horizon is None else config.moving_horizon
        # Checked poses (s): static points over the first ``static_steps``, moving clusters over
        # the first ``moving_steps``.
        self.static_steps = math.floor(config.horizon / config.sim_dt + 1e-9)
        self.moving_steps = math.floor(moving_horizon / config.sim_dt + 1e-9)
        self.times = np.arange(1, max(self.static_steps, self.moving_steps) + 1) * config.sim_dt
        self.moving_horizon = moving_horizon
        w = np.linspace(-robot.max_wheel_speed, robot.max_wheel_speed, config.wheel_samples)
        left, right = np.meshgrid(w, w, indexing="ij")
        # (K, 2) wheel speeds, rad/s; standing still is always among them (and always admissible
        # among static points: it never gets closer to anything).
        grid = np.concatenate([np.stack([left.ravel(), right.ravel()], 1), np.zeros((1, 2))])
        self.candidates = np.unique(grid, axis=0)
        # Clearances are computed up to this (m): enough to tell admissible from not.
        self.cap = config.safety_margin + 0.05
        # Clearance to moving clusters is read against the margin less this berth (m).
        margin = config.safety_margin if config.moving_margin is None else config.moving_margin
        self.berth = margin - config.safety_margin
        top = robot.wheel_radius * robot.max_wheel_speed  # m/s
        # Only points a held command can reach within the horizon can change its clearance.
        self.reach = top * config.horizon + robot.circumscribed_radius + self.cap
        self.moving_reach = top * moving_horizon + robot.circumscribed_radius + self.cap + max(self.berth, 0.0)
        self.tracker = ClusterTracker(config.tracking) if config.predict_moving else None
        self.interventions = 0
        self.escapes = 0

    def reset(self) -> None:
        self.interventions = 0
        self.escapes = 0
        if self.tracker is not None:
            self.tracker.reset()

    def clearances(self, pose: np.ndarray, wheels: np.ndarray, points: np.ndarray,
                   moving: list[MovingCluster] | tuple = (), steps: int | None = None,
                   berth: bool = True) -> tuple[np.ndarray, float]:
        """Least footprint clearance (K,) m, capped, of each of the wheel commands ``wheels`` (K, 2)
        rad/s held from ``pose`` (over its first ``steps`` checked poses, all by default), to the
        static ``points`` (M, 2) world m over the horizon and to each of the ``moving`` clusters
        where its velocity takes it over the moving horizon, less the berth kept from them
        (``berth`` False: the plain clearance); and the clearance at ``pose``."""
        wheels = np.asarray(wheels, np.float64).reshape(-1, 2)
        times = self.times[:steps]
        v, omega = body_velocity(wheels[:, 0], wheels[:, 1], self.robot)
        traj = arc_rollout(pose, np.stack([v, omega], 1), times)
        fp, cap = self.config.footprint, self.cap
        clear, start = trajectory_clearance(traj[:, :self.static_steps], points, pose, self.robot, fp, cap)
        traj, times = traj[:, :self.moving_steps], times[:self.moving_steps]
        for cluster in moving:
            # A cluster moving at u against a robot at p(t) is a still one against p(t) - u t.
            shifted = traj.copy()
            shifted[..., :2] -= cluster.velocity * times[None, :, None]
            extra = self.berth if berth else 0.0
            c, s = trajectory_clearance(shifted, cluster.points, pose, self.robot, fp, cap + extra)
            clear, start = np.minimum(clear, c - extra), min(start, s - extra)
        return clear, start

    def admissible(self, pose: np.ndarray, wheels: np.ndarray, points: np.ndarray,
                   moving: list[MovingCluster] | tuple = ()) -> np.ndarray:
        """Which of the wheel commands ``wheels`` (K, 2) rad/s, held from ``pose``, keep clear of
        ``points`` (M, 2) world m (and of the ``moving`` clusters): a boolean (K,)."""
        return self._keeps_clear(*self.clearances(pose, wheels, points, moving))

    def _keeps_clear(self, clear: np.ndarray, start: float) -> np.ndarray:
        """Admissible: clearance ``clear`` (K,) m at or above the margin, or, where the robot
        already starts closer than that (``start`` m), never closer than it is."""
        return clear >= min(self.config.safety_margin, start - 1e-9)

    def _longest(self, pose: np.ndarray, candidates: np.ndarray, points: np.ndarray,
                 moving: list[MovingCluster], within: np.ndarray, berth: bool) -> np.ndarray:
        """Of the ``candidates`` in mask ``within`` (K,), those that keep clear for the most checked
        poses (fewer than all: the caller found none for the whole horizon), or if none does for
        one, the clearest: a boolean (K,)."""
        def keeping(steps: int) -> tuple[np.ndarray, np.ndarray]:
            clear, start = self.clearances(pose, candidates, points, moving, steps, berth)
            return self._keeps_clear(clear, start) & within, clear

        # A command clear for k poses is clear for fewer (the clearance is a running minimum and
        # the start does not change), so the most poses any keeps clear is found by bisection.
        # Some keep clear for lo poses (0: trivially), none for more than hi.
        lo, hi, best = 0, len(self.times) - 1, None
        while lo < hi:
            mid = (lo + hi + 1) // 2
            ok, _ = keeping(mid)
            if ok.any():
                lo, best = mid, ok
            else:
                hi = mid - 1
        if best is not None:
            return best
        _, clear = keeping(1)  # not even for one pose: the clearest over it
        return within & (clear >= clear[within].max() - 1e-9)

    def filter(self, state: NavState, wheels: np.ndarray, count: bool = True) -> np.ndarray:
        """The policy's ``wheels`` (left, right) rad/s if they keep clear over the horizon (and keep
        the berth from moving clusters), else the nearest admissible command of the grid; if none
        is, the nearest of those that keep the plain margin and keep the berth the longest; if none
        keeps the plain margin, the nearest of those that keep clear the longest. ``count`` False: a
        change is not counted in ``interventions`` (the command was not the policy's)."""
        wheels = np.asarray(wheels, np.float64)
        pose = np.asarray(state.pose, np.float64)
        points = scan_to_points(pose, state.ranges, self.scan.angles, self.scan.range_max)
        moving: list[MovingCluster] = []
        if self.tracker is not None:
            found, static = self.tracker.update(points, float(state.time))
            points = points[static]
            for cluster in found:
                # It can matter only if it and the robot can meet within the horizon.
                speed = float(np.hypot(*cluster.velocity))
                near = self.moving_reach + speed * self.moving_horizon
                if (np.hypot(*(cluster.points - pose[:2]).T) < near).any():
                    moving.append(cluster)
        d = points - pose[:2]
        points = np.ascontiguousarray(points[(d * d).sum(1) < self.reach**2])
        if self.admissible(pose, wheels, points, moving)[0]:
            return wheels
        # The policy's own command stays a candidate: when nothing keeps clear for the whole
        # horizon (someone walking at the robot), it may be among those that keep clear the longest.
        candidates = np.concatenate([wheels[None], self.candidates])
        ok = self._keeps_clear(*self.clearances(pose, candidates, points, moving))
        change = ((candidates - wheels) ** 2).sum(1)
        if not ok.any() and self.berth > 0:
            # The berth is a preference, a contact is not: of the commands that keep clear of
            # everything without the berth, those that keep it the longest.
            safe = self._keeps_clear(*self.clearances(pose, candidates, points, moving, berth=False))
            if safe.any():
                ok = self._longest(pose, candidates, points, moving, safe, berth=True)
        if not ok.any():
            if count:
                self.escapes += 1
            ok = self._longest(pose, candidates, points, moving, np.ones(len(candidates), bool), berth=False)
        sent = candidates[int(np.argmin(np.where(ok, change, np.inf)))].copy()
        if count and not np.array_equal(sent, wheels):
            self.interventions += 1
        return sent
