"""Contact physics: no tunnelling through thin walls, stalling against obstacles, contact flags."""

import math

import numpy as np
import pytest

from sacnav.config import RobotConfig
from sacnav.sim.geometry import Shapes
from sacnav.sim.kinematics import body_velocity
from sacnav.sim.physics import PhysicsWorld, chassis_clearance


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


def _herd(world: PhysicsWorld, steps: int, command: tuple[float, float], speed: float = 0.8) -> float:
    """Walk every person straight at the robot at ``speed`` (m/s), re-aimed at 10 Hz like the
    crowd model, for ``steps`` physics steps; returns the deepest static overlap (m)."""
    worst = 0.0
    for k in range(steps):
        if k % 6 == 0:
            pos = world.pedestrian_positions()
            to = world.pose[:2] - pos
            world.take_stopped()
            world.set_pedestrians(pos, speed * to / np.linalg.norm(to, axis=1, keepdims=True), 0.1)
        world.step(*command)
        worst = max(worst, world.static_penetration)
        world.static_penetration = 0.0
    return worst


@pytest.mark.parametrize("command", [(0.275, 0.0), (0.0, 1.59), (0.0, 0.0)], ids=["push", "spin", "idle"])
def test_herded_pedestrians_cannot_squeeze_the_robot_into_a_wall(command):
    """A robot in a corner, pressing on a wall, spinning or idle, with four people walking
    straight at it: with hold-back they stop short, and the chassis stays within the collision slop
    of the walls; without it, infinite-mass people push it deep into them."""
    from sacnav.sim.physics import COLLISION_SLOP

    robot = RobotConfig()
    walls = Shapes.boxes([(1.5, 0.0), (0.9, 0.45)], [(0.1, 2.0), (1.0, 0.1)])
    people = np.array([[0.5, 0.0], [0.7, -0.4], [1.2, -0.6], [0.4, -0.5]])
    depth = {}
    for hold in (True, False):
        world = PhysicsWorld(robot, walls, physics_hz=60.0, hold_back_pedestrians=hold)
        world.set_pose(1.2, 0.0, 0.3)
        for _ in range(60):  # into the corner
            world.step(0.275, 0.0)
        world.clear_contacts()  # the impact's own overlap is not the people's doing
        world.add_pedestrians(people, 0.2)
        depth[hold] = _herd(world, 1200, command)
        if hold:
            # They walked up to the robot and stopped there, never touching it.
            gaps = chassis_clearance(robot, world.pose, world.pedestrian_positions(), 0.2)
            assert gaps.min() > 0.0 and np.sort(gaps)[1] < 0.05
    assert depth[True] <= COLLISION_SLOP + 5e-5
    assert depth[False] > 0.05


def test_hold_back_lets_people_walk_away_and_along():
    robot = RobotConfig()
    world = PhysicsWorld(robot, Shapes.empty(), physics_hz=60.0, hold_back_pedestrians=True)
    world.set_pose(0.0, 0.0, 0.0)
    # Touching the robot's front, then walking away; touching its side, walking along it.
    world.add_pedestrians(np.array([[0.133 + 0.2, 0.0], [0.0, 0.115 + 0.2]]), 0.2)
    world.set_pedestrians(world.pedestrian_positions(), np.array([[0.5, 0.0], [0.5, 0.0]]), 0.1)
    for _ in range(6):
        world.step(0.0, 0.0)
    np.testing.assert_allclose(world.pedestrian_positions(), [[0.383, 0.0], [0.05, 0.315]], atol=1e-9)
    assert not world.take_stopped().any()
    # Walking into the robot from the side: stopped where the next step would end within the
    # safety distance, i.e. less than one step (0.8 m/s / 60 Hz) beyond it.
    safety = world.safety_distance
    assert safety == pytest.approx((0.275 + 2 * 0.275 / (1.5 * 0.23) * robot.circumscribed_radius) / 60)
    world.set_pedestrians(np.array([[0.0, 0.4]]).repeat(2, 0), np.array([[0.0, -0.8], [0.0, -0.8]]), 0.1)
    for _ in range(12):
        world.step(0.0, 0.0)
    gaps = chassis_clearance(robot, world.pose, world.pedestrian_positions(), 0.2)
    assert np.all(gaps >= safety) and np.all(gaps < safety + 0.8 / 60)
    assert world.take_stopped().all() and not world.take_stopped().any()


def test_chassis_clearance_is_the_signed_distance_of_the_box():
    robot = RobotConfig()
    pose = np.array([1.0, 2.0, np.pi / 2])  # facing +y: the chassis is 0.230 wide in x, 0.266 long in y
    centers = np.array([[1.0, 2.0 + 0.133 + 0.5], [1.0 + 0.115 + 0.3, 2.0], [1.0 + 0.115 + 0.3, 2.0 + 0.133 + 0.4],
                        [1.0, 2.0]])
    expected = [0.5 - 0.2, 0.3 - 0.2, 0.5 - 0.2, -0.115 - 0.2]
    np.testing.assert_allclose(chassis_clearance(robot, pose, centers, 0.2), expected, atol=1e-12)


def test_static_penetration_is_the_overlap_pymunk_found():
    robot = RobotConfig()
    world = PhysicsWorld(robot, Shapes.boxes([(1.0, 0.0)], [(0.1, 1.0)]), physics_hz=60.0)
    # Placed 3 mm into the wall's face at x = 0.9, at rest.
    world.set_pose(0.9 - robot.length / 2 + 0.003, 0.0, 0.0)
    world.step(0.0, 0.0)
    assert world.contact_static and world.static_penetration == pytest.approx(0.003, abs=1e-6)
    world.clear_contacts()
    assert not world.contact_static and world.static_penetration == 0.0
