"""The Pymunk side of the simulation: a top-down 2D world in metres with no gravity.

The chassis is a dynamic box. A kinematic *control body* carries the target motion from the
skid-steer kinematics, and a pivot joint and a gear joint with ``max_bias = 0`` and limited force
and torque pull the chassis towards it each physics step (the pattern of pymunk's tank example):
in free space the chassis follows the kinematics exactly, and against an obstacle the traction
limit is reached, so the robot pushes, slips and stalls instead of passing through. Pedestrians
are kinematic discs moved by the crowd model; they push the robot but are not pushed.

A kinematic body has infinite mass: a person walking on into a robot that is already against a
wall would squeeze it into the wall without bound, and one still walking when the robot itself
closes the last millimetres kicks it at their own speed. Where contact does not end the episode
(``hold_back_pedestrians``), a person whose next physics step would end within a safety distance
of the chassis and closer to it than they are is stopped where they stand for the rest of that
crowd update (:meth:`PhysicsWorld.take_stopped` tells the crowd model). The safety distance is
``(v_max + omega_max r) / physics_hz``, the robot's top speed plus its top yaw rate times its
circumscribed radius, over one physics step: at least twice what any point of the chassis can
travel in one step, so that a person never comes to touch the robot of their own motion, nor
stands in its way still moving. Contact then only comes from the robot driving into someone at
rest (or walking away or along), and its traction limit bounds that push like a push on a wall.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from sacnav.config import RobotConfig
from sacnav.sim.geometry import Shapes

ROBOT, STATIC, PEDESTRIAN = 1, 2, 3
COLLISION_SLOP = 0.001  # m, overlap Pymunk leaves unresolved
# A person is checked against the chassis every physics step only if the crowd update can bring
# them this close (m): a safety allowance on top of the distance both can cover in the update.
_REACH_ALLOWANCE = 0.05
# Pymunk objects guard attribute assignment against typos in Python, which costs more than the
# physics step itself here; the hot loop sets the properties through the plain setter.
_set = object.__setattr__


class PhysicsWorld:
    """One episode's Pymunk space: static scene, the robot and the pedestrians."""

    def __init__(self, robot: RobotConfig, static: Shapes, physics_hz: float, hold_back_pedestrians: bool = False):
        self.robot_config = robot
        self.dt = 1.0 / physics_hz
        self.hold_back = hold_back_pedestrians
        yaw = 2.0 * robot.wheel_radius * robot.max_wheel_speed / (robot.slip_factor * robot.track_width)
        self.safety_distance = (robot.max_speed + yaw * robot.circumscribed_radius) * self.dt  # m
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        # Pymunk's defaults assume pixels: allow at most 1 mm of overlap, in metres.
        space.collision_slop = COLLISION_SLOP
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
        self.pedestrian_radius = 0.0
        self._ped_velocity = np.zeros((0, 2))
        self._ped_check = np.zeros(0, bool)  # people near enough to be checked every physics step
        self._ped_stopped = np.zeros(0, bool)
        self.contact_static = False
        self.contact_pedestrian = False
        self.static_penetration = 0.0
        space.on_collision(ROBOT, STATIC, pre_solve=self._on_static)
        space.on_collision(ROBOT, PEDESTRIAN, pre_solve=self._on_pedestrian)

    def clear_contacts(self) -> None:
        """Forget the contacts seen so far: flags and :attr:`static_penetration`."""
        self.contact_static = self.contact_pedestrian = False
        self.static_penetration = 0.0

    def _on_static(self, arbiter, space, data) -> None:
        self.contact_static = True
        # The overlap as collision detection finds it, before the solver pushes the chassis out:
        # the deepest the chassis is ever inside a solid.
        depth = -min(p.distance for p in arbiter.contact_point_set.points)
        if depth > self.static_penetration:
            self.static_penetration = depth

    def _on_pedestrian(self, arbiter, space, data) -> None:
        self.contact_pedestrian = True

    def add_pedestrians(self, positions: np.ndarray, radius: float) -> None:
        self.pedestrian_radius = radius
        n = len(self.pedestrians) + len(positions)
        self._ped_velocity = np.zeros((n, 2))
        self._ped_check = np.zeros(n, bool)
        self._ped_stopped = np.zeros(n, bool)
        for p in positions:
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            body.position = (float(p[0]), float(p[1]))
            shape = pymunk.Circle(body, radius)
            shape.collision_type = PEDESTRIAN
            self.space.add(body, shape)
            self.pedestrians.append(body)

    def set_pedestrians(self, positions: np.ndarray, velocities: np.ndarray, interval: float | None = None) -> None:
        """Place each person (m, world frame) and set the velocity (m/s) it keeps until the next
        crowd update, ``interval`` s from now (None: unknown, every person is checked)."""
        for body, p, v in zip(self.pedestrians, positions.tolist(), velocities.tolist(), strict=True):
            _set(body, "position", p)
            _set(body, "velocity", v)
        if self.hold_back:
            self._ped_velocity = np.array(velocities, dtype=np.float64).reshape(-1, 2)
            if interval is None:
                self._ped_check = np.ones(len(self.pedestrians), bool)
            else:
                # Only people who can reach the chassis before the next update need the per-step
                # check; the robot is bounded by twice its top speed (spin included).
                r = self.robot_config
                reach = (r.circumscribed_radius + self.pedestrian_radius + _REACH_ALLOWANCE
                         + interval * (np.hypot(*self._ped_velocity.T) + 2.0 * r.max_speed))
                gap = np.hypot(*(np.asarray(positions, np.float64).reshape(-1, 2) - tuple(self.body.position)).T)
                self._ped_check = (gap <= reach) & np.any(self._ped_velocity != 0.0, axis=1)

    def take_stopped(self) -> np.ndarray:
        """Mask (N,) of the people stopped short of the chassis since the last call."""
        stopped = self._ped_stopped
        self._ped_stopped = np.zeros(len(self.pedestrians), bool)
        return stopped

    def _hold_back_pedestrians(self) -> None:
        """Stop every person whose coming physics step would end within :attr:`safety_distance` of
        the chassis and closer to it than they are now (see the module docstring)."""
        idx = np.flatnonzero(self._ped_check)
        pos = np.array([tuple(self.pedestrians[i].position) for i in idx.tolist()]).reshape(-1, 2)
        # Now and after the step, in one call.
        clear = chassis_clearance(self.robot_config, self.pose,
                                  np.concatenate([pos, pos + self._ped_velocity[idx] * self.dt]),
                                  self.pedestrian_radius)
        now, after = clear[: len(idx)], clear[len(idx):]
        # 1 nm of tolerance lets people walk along the chassis without rounding stopping them.
        stop = after < np.minimum(now, self.safety_distance) - 1e-9
        for i in idx[stop].tolist():
            _set(self.pedestrians[i], "velocity", (0.0, 0.0))
            self._ped_velocity[i] = 0.0
            self._ped_check[i] = False
            self._ped_stopped[i] = True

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
        if self.hold_back and self._ped_check.any():
            self._hold_back_pedestrians()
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


def chassis_clearance(robot: RobotConfig, pose: np.ndarray, centers: np.ndarray, radius: float) -> np.ndarray:
    """Signed distance (m) from the chassis outline at ``pose`` (x, y, heading; world frame) to the
    edges of discs of ``radius`` (m) at ``centers`` (N, 2); negative where they overlap."""
    rel = np.asarray(centers, np.float64).reshape(-1, 2) - pose[:2]
    c, s = math.cos(pose[2]), math.sin(pose[2])
    # Into the robot frame, then the exact signed distance of a box.
    dx = np.abs(c * rel[:, 0] + s * rel[:, 1]) - 0.5 * robot.length
    dy = np.abs(-s * rel[:, 0] + c * rel[:, 1]) - 0.5 * robot.width
    outside = np.hypot(np.maximum(dx, 0.0), np.maximum(dy, 0.0))
    return outside + np.minimum(np.maximum(dx, dy), 0.0) - radius


def _static_shapes(body: pymunk.Body, shapes: Shapes) -> list[pymunk.Shape]:
    out: list[pymunk.Shape] = []
    for corners in shapes.box_corners():
        out.append(pymunk.Poly(body, [tuple(c) for c in corners.tolist()]))
    for c, r in zip(shapes.circle_centers.tolist(), shapes.circle_radii.tolist(), strict=True):
        out.append(pymunk.Circle(body, r, tuple(c)))
    return out
