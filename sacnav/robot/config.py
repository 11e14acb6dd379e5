"""What ``python -m sacnav.robot`` takes: :class:`RuntimeConfig` (``key=value`` on the command
line, nested with dots) and its :class:`SafetyConfig`, with their validation.

Times are in s on the loop's clock; ``goal`` is (x, y) m in the pose estimator's frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sacnav.config import ConfigError
from sacnav.navigation.shield import ShieldConfig
from sacnav.robot.lidar import RplidarConfig
from sacnav.robot.motors import MotorConfig

DEFAULT_RECORDING = "hardware/data/sim_scans_two_rooms.npz"  # the dry run's scans, poses and goal
DEFAULT_CALIBRATION = "hardware/data/pwm_calibration_synthetic.json"  # the dry run's calibration
POSE_ESTIMATORS = ("odometry", "replay")  # the values of ``pose``
MOTOR_BUSES = ("fake", "emulated")  # the values of ``motor_bus``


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
    # Each command through the simulator's safety filter (sac_astar_shield's; docs/evaluation.md).
    filter_commands: bool = False
    shield: ShieldConfig = field(default_factory=ShieldConfig)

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
        if self.pose is not None and self.pose not in POSE_ESTIMATORS:
            raise ConfigError(f"unknown pose {self.pose!r}; valid choices: {', '.join(POSE_ESTIMATORS)}")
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
        if not isinstance(self.filter_commands, bool):
            raise ConfigError(f"filter_commands must be true or false, got {self.filter_commands!r}")
        self.shield.validate()
        return self
