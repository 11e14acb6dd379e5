"""The robot-side control loop: scan and pose in, PWM out, at the policy's control rate.

Each step (every ``1 / control_hz`` s, 0.2 s for the thesis's 5 Hz policies):

1. take the newest lidar scan and turn it into the simulator's ranges (:mod:`sacnav.robot.lidar`);
2. take the pose (x, y, heading) from the pose source: odometry from the commanded wheel speeds,
   or a recording in the dry run;
3. build the frame and the frame stack with the simulator's own
   :class:`~sacnav.envs.observation.ObservationBuilder` (18 min-pooled bins, relative goal, the
   previous wheel command, 4 frames newest first);
4. run the exported policy and map its action to (left, right) wheel speeds with the simulator's
   :func:`~sacnav.sim.kinematics.action_to_wheels`;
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

    python -m sacnav.robot policy=policy.npz dry_run=true                     # fake bus, recorded scans
    python -m sacnav.robot policy=policy.npz dry_run=true motor_bus=emulated  # the firmware on emulated Nanos
    python -m sacnav.robot policy=policy.onnx calibration=calib.json goal=[2.0,0.5] lidar.port=/dev/ttyUSB0
"""

from __future__ import annotations

import csv
import json
import math
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from sacnav.config import ConfigError, EnvConfig, RobotConfig, from_dict
from sacnav.envs.observation import ObservationBuilder
from sacnav.robot.calibration import CalibrationError, PwmCalibration
from sacnav.robot.exported import ExportedPolicy, ExportError, load_exported
from sacnav.robot.lidar import (
    EndOfRecording,
    LidarMount,
    Recording,
    ReplayScanSource,
    RplidarConfig,
    RPLidarSource,
    Scan,
    ScanError,
    ScanSource,
    scan_to_ranges,
)
from sacnav.robot.motors import FakeI2CBus, MotorConfig, MotorDriver
from sacnav.sim.kinematics import action_to_wheels, body_velocity

if TYPE_CHECKING:
    from sacnav.robot.emulator import EmulatedMotorBus

DEFAULT_RECORDING = "hardware/data/sim_scans_two_rooms.npz"
DEFAULT_CALIBRATION = "hardware/data/pwm_calibration_synthetic.json"
_REPO = Path(__file__).resolve().parents[2]
EXIT_CODES = {"goal_reached": 0, "max_steps": 0, "end_of_recording": 0, "interrupted": 130, "safety_abort": 3}


class SafetyAbort(RuntimeError):
    """The loop stopped itself: inputs stayed invalid for too long."""


class BadInput(Exception):
    """This step's scan or pose must not be used."""


# ---------------------------------------------------------------------- configuration
@dataclass
class SafetyConfig:
    """When the loop stops the motors, and when it gives up."""

    max_scan_age_s: float = 0.5  # s; an RPLIDAR A1 at its default 5.5 Hz sends a scan every 0.18 s
    min_valid_returns: int = 100  # returns per revolution (an A1 gives about 360 indoors)
    min_quality: int = 1  # returns with a lower quality are ignored
    bad_input_timeout_s: float = 1.0  # s of stale or invalid input before the run is aborted
    startup_timeout_s: float = 10.0  # s to wait for the lidar's first scan
    resend_interval_s: float = 0.1  # s between repeats of the last command (watchdog: 0.25 s)

    def validate(self) -> SafetyConfig:
        for key in ("max_scan_age_s", "bad_input_timeout_s", "startup_timeout_s", "resend_interval_s"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ConfigError(f"safety.{key} must be a positive number of seconds, got {value!r}")
        if self.resend_interval_s >= 0.25:
            raise ConfigError(f"safety.resend_interval_s must be below the Nanos' 0.25 s watchdog, got "
                              f"{self.resend_interval_s!r}")
        for key in ("min_valid_returns", "min_quality"):
            if not isinstance(getattr(self, key), int) or getattr(self, key) < 0:
                raise ConfigError(f"safety.{key} must be an integer >= 0, got {getattr(self, key)!r}")
        return self


POSE_SOURCES = ("odometry", "replay")
MOTOR_BUSES = ("fake", "emulated")


@dataclass
class RuntimeConfig:
    """Everything ``python -m sacnav.robot`` takes (``key=value``, nested with dots)."""

    policy: str = ""  # exported policy, .npz or .onnx (python -m sacnav.export)
    calibration: str = ""  # PWM calibration JSON; the dry run defaults to the synthetic example
    goal: list[float] | None = None  # (x, y) m in the pose frame; odometry starts at (0, 0) facing +x
    max_steps: int = 0  # 0: until the goal, a stop, the end of the recording or Ctrl-C
    log_dir: str = "outputs/robot"  # each run writes steps.csv and run.json in a new folder here
    pose: str | None = None  # odometry (robot default) or replay (dry-run default)
    dry_run: bool = False  # fake motor bus and recorded scans instead of the hardware
    motor_bus: str = "fake"  # dry run: fake (records packets) or emulated (the firmware on simavr, hardware/README.md)
    recording: str = DEFAULT_RECORDING  # dry run: the scans (and poses, goal) to replay
    realtime: bool = False  # dry run: pace steps by the wall clock (the robot always does)
    quiet: bool = False  # no line per step on the terminal
    lidar: RplidarConfig = field(default_factory=RplidarConfig)
    motors: MotorConfig = field(default_factory=MotorConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig)

    def validate(self) -> RuntimeConfig:
        if not self.policy:
            raise ConfigError("policy=FILE is required (an .npz or .onnx from python -m sacnav.export)")
        self.policy, self.calibration, self.recording = str(self.policy), str(self.calibration), str(self.recording)
        if not self.dry_run and not self.calibration:
            raise ConfigError("calibration=FILE is required on the robot (python -m sacnav.robot.calibration fit ...)")
        if not self.dry_run and self.goal is None:
            raise ConfigError("goal=[x,y] is required on the robot (m; odometry starts at (0, 0) facing +x)")
        if self.goal is not None:
            goal = list(self.goal) if isinstance(self.goal, (list, tuple)) else []
            if len(goal) != 2 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in goal):
                raise ConfigError(f"goal must be two finite numbers [x, y] in m, got {self.goal!r}")
        if self.pose is not None and self.pose not in POSE_SOURCES:
            raise ConfigError(f"unknown pose {self.pose!r}; valid choices: {', '.join(POSE_SOURCES)}")
        if self.motor_bus not in MOTOR_BUSES:
            raise ConfigError(f"unknown motor_bus {self.motor_bus!r}; valid choices: {', '.join(MOTOR_BUSES)}")
        if self.motor_bus != "fake" and not self.dry_run:
            raise ConfigError(f"motor_bus={self.motor_bus} is for dry runs (dry_run=true); the robot drives its I2C "
                              f"buses")
        if not isinstance(self.max_steps, int) or self.max_steps < 0:
            raise ConfigError(f"max_steps must be an integer >= 0, got {self.max_steps!r}")
        self.lidar.validate()
        self.motors.validate()
        self.safety.validate()
        return self


# ---------------------------------------------------------------------- clocks and poses
class Clock(Protocol):
    def now(self) -> float: ...

    def sleep(self, seconds: float) -> None: ...


class RealClock:
    """Monotonic wall-clock time (s)."""

    def now(self) -> float:
        return time.monotonic()

    def sleep(self, seconds: float) -> None:
        time.sleep(max(seconds, 0.0))


class FakeClock:
    """Simulated time that advances only when slept: dry runs and tests at full speed."""

    def __init__(self, start: float = 0.0):
        self.t = start

    def now(self) -> float:
        return self.t

    def sleep(self, seconds: float) -> None:
        self.t += max(seconds, 0.0)


class PoseSource(Protocol):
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
    a SLAM pose (the thesis used hector SLAM) can stand in by implementing :class:`PoseSource`.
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


# ---------------------------------------------------------------------- log
class StepLog:
    """``steps.csv`` (one row per control step, flushed at once) and ``run.json`` (config,
    policy metadata, calibration and, at the end, the result) in ``directory``."""

    def __init__(self, directory: str | Path, frame_names: list[str], header: dict[str, Any]):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.columns = ["step", "time_s", "status", "reason", "scan_age_s", "returns", "x", "y", "heading",
                        "goal_distance", "action_0", "action_1", "wheel_left", "wheel_right", "pwm_left", "pwm_right",
                        "model_left", "model_right", "compute_ms", "late_ms", *(f"obs_{n}" for n in frame_names)]
        self._file = (self.directory / "steps.csv").open("w", newline="", buffering=1)
        self._writer = csv.DictWriter(self._file, self.columns, restval="", extrasaction="raise")
        self._writer.writeheader()
        self.header = header
        self._write_json(None)

    def write(self, row: dict[str, Any]) -> None:
        self._writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})

    def close(self, result: RunResult) -> None:
        if not self._file.closed:
            self._file.close()
        self._write_json(result)

    def _write_json(self, result: RunResult | None) -> None:
        data = {**self.header, "result": asdict(result) if result else None}
        (self.directory / "run.json").write_text(json.dumps(data, indent=2, default=str) + "\n")


def new_log_dir(root: str | Path) -> Path:
    """``root/<date>_<time>`` (with a suffix if that exists)."""
    base = Path(root) / time.strftime("%Y-%m-%d_%H-%M-%S")
    path, n = base, 1
    while path.exists():
        path, n = base.with_name(f"{base.name}_{n}"), n + 1
    return path


# ---------------------------------------------------------------------- the loop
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

    ``goal`` is (x, y) m in the pose source's frame; ``mount`` is how the lidar sits.
    """

    def __init__(self, policy: ExportedPolicy, calibration: PwmCalibration, motors: MotorDriver, scans: ScanSource,
                 pose: PoseSource, goal: Sequence[float], mount: LidarMount, safety: SafetyConfig | None = None,
                 clock: Clock | None = None, log: StepLog | None = None, max_steps: int = 0,
                 echo: Callable[[str], None] | None = None):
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
        self.scans, self.pose_source = scans, pose
        self.goal = np.asarray(goal, dtype=np.float64)
        self.mount = mount
        self.safety = (safety or SafetyConfig()).validate()
        self.clock = clock or RealClock()
        self.log = log
        self.max_steps = max_steps
        self.echo = echo
        self.period = 1.0 / env.control_hz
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
        frame = self.builder.frame(pose, self.goal, self.wheels, ranges)
        obs = self.builder.push(frame) if self._started else self.builder.reset(frame)
        self._started = True
        row.update({f"obs_{n}": float(v) for n, v in zip(self.builder.frame_names(), frame, strict=True)})
        if distance <= self.env.task.goal_tolerance:
            self._send(0, 0, now)
            self.wheels = np.zeros(2)
            self.pose_source.update(self.wheels, now)
            row.update(status="goal", reason=f"within {self.env.task.goal_tolerance} m of the goal", pwm_left=0,
                       pwm_right=0, compute_ms=1000 * (time.perf_counter() - tick))
            return self._finish_row(row)

        action = np.asarray(self.policy(obs), dtype=np.float64)
        if action.shape != (2,) or not np.all(np.isfinite(action)):
            raise RuntimeError(f"policy returned {action.tolist()} for a finite observation")
        limit = self.env.robot.max_wheel_speed
        wheels = action_to_wheels(action, self.env.action.mode, limit)
        pwm = self.calibration.pwm(wheels)
        self._send(int(pwm[0]), int(pwm[1]), now)
        self.wheels = wheels  # the command, as the simulator's previous_action encoders see it
        model = self.calibration.wheel_speed(pwm)
        self.pose_source.update(model, now)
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
        pose = np.asarray(self.pose_source.pose(now), dtype=np.float64)
        if pose.shape != (3,) or not np.all(np.isfinite(pose)):
            raise BadInput(f"invalid pose {pose.tolist()}")
        return ranges, pose

    def _stop_step(self, row: dict[str, Any], problem: str, now: float, tick: float) -> dict[str, Any]:
        self._send(0, 0, now)
        self.wheels = np.zeros(2)
        self.pose_source.update(self.wheels, now)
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


# ---------------------------------------------------------------------- assembly and CLI
@dataclass
class Assembly:
    """A loop with its parts, as :func:`build` wires them (the fakes are exposed for checks)."""

    loop: ControlLoop
    bus: FakeI2CBus | EmulatedMotorBus | None
    recording: Recording | None

    def close(self) -> None:
        """Stop the motors and release the lidar and the I2C buses."""
        try:
            self.loop.scans.close()
        finally:
            self.loop.motors.close()


def build(config: RuntimeConfig, echo: Callable[[str], None] | None = None) -> Assembly:
    """Wire the loop for the robot, or for the dry run (fake bus, replayed scans and poses)."""
    config.validate()
    policy = load_exported(config.policy)
    env = policy.env_config
    if env is None:
        raise ConfigError(f"policy {config.policy} was not trained on a sacnav world; the robot needs one")
    calibration = PwmCalibration.load(config.calibration or _repo_file(DEFAULT_CALIBRATION))
    if max(calibration.limits) > config.motors.pwm_limit:
        raise ConfigError(f"calibration limits {calibration.limits} PWM exceed motors.pwm_limit "
                          f"{config.motors.pwm_limit}; refit with pwm_limit={config.motors.pwm_limit}")
    # The driver refuses anything beyond the calibrated range, whatever asks for it.
    motor_config = MotorConfig(**{**asdict(config.motors), "pwm_limit": max(calibration.limits)})
    bus, recording = None, None
    if config.dry_run:
        clock: Clock = RealClock() if config.realtime else FakeClock()
        recording = Recording.load(_repo_file(config.recording) if config.recording == DEFAULT_RECORDING
                                   else config.recording)
        if config.motor_bus == "emulated":
            from sacnav.robot.emulator import EmulatedMotorBus

            bus = EmulatedMotorBus(motor_config, clock.now)
            motors = bus.driver()
        else:
            motors, bus = MotorDriver.fake(motor_config, clock.now)
        scans: ScanSource = ReplayScanSource(recording, clock.now)
        mount = recording.mount()
        goal = config.goal if config.goal is not None else recording.goal
        if goal is None:
            raise ConfigError(f"recording {config.recording} has no goal; pass goal=[x,y]")
        pose_kind = config.pose or ("replay" if recording.poses is not None else "odometry")
        if pose_kind == "replay":
            if recording.poses is None:
                raise ConfigError(f"recording {config.recording} has no poses; use pose=odometry")
            pose: PoseSource = ReplayPose(recording.poses, lambda: scans.index)
        else:
            pose = Odometry(env.robot)
    else:
        clock = RealClock()
        motors = MotorDriver.open(motor_config)
        lid = config.lidar
        scans = RPLidarSource(lid.port, lid.baudrate, lid.scan_type, clock.now)
        mount = lid.mount
        goal = config.goal
        if (config.pose or "odometry") != "odometry":
            raise ConfigError("on the robot the pose comes from odometry (pose=odometry)")
        pose = Odometry(env.robot)
    directory = new_log_dir(config.log_dir)
    header = {"config": asdict(config), "policy": json.loads(policy.metadata.to_json()),
              "calibration": calibration.to_dict(), "mount": asdict(mount), "goal": list(map(float, goal)),
              "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    log = StepLog(directory, ObservationBuilder.from_env_config(env).frame_names(), header)
    loop = ControlLoop(policy, calibration, motors, scans, pose, goal, mount, config.safety, clock, log,
                       config.max_steps, echo)
    return Assembly(loop, bus, recording)


def _repo_file(relative: str) -> Path:
    """A default data file: relative to the working directory, else to the sacnav checkout."""
    path = Path(relative)
    return path if path.exists() or not (_REPO / relative).exists() else _REPO / relative


USAGE = """\
usage: python -m sacnav.robot policy=FILE [calibration=FILE] [goal=[x,y]] [dry_run=true] [key=value ...]

Runs an exported policy (python -m sacnav.export) on the robot, or with dry_run=true on a fake
motor bus and a recorded scan file (default hardware/data/sim_scans_two_rooms.npz, with its poses
and goal). Keys (see sacnav/robot/runtime.py RuntimeConfig): policy, calibration, goal, max_steps,
log_dir, pose (odometry|replay), dry_run, motor_bus (fake|emulated: the firmware on emulated Nanos),
recording, realtime, quiet, lidar.port, lidar.baudrate, lidar.scan_type,
lidar.mount.{yaw_deg,clockwise,x,y}, motors.{left_bus,right_bus,left_address,right_address,pwm_limit,
write_retries}, safety.{max_scan_age_s,min_valid_returns,min_quality,bad_input_timeout_s,
startup_timeout_s,resend_interval_s}."""


def _main(args: dict[str, Any]) -> int:
    config = from_dict(RuntimeConfig, args)
    try:
        assembly = build(config, echo=None if config.quiet else print)
    except (ExportError, CalibrationError, FileNotFoundError, ValueError) as err:
        if isinstance(err, ConfigError):
            raise
        print(f"error: {err}", file=sys.stderr)  # a missing or malformed input file: nothing was driven
        return 2
    bus = assembly.bus
    loop = assembly.loop
    mode = f"dry run on {config.recording}" if config.dry_run else "robot"
    print(f"{mode}: policy {config.policy} at {loop.env.control_hz:g} Hz, goal ({loop.goal[0]:.2f}, {loop.goal[1]:.2f})"
          f" m, PWM limits {loop.calibration.limits}")
    try:
        result = loop.run()
    finally:
        assembly.close()
    print(f"{result.status}: {result.reason}" if result.reason else result.status)
    print(f"{result.steps} steps ({result.driven_steps} driven, {result.stopped_steps} stopped, {result.overruns} "
          f"late) in {result.duration_s:.1f} s; final stop {'sent' if result.motors_stopped else 'FAILED'}")
    if bus is not None:
        pwm = np.array([c[1] for a in (config.motors.left_address, config.motors.right_address)
                        for c in bus.commands(a)])
        print(f"{'fake' if isinstance(bus, FakeI2CBus) else 'emulated'} bus: {len(bus.writes)} packets, PWM from "
              f"{pwm.min():+d} to {pwm.max():+d} (limit +-{max(loop.calibration.limits)})")
        if not isinstance(bus, FakeI2CBus):
            print("\n".join(bus.report()))
    print(f"log: {result.log_dir}/steps.csv")
    return result.exit_code


def main(argv: Sequence[str] | None = None) -> int:
    from sacnav.cliargs import run_cli

    return run_cli(_main, argv, USAGE)


if __name__ == "__main__":
    sys.exit(main())
