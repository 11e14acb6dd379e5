"""``python -m sacnav.robot``: :func:`build` wires a :class:`~sacnav.robot.loop.ControlLoop`
for the robot or for its dry run, and the CLI runs it.

On the robot: the RPLIDAR, the Nanos on their I2C buses, odometry, the wall clock. In the dry run
(``dry_run=true``): a recording's scans (and poses, goal), a fake motor bus or the firmware on
emulated Nanos (``motor_bus=emulated``), a fake clock unless ``realtime=true``.

    python -m sacnav.robot policy=policy.npz dry_run=true                     # fake bus, recorded scans
    python -m sacnav.robot policy=policy.npz dry_run=true motor_bus=emulated  # the firmware on emulated Nanos
    python -m sacnav.robot policy=policy.onnx calibration=calib.json goal=[2.0,0.5] lidar.port=/dev/ttyUSB0
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from sacnav.config import ConfigError, from_dict
from sacnav.envs.observation import ObservationBuilder
from sacnav.errors import fail
from sacnav.robot.calibration import CalibrationError, PwmCalibration
from sacnav.robot.clock import Clock, FakeClock, RealClock
from sacnav.robot.config import DEFAULT_CALIBRATION, DEFAULT_RECORDING, RuntimeConfig
from sacnav.robot.exported import ExportError, load_exported
from sacnav.robot.lidar import Recording, ReplayScanSource, RPLidarSource, ScanSource
from sacnav.robot.loop import ControlLoop
from sacnav.robot.motors import FakeI2CBus, MotorConfig, MotorDriver
from sacnav.robot.pose import Odometry, PoseEstimator, ReplayPose
from sacnav.robot.steplog import StepLog, new_log_dir

if TYPE_CHECKING:
    from sacnav.robot.emulator import EmulatedMotorBus

_REPO = Path(__file__).resolve().parents[2]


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
    bus: FakeI2CBus | EmulatedMotorBus | None = None
    recording: Recording | None = None
    goal: Sequence[float] | np.ndarray | None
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
        replay = ReplayScanSource(recording, clock.now)
        scans: ScanSource = replay
        mount = recording.mount()
        goal = config.goal if config.goal is not None else recording.goal
        if goal is None:
            raise ConfigError(f"recording {config.recording} has no goal; pass goal=[x,y]")
        pose_kind = config.pose or ("replay" if recording.poses is not None else "odometry")
        if pose_kind == "replay":
            if recording.poses is None:
                raise ConfigError(f"recording {config.recording} has no poses; use pose=odometry")
            pose: PoseEstimator = ReplayPose(recording.poses, lambda: replay.index)
        else:
            pose = Odometry(env.robot)
    else:
        clock = RealClock()
        motors = MotorDriver.open(motor_config)
        lid = config.lidar
        scans = RPLidarSource(lid.port, lid.baudrate, lid.scan_type, clock.now)
        mount = lid.mount
        goal = config.goal
        if goal is None:  # config.validate() requires it on the robot
            raise ConfigError("goal=[x,y] is required on the robot (m; odometry starts at (0, 0) facing +x)")
        if (config.pose or "odometry") != "odometry":
            raise ConfigError("on the robot the pose comes from odometry (pose=odometry)")
        pose = Odometry(env.robot)
    directory = new_log_dir(config.log_dir)
    header = {"config": asdict(config), "policy": json.loads(policy.metadata.to_json()),
              "calibration": calibration.to_dict(), "mount": asdict(mount), "goal": list(map(float, goal)),
              "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    log = StepLog(directory, ObservationBuilder.from_env_config(env).frame_names(), header)
    loop = ControlLoop(policy, calibration, motors, scans, pose, goal, mount, config.safety, clock, log,
                       config.max_steps, echo, config.shield if config.filter_commands else None)
    return Assembly(loop, bus, recording)


def _repo_file(relative: str) -> Path:
    """A default data file: relative to the working directory, else to the sacnav checkout."""
    path = Path(relative)
    return path if path.exists() or not (_REPO / relative).exists() else _REPO / relative


USAGE = """\
usage: python -m sacnav.robot policy=FILE [calibration=FILE] [goal=[x,y]] [dry_run=true] [key=value ...]

Runs an exported policy (python -m sacnav.export) on the robot, or with dry_run=true on a fake
motor bus and a recorded scan file (default hardware/data/sim_scans_two_rooms.npz, with its poses
and goal). Keys (see RuntimeConfig in sacnav/robot/config.py): policy, calibration, goal, max_steps,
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
        fail("sacnav.robot", err)  # a missing or malformed input file: nothing was driven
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
