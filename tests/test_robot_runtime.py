"""The robot runtime: lidar conventions, the motor driver, and the control loop on fakes.

The loop runs on the fake I2C bus with scans recorded from the simulator; it must build the same
observations as the simulator and send the same commands, stop the motors at once on a bad scan,
abort when bad scans persist, and stop them on exceptions, Ctrl-C and SIGTERM.
"""

import csv
import itertools
import json
import math
import os
import signal
import threading
from pathlib import Path

import numpy as np
import pytest

from sacnav.config import ConfigError, LidarConfig, RobotConfig, env_config_from_dict
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.robot.calibration import PwmCalibration
from sacnav.robot.clock import FakeClock
from sacnav.robot.config import RuntimeConfig, SafetyConfig
from sacnav.robot.exported import NumpyPolicy, PolicyMetadata
from sacnav.robot.lidar import (
    LidarMount,
    Recording,
    ReplayScanSource,
    ScanError,
    device_to_robot,
    ranges_to_scan,
    robot_to_device,
    scan_to_ranges,
)
from sacnav.robot.loop import ControlLoop
from sacnav.robot.motors import MotorBusError, MotorConfig, MotorDriver, PwmLimitError
from sacnav.robot.pose import Odometry, ReplayPose
from sacnav.robot.record import record_episode
from sacnav.robot.runtime import build, main
from sacnav.robot.steplog import StepLog
from sacnav.sim.kinematics import body_velocity
from sacnav.sim.lidar import pool_min_bins

ENV = env_config_from_dict({"world": "two_rooms", "control_hz": 5})
LEFT, RIGHT = 0x08, 0x09
ROOT = Path(__file__).resolve().parents[1]
FORWARD = 1.0  # the recorded robot drives forward at about 0.2 m/s


@pytest.fixture(scope="module")
def calibration():
    return PwmCalibration.load(ROOT / "hardware/data/pwm_calibration_synthetic.json")


def random_policy(env=ENV, hidden=(32, 16), seed=0, gain=1.0, cls=NumpyPolicy, forward=0.0):
    """A numpy policy with random weights, in the layout the exporter writes; ``forward`` biases
    the first action (coupled mode: forward speed)."""
    rng = np.random.default_rng(seed)
    from sacnav.envs.observation import ObservationBuilder

    obs_dim = ObservationBuilder.from_env_config(env).size
    sizes = [obs_dim, *hidden]
    trunk = [(rng.normal(0, 1 / math.sqrt(a), (b, a)), rng.normal(0, 0.1, b)) for a, b in itertools.pairwise(sizes)]
    head = (gain * rng.normal(0, 1 / math.sqrt(sizes[-1]), (4, sizes[-1])), np.array([forward, 0.0, 0.0, 0.0]))
    box = env.robot.max_wheel_speed * env.action.headroom
    meta = PolicyMetadata(obs_dim, 2, list(hidden), [-box] * 2, [box] * 2, env)
    return cls(trunk, head, meta)


class SpyPolicy(NumpyPolicy):
    """Records every observation it is given; ``fail_at``: raise this at that call."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.seen = []
        self.fail_at: dict[int, BaseException] = {}

    def __call__(self, obs):
        if len(self.seen) in self.fail_at:
            raise self.fail_at[len(self.seen)]
        self.seen.append(np.array(obs))
        return super().__call__(obs)


@pytest.fixture(scope="module")
def episode():
    """A simulated episode driven by a random policy, recorded with a lidar mounted backwards."""
    policy = random_policy(gain=0.5, forward=FORWARD)
    env = SkidSteerNavEnv(config=ENV)
    mount = LidarMount(yaw_deg=180.0)
    recording, observations = record_episode(env, policy, seed=3, max_steps=30, mount=mount, jitter_deg=0.3)
    assert len(recording.scans) == 30, recording.metadata["outcome"]
    return recording, observations


def make_loop(recording, calibration, tmp_path=None, policy=None, faults=None, safety=None, max_steps=0,
              goal=None, shield=None):
    clock = FakeClock()
    motors, bus = MotorDriver.fake(MotorConfig(pwm_limit=max(calibration.limits)), clock.now)
    scans = ReplayScanSource(recording, clock.now, faults)
    pose = ReplayPose(recording.poses, lambda: scans.index)
    policy = policy or random_policy(cls=SpyPolicy, gain=0.5, forward=FORWARD)
    log = StepLog(tmp_path, _frame_names(policy.metadata.env), {"test": True}) if tmp_path else None
    loop = ControlLoop(policy, calibration, motors, scans, pose, recording.goal if goal is None else goal,
                       recording.mount(), safety or SafetyConfig(), clock, log, max_steps, shield=shield)
    return loop, bus, policy


def _frame_names(env=ENV):
    from sacnav.envs.observation import ObservationBuilder

    return ObservationBuilder.from_env_config(env).frame_names()


# ---------------------------------------------------------------------- lidar conventions
def test_device_angles_to_robot_frame():
    upright = LidarMount()
    bearing, rng = device_to_robot(np.array([0.0, 90.0, 180.0, 270.0]), np.full(4, 1000.0), upright)
    # Clockwise device angles: 90 degrees on the device is the robot's right (-90, i.e. 270).
    np.testing.assert_allclose(np.rad2deg(bearing), [0, 270, 180, 90], atol=1e-9)
    np.testing.assert_allclose(rng, 1.0)
    backwards = LidarMount(yaw_deg=180.0)
    np.testing.assert_allclose(np.rad2deg(device_to_robot(np.array([0.0, 90.0]), np.full(2, 500.0), backwards)[0]),
                               [180, 90], atol=1e-9)
    upside_down = LidarMount(clockwise=False)
    np.testing.assert_allclose(np.rad2deg(device_to_robot(np.array([90.0]), np.array([500.0]), upside_down)[0]),
                               [90], atol=1e-9)
    # A sensor 0.1 m ahead of the centre sees a wall 1 m ahead of itself at 1.1 m from the centre.
    forward = LidarMount(x=0.1)
    bearing, rng = device_to_robot(np.array([0.0, 180.0]), np.array([1000.0, 1000.0]), forward)
    np.testing.assert_allclose(rng, [1.1, 0.9])
    np.testing.assert_allclose(np.rad2deg(bearing), [0, 180], atol=1e-9)


def test_robot_to_device_inverts_device_to_robot():
    rng = np.random.default_rng(0)
    for _ in range(20):
        mount = LidarMount(yaw_deg=rng.uniform(-360, 360), clockwise=bool(rng.integers(2)), x=rng.uniform(-0.1, 0.1),
                           y=rng.uniform(-0.1, 0.1))
        bearing, distance = rng.uniform(0, 2 * np.pi, 100), rng.uniform(0.3, 8.0, 100)
        angle, mm = robot_to_device(bearing, distance, mount)
        assert np.all((0 <= angle) & (angle < 360))
        b2, d2 = device_to_robot(angle, mm, mount)
        np.testing.assert_allclose(d2, distance, rtol=1e-12)
        np.testing.assert_allclose(np.angle(np.exp(1j * (b2 - bearing))), 0, atol=1e-9)


def test_scan_round_trip_gives_the_simulator_ranges_and_bins():
    env = SkidSteerNavEnv(config=ENV)
    env.reset(seed=2)
    ranges, lidar = env.ranges, ENV.lidar
    for mount in (LidarMount(), LidarMount(yaw_deg=180.0), LidarMount(yaw_deg=37.0, clockwise=False)):
        points = ranges_to_scan(ranges, lidar, mount, rng=np.random.default_rng(1), jitter_deg=0.3)
        back, n_valid = scan_to_ranges(points, lidar, mount)
        hit = (ranges < lidar.range_max) & (ranges > lidar.range_min)
        assert n_valid == hit.sum() > 300
        np.testing.assert_allclose(back[hit], ranges[hit], atol=0.000126)  # the device's 1/4 mm
        np.testing.assert_array_equal(back[~hit], lidar.range_max)
        np.testing.assert_allclose(pool_min_bins(back, 18), pool_min_bins(ranges, 18), atol=0.000126)


def test_scan_validation_and_ignored_returns():
    lidar = LidarConfig()
    points = np.array([[15, 0.0, 1000.0], [0, 10.0, 500.0], [15, 20.0, 0.0], [15, 359.8, 2000.0]])
    ranges, n_valid = scan_to_ranges(points, lidar, LidarMount())
    assert n_valid == 2  # quality 0 and distance 0 are not returns
    assert ranges[0] == pytest.approx(1.0)  # 359.8 deg clockwise is 0.2 deg CCW: ray 0, nearer wins
    assert np.count_nonzero(ranges < lidar.range_max) == 1
    with pytest.raises(ScanError, match="non-finite"):
        scan_to_ranges(np.array([[15, 0.0, np.nan]]), lidar, LidarMount())
    with pytest.raises(ScanError, match="shape"):
        scan_to_ranges(np.zeros((4, 2)), lidar, LidarMount())


def test_recording_save_load_round_trip(episode, tmp_path):
    recording, _ = episode
    back = Recording.load(recording.save(tmp_path / "r.npz"))
    assert len(back.scans) == len(recording.scans)
    for a, b in zip(back.scans, recording.scans, strict=True):
        np.testing.assert_array_equal(a, b)  # the points are already quantised like the device's
    np.testing.assert_array_equal(back.poses, recording.poses)
    assert back.mount() == LidarMount(yaw_deg=180.0)


# ---------------------------------------------------------------------- motor driver
def test_driver_never_sends_beyond_its_limit():
    driver, bus = MotorDriver.fake(MotorConfig(pwm_limit=85))
    for bad in ((86, 0), (0, -86), (1.5, 0), (math.nan, 0), ("40", 0)):
        with pytest.raises(PwmLimitError):
            driver.command(*bad)
    assert bus.writes == []
    driver.command(np.int64(85), -85)
    assert bus.last_pwm(LEFT) == (85, 85) and bus.last_pwm(RIGHT) == (-85, -85)


def test_driver_retries_then_fails_and_stop_never_raises():
    driver, bus = MotorDriver.fake(MotorConfig(write_retries=1))
    bus.fail_writes = 1
    driver.command(10, 10)  # one failure, retried
    assert bus.last_pwm(LEFT) == (10, 10)
    bus.fail_writes = 10
    with pytest.raises(MotorBusError, match=r"left Nano.*0x08.*2 attempt"):
        driver.command(20, 20)
    assert driver.stop() is False  # failed, but did not raise
    bus.fail_writes = 0
    assert driver.stop() is True and bus.last_pwm(LEFT) == (0, 0) == bus.last_pwm(RIGHT)
    status = driver.status()
    assert status["left"].last_seq == bus.commands(LEFT)[-1][0]
    with pytest.raises(ConfigError, match="0x08"):
        MotorConfig(left_bus=1, right_bus=1, left_address=8, right_address=8).validate()


def test_odometry_follows_the_skid_steer_kinematics():
    robot = RobotConfig()
    odo = Odometry(robot)
    odo.pose(0.0)
    odo.update(np.array([2.0, 2.0]), 0.0)
    np.testing.assert_allclose(odo.pose(1.0), [2 * robot.wheel_radius, 0, 0], atol=1e-12)
    odo.update(np.array([-1.0, 1.0]), 1.0)
    _, omega = body_velocity(-1.0, 1.0, robot)
    np.testing.assert_allclose(odo.pose(2.0), [2 * robot.wheel_radius, 0, float(omega)], atol=1e-12)
    odo.update(np.array([1.0, 2.0]), 2.0)  # an arc: radius v / omega
    v, omega = (float(x) for x in body_velocity(1.0, 2.0, robot))
    end = odo.pose(3.0)
    start = np.array([2 * robot.wheel_radius, 0.0])
    th0 = float(body_velocity(-1.0, 1.0, robot)[1])
    center = start + v / omega * np.array([-math.sin(th0), math.cos(th0)])
    assert np.hypot(*(end[:2] - center)) == pytest.approx(abs(v / omega), rel=1e-9)


# ---------------------------------------------------------------------- the loop
def test_loop_reproduces_the_simulators_observations_and_commands(episode, calibration, tmp_path):
    recording, observations = episode
    loop, bus, policy = make_loop(recording, calibration, tmp_path)
    result = loop.run()
    assert result.status == "end_of_recording" and result.driven_steps == len(recording.scans)
    # Same observation code: the robot's observations are the env's, up to the device's 1/4 mm steps
    # (and those steps passed through the policy into the previous-command entries).
    assert len(policy.seen) == len(observations)
    np.testing.assert_allclose(np.array(policy.seen), np.array(observations), atol=1e-3)
    # Same action mapping: the wheel speeds commanded are the env's, and their PWM was sent.
    np.testing.assert_allclose(_logged(tmp_path, "wheel_left", "wheel_right"), recording.wheels, atol=1e-3)
    logged_pwm = np.array(_logged(tmp_path, "pwm_left", "pwm_right"), dtype=int)
    assert np.abs(logged_pwm - calibration.pwm(recording.wheels)).max() <= 1  # rounding at a half count
    sent = [c[1:] for c in bus.commands(LEFT)], [c[1:] for c in bus.commands(RIGHT)]
    assert all((p, p) in sent[0] for p in logged_pwm[:, 0]) and all((p, p) in sent[1] for p in logged_pwm[:, 1])
    assert bus.last_pwm(LEFT) == (0, 0) and bus.last_pwm(RIGHT) == (0, 0)
    assert result.motors_stopped


def test_loop_reproduces_motion_entries_and_a_wider_action_box(calibration, tmp_path):
    """observation.motion (people's closing speeds from the scan tracker) and action.headroom
    through the robot runtime: the same observations as the simulator's, among walking people,
    and the same wheel commands."""
    env_cfg = env_config_from_dict({"world": "restaurant", "control_hz": 5, "observation": {"motion": True},
                                    "action": {"headroom": 1.5}})
    recording, observations = record_episode(SkidSteerNavEnv(config=env_cfg),
                                             random_policy(env_cfg, gain=0.5, forward=FORWARD), seed=4,
                                             max_steps=30, mount=LidarMount(yaw_deg=180.0), jitter_deg=0.3)
    assert len(recording.scans) == 30, recording.metadata["outcome"]
    motion = np.array(observations)[:, 26:44]  # the newest frame's closing speeds
    assert np.count_nonzero(motion) > 10  # people were seen moving
    policy = random_policy(env_cfg, cls=SpyPolicy, gain=0.5, forward=FORWARD)
    loop, _, _ = make_loop(recording, calibration, tmp_path, policy=policy)
    assert loop.run().status == "end_of_recording"
    np.testing.assert_allclose(np.array(policy.seen), np.array(observations), atol=1e-3)
    np.testing.assert_allclose(_logged(tmp_path, "wheel_left", "wheel_right"), recording.wheels, atol=1e-3)


@pytest.mark.parametrize("mode", ["both", "forward"])
def test_loop_slows_near_obstacles_as_the_simulator_does(calibration, tmp_path, mode):
    """action.slow_clearance (either slow_mode) through the robot runtime: from the ranges the
    lidar's points give, the loop slows the same commands by the same scale as the simulator did."""
    from sacnav.sim.kinematics import action_to_wheels

    env_cfg = env_config_from_dict({"world": "two_rooms", "control_hz": 5,
                                    "action": {"slow_clearance": 0.3, "slow_mode": mode}})
    recording, observations = record_episode(SkidSteerNavEnv(config=env_cfg),
                                             random_policy(env_cfg, gain=0.5, forward=4.0), seed=2, max_steps=60)
    policy = random_policy(env_cfg, cls=SpyPolicy, gain=0.5, forward=4.0)
    mapped = np.array([action_to_wheels(policy(o), "coupled", 5.0) for o in observations])
    policy.seen.clear()
    assert (np.abs(recording.wheels) < np.abs(mapped) - 0.1).any(axis=1).sum() > 5  # it was slowed
    loop, _, _ = make_loop(recording, calibration, tmp_path, policy=policy)
    assert loop.run().status in ("end_of_recording", "goal")
    n = len(policy.seen)
    assert n > 10
    # Ranges from the device's 1/4 mm steps: the clearance to about a millimetre, which moves the
    # scale by up to 0.75 / 0.3 m per m (under 1 % of the command at a few cm of clearance).
    np.testing.assert_allclose(_logged(tmp_path, "wheel_left", "wheel_right")[:n], recording.wheels[:n], atol=5e-3,
                               rtol=1e-2)


def test_the_safety_filter_changes_only_the_commands_it_flags(episode, calibration, tmp_path):
    """With filter_commands, every logged command is the policy's mapped action except on the
    steps flagged ``shielded``; a margin larger than the room (no command may get closer to
    anything) flags the forward-driving policy's steps."""
    from sacnav.navigation.shield import ShieldConfig
    from sacnav.sim.kinematics import action_to_wheels

    recording, _ = episode
    loop, _, _ = make_loop(recording, calibration, tmp_path, shield=ShieldConfig(safety_margin=10.0))
    assert loop.run().status == "end_of_recording"
    with open(tmp_path / "steps.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "drive"]
    flagged = 0
    for r in rows:
        wanted = action_to_wheels(np.array([float(r["action_0"]), float(r["action_1"])]), ENV.action.mode,
                                  ENV.robot.max_wheel_speed)
        sent = np.array([float(r["wheel_left"]), float(r["wheel_right"])])
        if r["shielded"] == "1":
            flagged += 1
            assert not np.allclose(sent, wanted, atol=1e-4)
        else:
            assert r["shielded"] == "0"
            np.testing.assert_allclose(sent, wanted, atol=1e-4)
    assert flagged >= len(rows) // 2
    # Without the filter the column stays empty.
    plain_dir = tmp_path / "plain"
    loop, _, _ = make_loop(recording, calibration, plain_dir)
    loop.run()
    with open(plain_dir / "steps.csv") as f:
        assert {r["shielded"] for r in csv.DictReader(f)} == {""}


def _logged(directory, *columns):
    with open(directory / "steps.csv") as f:
        return [tuple(float(row[c]) for c in columns) for row in csv.DictReader(f) if row["status"] == "drive"]


def test_bad_scans_stop_the_motors_at_once_and_the_loop_recovers(episode, calibration, tmp_path):
    recording, _ = episode
    nan_scan = recording.scans[5].copy()
    nan_scan[3, 2] = np.nan
    faults = {5: nan_scan, 9: recording.scans[9][:20], 13: None, 14: None, 15: None}
    loop, _, policy = make_loop(recording, calibration, tmp_path, faults=faults)
    commands = []
    original = loop.motors.command
    loop.motors.command = lambda left, right: (commands.append((loop.steps, left, right)), original(left, right))[1]
    result = loop.run()
    assert result.status == "end_of_recording"
    with open(tmp_path / "steps.csv") as f:
        rows = list(csv.DictReader(f))
    status = {int(r["step"]): (r["status"], r["reason"]) for r in rows}
    assert status[5][0] == "stop" and "non-finite" in status[5][1]
    assert status[9][0] == "stop" and "20 valid returns" in status[9][1]
    # No new scan for three steps: the old one is used while younger than 0.5 s, then the motors stop.
    assert status[13][0] == status[14][0] == "drive"
    assert status[15][0] == "stop" and "old" in status[15][1]
    for step in (5, 9, 15):
        assert [c[1:] for c in commands if c[0] == step + 1] == [(0, 0)]  # sent in the step itself
        assert status[step + 1][0] == "drive"  # and the loop goes on with the next good scan
    assert result.stopped_steps == 3 and result.driven_steps == len(recording.scans) - 3
    # The stopped step's zero command is the observation's previous command on the next step.
    frame_size = len(_frame_names())
    after = policy.seen[5]  # the sixth policy call is step 6, right after the stop
    np.testing.assert_array_equal(after[4:8], 0.0)
    assert after.shape == (4 * frame_size,)


def test_persistent_bad_scans_abort_with_the_motors_stopped(episode, calibration, tmp_path):
    recording, _ = episode
    faults = {i: np.zeros((0, 3)) for i in range(3, len(recording.scans))}
    loop, bus, _ = make_loop(recording, calibration, tmp_path, faults=faults)
    result = loop.run()
    assert result.status == "safety_abort" and "valid returns" in result.reason and result.exit_code == 1
    assert result.stopped_steps == 6  # 1.0 s at 5 Hz: steps 3 to 8
    assert bus.last_pwm(LEFT) == (0, 0) == bus.last_pwm(RIGHT)
    assert json.loads((tmp_path / "run.json").read_text())["result"]["status"] == "safety_abort"


@pytest.mark.parametrize("fault, status", [(RuntimeError("policy crashed"), "error"),
                                           (KeyboardInterrupt(), "interrupted"),
                                           ("sigterm", "interrupted")])
def test_exceptions_ctrl_c_and_sigterm_stop_the_motors(episode, calibration, tmp_path, fault, status):
    recording, _ = episode
    loop, bus, policy = make_loop(recording, calibration, tmp_path)
    previous_handler = signal.getsignal(signal.SIGTERM)
    if fault == "sigterm":
        if threading.current_thread() is not threading.main_thread():
            pytest.skip("SIGTERM is turned into KeyboardInterrupt only in the main thread")
        original = policy.__call__
        calls = []

        def call(obs):
            calls.append(1)
            if len(calls) == 4:
                os.kill(os.getpid(), signal.SIGTERM)  # the handler raises in the main thread right here
            return original(obs)

        loop.policy = call
    else:
        policy.fail_at[3] = fault
    if status == "error":
        with pytest.raises(RuntimeError, match="policy crashed"):
            loop.run()
    else:
        result = loop.run()
        assert result.status == status and result.exit_code == 130
    assert bus.last_pwm(LEFT) == (0, 0) == bus.last_pwm(RIGHT)
    assert bus.commands(LEFT)[-2][1:] != (0, 0)  # it was driving until then
    assert json.loads((tmp_path / "run.json").read_text())["result"]["status"] == status
    assert signal.getsignal(signal.SIGTERM) == previous_handler  # the handler is put back


def test_pwm_never_exceeds_the_calibrated_limit(episode, calibration):
    recording, _ = episode
    wild = random_policy(cls=SpyPolicy, gain=50.0, seed=3)  # saturates the actions
    loop, bus, _ = make_loop(recording, calibration, policy=wild)
    loop.run()
    pwm = np.array([c[1:] for a in (LEFT, RIGHT) for c in bus.commands(a)])
    assert np.abs(pwm).max() == max(calibration.limits) == 85  # saturated at, never beyond, the limit


def test_commands_repeat_faster_than_the_watchdog(episode, calibration):
    recording, _ = episode
    loop, bus, _ = make_loop(recording, calibration)
    loop.run()
    for address in (LEFT, RIGHT):
        times = np.array([t for t, a, _ in bus.writes if a == address])
        assert np.diff(times).max() <= 0.1 + 1e-9 < 0.25


def test_goal_reached_stops_the_robot(episode, calibration):
    recording, _ = episode
    goal = recording.poses[-1][:2]
    near = np.hypot(*(recording.poses[:, :2] - goal).T) <= ENV.task.goal_tolerance
    first = int(np.argmax(near))
    assert first >= 3  # the robot has some way to go
    loop, bus, policy = make_loop(recording, calibration, goal=goal)
    result = loop.run()
    assert result.status == "goal_reached" and result.exit_code == 0
    assert result.steps == first + 1 and len(policy.seen) == first  # no policy call at the goal
    assert bus.last_pwm(LEFT) == (0, 0) == bus.last_pwm(RIGHT)


def test_policies_the_robot_cannot_run_are_refused(episode, calibration):
    recording, _ = episode
    encoders = env_config_from_dict({"world": "two_rooms", "observation": {"encoders": "wheel_speed"}})
    with pytest.raises(ConfigError, match="no encoders"):
        make_loop(recording, calibration, policy=random_policy(encoders))
    motors, _ = MotorDriver.fake(MotorConfig(pwm_limit=60))
    with pytest.raises(ConfigError, match=r"exceed motors\.pwm_limit 60"):
        ControlLoop(random_policy(), calibration, motors, ReplayScanSource(recording), ReplayPose(recording.poses,
                    lambda: 0), recording.goal, LidarMount())
    with pytest.raises(ConfigError, match="goal"):
        RuntimeConfig(policy="p.npz", calibration="c.json").validate()
    with pytest.raises(ConfigError, match="watchdog"):
        SafetyConfig(resend_interval_s=0.3).validate()


def test_dry_run_cli_on_the_committed_recording(episode, tmp_path, capsys):
    policy = random_policy(seed=5)
    path = policy.save(tmp_path / "policy.npz")
    code = main([f"policy={path}", "dry_run=true", f"log_dir={tmp_path / 'logs'}", "max_steps=12"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "step   11" in out and "max_steps" in out and "fake bus" in out
    (run_dir,) = (tmp_path / "logs").iterdir()
    with open(run_dir / "steps.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 12 and {"obs_bin_0", "pwm_left", "scan_age_s"} <= set(rows[0])
    meta = json.loads((run_dir / "run.json").read_text())
    assert meta["policy"]["env"]["control_hz"] == 5 and meta["result"]["status"] == "max_steps"
    with pytest.raises(SystemExit):
        main(["dry_run=true"])  # no policy
    assert "policy=FILE is required" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:
        main([f"policy={tmp_path / 'missing.npz'}", "dry_run=true"])
    assert exit_info.value.code == 2
    assert capsys.readouterr().err.startswith("sacnav.robot: error: no exported policy")
    built = build(RuntimeConfig(policy=str(path), dry_run=True, log_dir=str(tmp_path / "l2"), quiet=True))
    assert built.bus is not None and built.loop.period == pytest.approx(0.2)
    assert built.loop.shield is None
    built.close()
    built = build(RuntimeConfig(policy=str(path), dry_run=True, log_dir=str(tmp_path / "l3"), quiet=True,
                                filter_commands=True))
    assert built.loop.shield is not None
    built.close()
    with pytest.raises(SystemExit):
        main([f"policy={path}", "dry_run=true", "filter_commands=true", "shield.horizon=-1"])
    assert "shield.horizon" in capsys.readouterr().err
