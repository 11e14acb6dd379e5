"""Contact physics: no tunnelling through thin walls, stalling against obstacles, contact flags."""

import math

import numpy as np
import pytest

from sacnav.config import RobotConfig
from sacnav.sim.geometry import Shapes
from sacnav.sim.kinematics import body_velocity
from sacnav.sim.physics import PhysicsWorld


@pytest.mark.parametrize("thickness", [0.005, 0.01, 0.02])
@pytest.mark.parametrize("approach", [0.0, 0.4, -0.7])
def test_full_speed_never_tunnels_through_a_thin_wall(thickness, approach):
    robot = RobotConfig()
    wall = Shapes.boxes([(2.0, 0.0)], [(thickness / 2, 3.0)])
    world = PhysicsWorld(robot, wall, physics_hz=60.0)
    world.set_pose(1.0, 0.0, approach)
    v, w = body_velocity(robot.max_wheel_speed, robot.max_wheel_speed, robot)
    xs = []
    for _ in range(60 * 20):  # 20 s flat out into the wall
        world.step(float(v), float(w))
        xs.append(world.pose[0])
    assert world.contact_static
    # The chassis's half diagonal bounds how close its centre gets to the wall's near face.
    assert max(xs) < 2.0 - thickness / 2 - robot.width / 2 + 1e-3
    assert max(xs) > 2.0 - thickness / 2 - robot.circumscribed_radius - 0.01  # it did reach it


def test_faster_robot_still_does_not_tunnel():
    robot = RobotConfig(max_wheel_speed=40.0, max_traction_force=200.0)  # 2.2 m/s
    world = PhysicsWorld(robot, Shapes.boxes([(2.0, 0.0)], [(0.005, 3.0)]), physics_hz=60.0)
    world.set_pose(0.5, 0.0, 0.0)
    v, _ = body_velocity(40.0, 40.0, robot)
    for _ in range(600):
        world.step(float(v), 0.0)
        assert world.pose[0] < 2.0
    assert world.contact_static


def test_robot_stalls_against_a_wall_and_can_back_off():
    robot = RobotConfig()
    world = PhysicsWorld(robot, Shapes.boxes([(1.5, 0.0)], [(0.1, 2.0)]), physics_hz=60.0)
    world.set_pose(1.0, 0.0, 0.0)
    v, _ = body_velocity(5.0, 5.0, robot)
    for _ in range(300):
        world.step(float(v), 0.0)
    x_stalled = world.pose[0]
    assert x_stalled == pytest.approx(1.4 - robot.length / 2, abs=2e-3)
    assert abs(world.body_velocity()[0]) < 1e-2
    for _ in range(60):
        world.step(-float(v), 0.0)
    assert world.pose[0] < x_stalled - 0.2


def test_pedestrian_contact_is_reported_apart_from_static():
    robot = RobotConfig()
    world = PhysicsWorld(robot, Shapes.empty(), physics_hz=60.0)
    world.set_pose(0.0, 0.0, 0.0)
    world.add_pedestrians(np.array([[1.0, 0.0]]), 0.2)
    world.set_pedestrians(np.array([[1.0, 0.0]]), np.array([[-0.5, 0.0]]))
    for _ in range(120):
        world.step(0.0, 0.0)
    assert world.contact_pedestrian and not world.contact_static
    # Kinematic people push the robot.
    assert world.pose[0] < -0.1
    np.testing.assert_allclose(world.pedestrian_positions(), [[1.0 - 0.5 * 2.0, 0.0]], atol=1e-9)


def test_pose_round_trip():
    world = PhysicsWorld(RobotConfig(), Shapes.empty(), physics_hz=60.0)
    world.set_pose(1.0, 2.0, math.pi / 3)
    np.testing.assert_allclose(world.pose, [1.0, 2.0, math.pi / 3])
