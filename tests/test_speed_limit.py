"""action.slow_clearance: the chassis clearance from a scan, the scale it sets, and the same limit
in the training env, the SAC controllers and (tests/test_robot_runtime.py) the robot loop."""

import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sacnav.config import ActionConfig, ConfigError, RobotConfig, env_config_from_dict
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.navigation.controllers import SACController
from sacnav.navigation.shield import ShieldConfig
from sacnav.navigation.state import NavState, ScanGeometry
from sacnav.robot.exported import NumpyPolicy, PolicyMetadata
from sacnav.sim.kinematics import action_to_wheels
from sacnav.sim.speed_limit import SpeedLimit, chassis_extent

ROBOT = RobotConfig()
ANGLES = ScanGeometry.uniform(360, 0.15, 8.0).angles


def test_chassis_extent_is_the_rectangle_along_each_ray():
    corner = math.atan2(ROBOT.width, ROBOT.length)
    extent = chassis_extent(np.array([0.0, math.pi / 2, math.pi, -math.pi / 2, corner, 0.3]), ROBOT)
    np.testing.assert_allclose(extent[:5], [0.133, 0.115, 0.133, 0.115, ROBOT.circumscribed_radius])
    assert extent[5] == pytest.approx(0.133 / math.cos(0.3))  # still on the front face


def wall_ahead(gap: float) -> np.ndarray:
    """Ranges (m) to a wall parallel to the chassis front, ``gap`` m in front of it."""
    ranges = np.full(len(ANGLES), 8.0)
    ahead = np.cos(ANGLES) > 0.2
    ranges[ahead] = (0.133 + gap) / np.cos(ANGLES[ahead])
    return ranges


@pytest.mark.parametrize(("gap", "scale"), [(0.6, 1.0), (0.3, 1.0), (0.15, 0.25 + 0.75 * 0.5), (0.0, 0.25)])
def test_the_scale_falls_linearly_from_one_at_the_clearance_to_the_minimum_at_contact(gap, scale):
    limit = SpeedLimit(ActionConfig(slow_clearance=0.3, slow_min_scale=0.25), ROBOT, ANGLES)
    ranges = wall_ahead(gap)
    assert limit.clearance(ranges) == pytest.approx(gap, abs=1e-9)
    assert limit.scale(ranges) == pytest.approx(scale)
    np.testing.assert_allclose(limit(np.array([4.0, -2.0]), ranges), [4.0 * scale, -2.0 * scale])


@pytest.mark.parametrize(("gap", "scale"), [(0.6, 1.0), (0.15, 0.25 + 0.75 * 0.5), (0.0, 0.25)])
def test_the_forward_mode_scales_the_mean_wheel_speed_and_keeps_the_turn(gap, scale):
    limit = SpeedLimit(ActionConfig(slow_clearance=0.3, slow_min_scale=0.25, slow_mode="forward"), ROBOT, ANGLES)
    left, right = limit(np.array([4.0, -2.0]), wall_ahead(gap))  # forward 1, turn 3 (rad/s)
    assert (left + right) / 2 == pytest.approx(1.0 * scale)
    assert (left - right) / 2 == pytest.approx(3.0)
    np.testing.assert_allclose(limit(np.array([-2.5, -2.5]), wall_ahead(gap)), [-2.5 * scale] * 2)  # reversing


def test_off_by_default_and_bad_values_are_named():
    assert SpeedLimit(ActionConfig(), ROBOT, ANGLES).scale(wall_ahead(0.0)) == 1.0
    assert ActionConfig().slow_mode == "both"
    for key, value in (("slow_clearance", -0.1), ("slow_clearance", 9.0), ("slow_min_scale", 0.0),
                       ("slow_min_scale", 1.5)):
        with pytest.raises(ConfigError, match=rf"action\.{key} must be"):
            env_config_from_dict({"action": {key: value}}).validate()
    with pytest.raises(ConfigError, match=r"unknown action\.slow_mode 'turn'; valid choices: both, forward"):
        env_config_from_dict({"action": {"slow_mode": "turn"}}).validate()


def policy_for(env_cfg, seed=0) -> NumpyPolicy:
    """A random-weight policy that drives forward, with ``env_cfg`` as its training config."""
    from sacnav.envs.observation import ObservationBuilder

    rng = np.random.default_rng(seed)
    sizes = [ObservationBuilder.from_env_config(env_cfg).size, 16]
    trunk = [(rng.normal(0, 1 / math.sqrt(sizes[0]), (16, sizes[0])), np.zeros(16))]
    head = (rng.normal(0, 0.1, (4, 16)), np.array([3.0, 0.0, 0.0, 0.0]))
    box = env_cfg.robot.max_wheel_speed
    return NumpyPolicy(trunk, head, PolicyMetadata(sizes[0], 2, [16], [-box] * 2, [box] * 2, env_cfg))


@pytest.mark.parametrize("mode", ["both", "forward"])
def test_env_and_controller_slow_the_same_command_by_the_scan_the_policy_saw(mode):
    """two_rooms with a forward-driving policy: the env's wheel command is the mapped action
    slowed by the previous scan's clearance, the controller's is the same, the reward's action
    terms see the policy's action, and near walls the robot is slowed."""
    cfg = env_config_from_dict({"world": "two_rooms", "control_hz": 5, "reward": {"mode": "eq4_8_smooth"},
                                "action": {"slow_clearance": 0.3, "slow_min_scale": 0.25, "slow_mode": mode}})
    env, policy = SkidSteerNavEnv(config=cfg), policy_for(cfg)
    limit = SpeedLimit(cfg.action, cfg.robot, ANGLES)
    controller = SACController(policy)
    obs, info = env.reset(seed=5)
    state = NavState(info["robot_pose"], np.zeros(2), np.zeros(2), env.ranges.copy(), info["goal"])
    controller.reset(state)
    scales, previous = [], np.zeros(2)
    for _ in range(120):
        wheels = controller.act(state)
        action = policy(obs)
        scan = env.ranges.copy()
        obs, _, terminated, truncated, info = env.step(action)
        mapped = action_to_wheels(action, cfg.action.mode, 5.0)
        expected = mapped * limit.scale(scan)
        if mode == "forward":
            expected = expected + (1.0 - limit.scale(scan)) * 0.5 * (mapped[0] - mapped[1]) * np.array([1.0, -1.0])
        np.testing.assert_allclose(env.wheels, expected)
        np.testing.assert_allclose(wheels, env.wheels)
        clipped = np.clip(action, -5.0, 5.0)
        w = cfg.reward.smoothness_weight
        assert info["reward_terms"]["smoothness"] == pytest.approx(-w * np.square(clipped - previous).sum())
        previous = clipped
        scales.append(limit.scale(scan))
        state = NavState(info["robot_pose"], env.wheels.copy(), np.zeros(2), env.ranges.copy(), info["goal"])
        if terminated or truncated:
            break
    assert min(scales) < 0.9 and max(scales) == 1.0  # slowed near a wall, free in the open


def test_the_limit_off_steps_as_before_and_the_env_checks():
    base = env_config_from_dict({"world": "two_rooms"})
    slowed = env_config_from_dict({"world": "two_rooms", "action": {"slow_clearance": 0.3}})
    check_env(SkidSteerNavEnv(config=slowed))
    runs = []
    for cfg in (base, env_config_from_dict({"world": "two_rooms", "action": {"slow_min_scale": 0.5}})):
        env = SkidSteerNavEnv(config=cfg)
        env.reset(seed=2)
        runs.append(np.array([env.step(np.array([4.0, 0.5]))[0] for _ in range(30)]))
    np.testing.assert_array_equal(runs[0], runs[1])  # slow_min_scale alone does nothing


def test_training_behind_the_shield_refuses_the_limit():
    from sacnav.training.shielded_env import ShieldedEnv

    env = SkidSteerNavEnv(config=env_config_from_dict({"world": "two_rooms", "action": {"slow_clearance": 0.3}}))
    with pytest.raises(ConfigError, match=r"action\.slow_clearance=0\.3"):
        ShieldedEnv(env, ShieldConfig())
