"""The Pymunk side of the simulation: a top-down 2D world in metres with no gravity.

The chassis is a dynamic box. A kinematic *control body* carries the target motion from the
skid-steer kinematics, and a pivot joint and a gear joint with ``max_bias = 0`` and limited force
and torque pull the chassis towards it each physics step (the pattern of pymunk's tank example):
in free space the chassis follows the kinematics exactly, and against an obstacle the traction
limit is reached, so the robot pushes, slips and stalls instead of passing through. Pedestrians
are kinematic discs moved by the crowd model; they push the robot but are not pushed.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from sacnav.config import RobotConfig
from sacnav.sim.geometry import Shapes

ROBOT, STATIC, PEDESTRIAN = 1, 2, 3
# Pymunk objects guard attribute assignment against typos in Python, which costs more than the
# physics step itself here; the hot loop sets the properties through the plain setter.
_set = object.__setattr__


class PhysicsWorld:
    """One episode's Pymunk space: static scene, the robot and the pedestrians."""

    def __init__(self, robot: RobotConfig, static: Shapes, physics_hz: float):
        self.robot_config = robot
        self.dt = 1.0 / physics_hz
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        # Pymunk's defaults assume pixels: allow at most 1 mm of overlap, in metres.
        space.collision_slop = 0.001
        space.iterations = 10
        self.space = space

        for shape in _static_shapes(space.static_body, static):
            shape.collision_type = STATIC
            shape.friction = 0.5
            space.add(shape)

        moment = pymunk.moment_for_box(robot.mass, (robot.length, robot.width))
        self.body = pymunk.Body(robot.mass, moment)
        chassis = pymunk.Poly.create_box(self.body, (robot.length, robot.width))
        chassis.collision_type = ROBOT
        chassis.friction = 0.5
        self.control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        pivot = pymunk.PivotJoint(self.control, self.body, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0  # velocity constraint only: no position correction
        pivot.max_force = robot.max_traction_force
        gear = pymunk.GearJoint(self.control, self.body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = robot.max_traction_torque
        space.add(self.body, chassis, self.control, pivot, gear)

        self.pedestrians: list[pymunk.Body] = []
        self.contact_static = False
        self.contact_pedestrian = False
        space.on_collision(ROBOT, STATIC, pre_solve=self._on_static)
        space.on_collision(ROBOT, PEDESTRIAN, pre_solve=self._on_pedestrian)

    def _on_static(self, arbiter, space, data) -> None:
        self.contact_static = True

    def _on_pedestrian(self, arbiter, space, data) -> None:
        self.contact_pedestrian = True

    def add_pedestrians(self, positions: np.ndarray, radius: float) -> None:
        for p in positions:
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            body.position = (float(p[0]), float(p[1]))
            shape = pymunk.Circle(body, radius)
            shape.collision_type = PEDESTRIAN
            self.space.add(body, shape)
            self.pedestrians.append(body)

    def set_pedestrians(self, positions: np.ndarray, velocities: np.ndarray) -> None:
        """Place each person and set the velocity it keeps until the next crowd update."""
        for body, p, v in zip(self.pedestrians, positions.tolist(), velocities.tolist(), strict=True):
            _set(body, "position", p)
            _set(body, "velocity", v)

    def pedestrian_positions(self) -> np.ndarray:
        return np.array([tuple(b.position) for b in self.pedestrians]).reshape(-1, 2)

    def set_pose(self, x: float, y: float, heading: float) -> None:
        for body in (self.body, self.control):
            body.position = (x, y)
            body.angle = heading
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0

    def step(self, v: float, omega: float) -> None:
        """One physics step with target forward speed ``v`` (m/s) and yaw rate ``omega`` (rad/s)."""
        angle = self.body.angle
        _set(self.control, "velocity", (v * math.cos(angle), v * math.sin(angle)))
        _set(self.control, "angular_velocity", omega)
        self.space.step(self.dt)

    @property
    def pose(self) -> np.ndarray:
        """(x m, y m, heading rad) of the chassis centre in the world frame."""
        x, y = self.body.position
        return np.array([x, y, self.body.angle])

    def body_velocity(self) -> tuple[float, float]:
        """Measured (forward speed m/s, yaw rate rad/s) of the chassis in the robot frame."""
        vx, vy = self.body.velocity
        a = self.body.angle
        return vx * math.cos(a) + vy * math.sin(a), self.body.angular_velocity


def _static_shapes(body: pymunk.Body, shapes: Shapes) -> list[pymunk.Shape]:
    out: list[pymunk.Shape] = []
    for corners in shapes.box_corners():
        out.append(pymunk.Poly(body, [tuple(c) for c in corners.tolist()]))
    for c, r in zip(shapes.circle_centers.tolist(), shapes.circle_radii.tolist(), strict=True):
        out.append(pymunk.Circle(body, r, tuple(c)))
    return out
