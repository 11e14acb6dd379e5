"""Skid-steer kinematics and the action mappings, against closed-form answers."""

import math

import numpy as np
import pytest

from sacnav.config import RobotConfig
from sacnav.sim.geometry import Shapes
from sacnav.sim.kinematics import action_to_wheels, body_velocity, wheel_speeds, wheels_to_action
from sacnav.sim.physics import PhysicsWorld

ROBOT = RobotConfig()


def test_body_velocity_closed_form():
    v, w = body_velocity(5.0, 5.0, ROBOT)
    assert v == pytest.approx(0.055 * 5.0)
    assert w == pytest.approx(0.0)
    v, w = body_velocity(-2.0, 2.0, ROBOT)
    assert v == pytest.approx(0.0)
    assert w == pytest.approx(0.055 * 4.0 / (1.5 * 0.230))


def test_wheel_speeds_inverts_body_velocity():
    rng = np.random.default_rng(0)
    wl, wr = rng.uniform(-5, 5, 50), rng.uniform(-5, 5, 50)
    back = wheel_speeds(*body_velocity(wl, wr, ROBOT), ROBOT)
    np.testing.assert_allclose(back, (wl, wr), atol=1e-12)


def test_slip_factor_one_is_differential_drive():
    diff = RobotConfig(slip_factor=1.0)
    _, w = body_velocity(-1.0, 1.0, diff)
    assert w == pytest.approx(2 * 0.055 / 0.230)


def test_coupled_and_decoupled_mappings():
    np.testing.assert_allclose(action_to_wheels([2.0, -1.0], "decoupled", 5.0), [2.0, -1.0])
    np.testing.assert_allclose(action_to_wheels([2.0, 1.0], "coupled", 5.0), [3.0, 1.0])
    np.testing.assert_allclose(action_to_wheels([0.0, 1.5], "coupled", 5.0), [1.5, -1.5])
    # Sums beyond the wheel limit are clipped, as are inputs beyond the action box.
    np.testing.assert_allclose(action_to_wheels([4.0, 3.0], "coupled", 5.0), [5.0, 1.0])
    np.testing.assert_allclose(action_to_wheels([9.0, -9.0], "decoupled", 5.0), [5.0, -5.0])
    with pytest.raises(ValueError, match="decoupled, coupled"):
        action_to_wheels([0, 0], "tank", 5.0)


@pytest.mark.parametrize("mode", ["coupled", "decoupled"])
def test_wheels_to_action_inverts_the_mapping_within_the_limit(mode):
    wheels = np.random.default_rng(1).uniform(-5, 5, (50, 2))
    for w in wheels:
        action = wheels_to_action(w, mode)
        assert np.all(np.abs(action) <= 5.0)
        np.testing.assert_allclose(action_to_wheels(action, mode, 5.0), w, atol=1e-12)
    np.testing.assert_allclose(wheels_to_action([3.0, 1.0], "coupled"), [2.0, 1.0])
    with pytest.raises(ValueError, match="decoupled, coupled"):
        wheels_to_action([0, 0], "tank")


def _free_world(x=5.0, y=5.0, heading=0.0, robot=ROBOT):
    world = PhysicsWorld(robot, Shapes.empty(), physics_hz=60.0)
    world.set_pose(x, y, heading)
    return world


def _run(world, v, w, steps):
    for _ in range(steps):
        world.step(float(v), float(w))
    return world.pose


def test_straight_line_speed_in_simulation():
    world = _free_world(heading=0.3)
    v, w = body_velocity(4.0, 4.0, ROBOT)
    # The traction limit (20 N on 3 kg) brings the chassis to speed within a few steps.
    x0, y0, _ = _run(world, v, w, 30)
    x, y, heading = _run(world, v, w, 120)  # then 2 s at steady speed
    assert math.hypot(x - x0, y - y0) == pytest.approx(2.0 * 0.055 * 4.0, rel=1e-6)
    assert math.atan2(y - 5.0, x - 5.0) == pytest.approx(0.3, abs=1e-6)
    assert heading == pytest.approx(0.3, abs=1e-9)


def test_spin_in_place_yaw_rate_in_simulation():
    world = _free_world()
    v, w = body_velocity(-5.0, 5.0, ROBOT)
    _, _, h0 = _run(world, v, w, 30)
    x, y, heading = _run(world, v, w, 60)  # 1 s at steady yaw rate
    assert heading - h0 == pytest.approx(0.055 * 10.0 / (1.5 * 0.230), rel=1e-6)
    assert math.hypot(x - 5.0, y - 5.0) < 1e-6
    measured_v, measured_w = world.body_velocity()
    assert measured_w == pytest.approx(float(w), rel=1e-6)
    assert abs(measured_v) < 1e-9
