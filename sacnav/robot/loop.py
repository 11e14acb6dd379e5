"""The robot-side control loop: scan and pose in, PWM out, at the policy's control rate.

Each step (every ``1 / control_hz`` s, 0.2 s for the thesis's 5 Hz policies):

1. take the newest lidar scan and turn it into the simulator's ranges (:mod:`sacnav.robot.lidar`);
2. take the pose (x, y, heading) from the pose estimator (:mod:`sacnav.robot.pose`): odometry from
   the commanded wheel speeds, or a recording in the dry run;
3. build the frame and the frame stack with the simulator's own
   :class:`~sacnav.envs.observation.ObservationBuilder` (18 min-pooled bins, relative goal, the
   previous wheel command, 4 frames newest first);
4. run the exported policy and map its action to (left, right) wheel speeds with the simulator's
   :func:`~sacnav.sim.kinematics.action_to_wheels` and, for a policy trained with
   ``action.slow_clearance``, slow them near obstacles from the same ranges
   (:mod:`sacnav.sim.speed_limit`); with ``filter_commands=true``, pass them
   through the simulator's safety filter (:class:`~sacnav.navigation.shield.SafetyShield`, as
   ``sac_astar_shield``), which replaces a command that would hit the scan within its horizon;
5. convert the wheel speeds to PWM with the calibration and send them to the Nanos;
6. write one row to the step log.

Between steps the last command is repeated every ``safety.resend_interval_s`` (0.1 s), from the
same thread, so the Nanos' 250 ms watchdogs stop the motors if this loop hangs or dies.

Safety: the motors are stopped (zero PWM sent at once) on a stale scan (older than
``safety.max_scan_age_s``), an invalid one (NaN, fewer than ``safety.min_valid_returns`` returns),
a non-finite pose; the run is aborted when that lasts ``safety.bad_input_timeout_s``. The motors
are stopped when the goal is reached, on Ctrl-C or SIGTERM, and on any exception (which is then
re-raised). No PWM outside the calibration's limit is ever sent: the calibration saturates, and
the motor driver refuses anything beyond its limit.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from sacnav.config import ConfigError, EnvConfig
from sacnav.envs.observation import ObservationBuilder
from sacnav.navigation.shield import SafetyShield, ShieldConfig
from sacnav.navigation.state import NavState, ScanGeometry
from sacnav.robot.calibration import PwmCalibration
from sacnav.robot.clock import Clock, RealClock
from sacnav.robot.config import SafetyConfig
from sacnav.robot.exported import ExportedPolicy
from sacnav.robot.lidar import EndOfRecording, LidarMount, Scan, ScanError, ScanSource, scan_to_ranges
from sacnav.robot.motors import MotorDriver
from sacnav.robot.pose import PoseEstimator
from sacnav.robot.steplog import StepLog
from sacnav.sim.kinematics import action_to_wheels
from sacnav.sim.speed_limit import SpeedLimit

# sacnav.errors: 0 done, 1 a failure while running (the loop stopped itself), 130 Ctrl-C.
EXIT_CODES = {"goal_reached": 0, "max_steps": 0, "end_of_recording": 0, "interrupted": 130, "safety_abort": 1}


class SafetyAbort(RuntimeError):
    """The loop stopped itself: inputs stayed invalid for too long."""


class BadInput(Exception):
    """This step's scan or pose must not be used."""


@dataclass
class RunResult:
    status: str  # goal_reached, max_steps, end_of_recording, interrupted, safety_abort or error
    reason: str
    steps: int  # control steps taken (including stopped ones)
    driven_steps: int  # steps that sent a policy command
    stopped_steps: int  # steps that stopped the motors on bad input
    overruns: int  # steps that started late
    duration_s: float
    motors_stopped: bool  # the final stop command reached both Nanos
    log_dir: str | None = None

    @property
    def exit_code(self) -> int:
        return EXIT_CODES.get(self.status, 1)


class ControlLoop:
    """Runs an exported policy on the robot (or its fakes). See the module doc for a step.

    ``goal`` is (x, y) m in the pose estimator's frame; ``mount`` is how the lidar sits.
    """

    def __init__(self, policy: ExportedPolicy, calibration: PwmCalibration, motors: MotorDriver, scans: ScanSource,
                 pose: PoseEstimator, goal: Sequence[float] | np.ndarray, mount: LidarMount,
                 safety: SafetyConfig | None = None, clock: Clock | None = None, log: StepLog | None = None,
                 max_steps: int = 0, echo: Callable[[str], None] | None = None,
                 shield: ShieldConfig | None = None):
        env = policy.env_config
        if env is None:
            raise ConfigError(f"policy {policy.path} was trained on a Gymnasium env "
                              f"({policy.metadata.env_raw.get('id')}), not a sacnav world")
        if env.observation.encoders != "previous_action":
            raise ConfigError(f"policy {policy.path} observes measured wheel speeds (observation.encoders="
                              f"{env.observation.encoders!r}); the robot has no encoders, so it runs only policies "
                              f"trained with observation.encoders=previous_action")
        self.env: EnvConfig = env
        self.builder = ObservationBuilder.from_env_config(env)
        if self.builder.size != policy.obs_dim:
            raise ConfigError(f"policy takes {policy.obs_dim} inputs but its env config builds {self.builder.size}")
        limit = motors.config.pwm_limit
        if max(calibration.limits) > limit:
            raise ConfigError(f"calibration limits {calibration.limits} PWM exceed motors.pwm_limit {limit}; refit "
                              f"with pwm_limit={limit} or raise motors.pwm_limit")
        self.policy, self.calibration, self.motors = policy, calibration, motors
        self.scans, self.pose_estimator = scans, pose
        self.goal = np.asarray(goal, dtype=np.float64)
        self.mount = mount
        self.safety = (safety or SafetyConfig()).validate()
        self.clock = clock or RealClock()
        self.log = log
        self.max_steps = max_steps
        self.echo = echo
        self.period = 1.0 / env.control_hz
        # The simulator's safety filter (sac_astar_shield's), on the same ranges and pose.
        self.shield = None
        if shield is not None:
            self.shield = SafetyShield(shield, env.robot, ScanGeometry.of(env.lidar))
        # The policy's own actuation (action.slow_clearance), on the ranges it acted on.
        self.speed_limit = SpeedLimit(env.action, env.robot, ScanGeometry.of(env.lidar).angles)
        self.wheels = np.zeros(2)  # the last wheel command (rad/s): the observation's e1..e4
        self.steps = self.driven = self.stopped = self.overruns = 0
        self._started = False
        self._bad_since: float | None = None
        self._last_send = -math.inf
        self._t0 = 0.0
        self._late = 0.0

    # ------------------------------------------------------------------ one step
    def step(self) -> dict[str, Any]:
        """One control step; returns its log row."""
        tick = time.perf_counter()
        now = self.clock.now()
        try:
            scan: Scan | ScanError | None = self.scans.latest()  # EndOfRecording passes: no step taken
        except ScanError as err:
            scan = err
        row: dict[str, Any] = {"step": self.steps, "time_s": now - self._t0, "late_ms": 1000 * self._late}
        self.steps += 1
        try:
            ranges, pose = self._inputs(scan, now, row)
        except BadInput as err:
            return self._stop_step(row, str(err), now, tick)
        self._bad_since = None

        row.update(x=pose[0], y=pose[1], heading=pose[2])
        distance = float(np.hypot(*(self.goal - pose[:2])))
        row["goal_distance"] = distance
        assert isinstance(scan, Scan)  # _inputs() passed it
        # The scan's own time, as the filter's tracker takes it (observation.motion compares scans).
        frame = self.builder.frame(pose, self.goal, self.wheels, ranges, time=scan.stamp - self._t0)
        obs = self.builder.push(frame) if self._started else self.builder.reset(frame)
        self._started = True
        row.update({f"obs_{n}": float(v) for n, v in zip(self.builder.frame_names(), frame, strict=True)})
        if distance <= self.env.task.goal_tolerance:
            self._send(0, 0, now)
            self.wheels = np.zeros(2)
            self.pose_estimator.update(self.wheels, now)
            row.update(status="goal", reason=f"within {self.env.task.goal_tolerance} m of the goal", pwm_left=0,
                       pwm_right=0, compute_ms=1000 * (time.perf_counter() - tick))
            return self._finish_row(row)

        action = np.asarray(self.policy(obs), dtype=np.float64)
        if action.shape != (2,) or not np.all(np.isfinite(action)):
            raise RuntimeError(f"policy returned {action.tolist()} for a finite observation")
        limit = self.env.robot.max_wheel_speed
        wheels = self.speed_limit(action_to_wheels(action, self.env.action.mode, limit), ranges)
        if self.shield is not None:
            before = self.shield.interventions
            # The scan's own time, not the step's: people's speeds come from the time between scans,
            # and a scan seen again (the lidar slower than the loop) is not a second look.
            state = NavState(pose, self.wheels, np.zeros(2), ranges, self.goal, scan.stamp - self._t0)
            wheels = self.shield.filter(state, wheels)
            row["shielded"] = int(self.shield.interventions > before)
        pwm = self.calibration.pwm(wheels)
        self._send(int(pwm[0]), int(pwm[1]), now)
        self.wheels = wheels  # the command, as the simulator's previous_action encoders see it
        model = self.calibration.wheel_speed(pwm)
        self.pose_estimator.update(model, now)
        self.driven += 1
        row.update(status="drive", action_0=action[0], action_1=action[1], wheel_left=wheels[0], wheel_right=wheels[1],
                   pwm_left=int(pwm[0]), pwm_right=int(pwm[1]), model_left=model[0], model_right=model[1],
                   compute_ms=1000 * (time.perf_counter() - tick))
        return self._finish_row(row)

    def _inputs(self, scan: Scan | ScanError | None, now: float, row: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        """The simulator's ranges and the pose for this step; :class:`BadInput` naming the problem
        for a missing, stale or invalid scan or a non-finite pose."""
        if isinstance(scan, ScanError):
            raise BadInput(str(scan))
        if scan is None:
            raise BadInput("no scan yet")
        age = row["scan_age_s"] = now - scan.stamp
        if age > self.safety.max_scan_age_s:
            raise BadInput(f"scan is {age:.2f} s old (limit {self.safety.max_scan_age_s} s)")
        try:
            ranges, n_valid = scan_to_ranges(scan.points, self.env.lidar, self.mount, self.safety.min_quality)
        except ScanError as err:
            raise BadInput(str(err)) from err
        row["returns"] = n_valid
        if n_valid < self.safety.min_valid_returns:
            raise BadInput(f"scan has {n_valid} valid returns, fewer than {self.safety.min_valid_returns}")
        pose = np.asarray(self.pose_estimator.pose(now), dtype=np.float64)
        if pose.shape != (3,) or not np.all(np.isfinite(pose)):
            raise BadInput(f"invalid pose {pose.tolist()}")
        return ranges, pose

    def _stop_step(self, row: dict[str, Any], problem: str, now: float, tick: float) -> dict[str, Any]:
        self._send(0, 0, now)
        self.wheels = np.zeros(2)
        self.pose_estimator.update(self.wheels, now)
        self.stopped += 1
        if self._bad_since is None:
            self._bad_since = now
        row.update(status="stop", reason=problem, pwm_left=0, pwm_right=0,
                   compute_ms=1000 * (time.perf_counter() - tick))
        self._finish_row(row)
        if now - self._bad_since >= self.safety.bad_input_timeout_s - 1e-9:  # tolerance: float sums of periods
            raise SafetyAbort(f"no valid input for {now - self._bad_since:.2f} s (limit "
                              f"{self.safety.bad_input_timeout_s} s): {problem}")
        return row

    def _finish_row(self, row: dict[str, Any]) -> dict[str, Any]:
        if self.log is not None:
            self.log.write(row)
        if self.echo is not None:
            self.echo(_describe(row))
        return row

    def _send(self, left: int, right: int, now: float) -> None:
        self.motors.command(left, right)
        self._last_send = now

    # ------------------------------------------------------------------ the loop
    def run(self) -> RunResult:
        """Step at the control rate until the goal, ``max_steps``, the end of a recording, a
        safety abort, Ctrl-C/SIGTERM or an error; the motors are stopped in every case and an
        error is re-raised after the stop."""
        status, reason, error = "max_steps", "", None
        self._t0 = start = self.clock.now()
        try:
            with _sigterm_as_interrupt():
                self._send(0, 0, start)
                if not self.scans.wait_ready(self.safety.startup_timeout_s):
                    raise SafetyAbort(f"no scan from the lidar within {self.safety.startup_timeout_s} s")
                self._t0 = next_tick = self.clock.now()
                while True:
                    row = self.step()
                    if row["status"] == "goal":
                        status, reason = "goal_reached", row["reason"]
                        break
                    if self.max_steps and self.steps >= self.max_steps:
                        break
                    next_tick += self.period
                    self._late = max(0.0, self.clock.now() - next_tick)
                    if self._late > 0:
                        self.overruns += 1
                        next_tick = self.clock.now()
                    else:
                        self._wait(next_tick)
        except EndOfRecording as err:
            status, reason = "end_of_recording", str(err)
        except KeyboardInterrupt:
            status, reason = "interrupted", "Ctrl-C or SIGTERM"
        except SafetyAbort as err:
            status, reason = "safety_abort", str(err)
        except BaseException as err:
            status, reason, error = "error", f"{type(err).__name__}: {err}", err
        finally:
            stopped = self.motors.stop()
            result = RunResult(status, reason, self.steps, self.driven, self.stopped, self.overruns,
                               self.clock.now() - start, stopped, str(self.log.directory) if self.log else None)
            if self.log is not None:
                self.log.close(result)
        if error is not None:
            raise error
        return result

    def _wait(self, deadline: float) -> None:
        """Sleep until ``deadline``, repeating the last command every ``resend_interval_s``."""
        interval = self.safety.resend_interval_s
        eps = 1e-9  # s: sums of float periods miss their targets by rounding
        while (now := self.clock.now()) < deadline - eps:
            since = now - self._last_send
            if since >= interval - eps:
                self.motors.resend()
                self._last_send = now
                continue
            self.clock.sleep(min(deadline - now, interval - since))


@contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM raises KeyboardInterrupt like Ctrl-C (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _describe(row: dict[str, Any]) -> str:
    head = f"step {row['step']:4d}  t={row['time_s']:6.2f} s  {row['status']:5s}"
    if row["status"] == "stop":
        return f"{head}  motors stopped: {row['reason']}"
    text = f"{head}  goal {row['goal_distance']:5.2f} m"
    if row["status"] == "drive":
        text += (f"  wheels ({row['wheel_left']:+.2f}, {row['wheel_right']:+.2f}) rad/s  PWM ({row['pwm_left']:+4d}, "
                 f"{row['pwm_right']:+4d})")
    return text
