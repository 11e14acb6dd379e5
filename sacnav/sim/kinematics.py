"""Skid-steer kinematics with slip, and the thesis's two action mappings.

Forward speed ``v = r (wL + wR) / 2`` (m/s) and yaw rate ``omega = r (wR - wL) / (chi B)``
(rad/s, counter-clockwise positive) for wheel speeds ``wL, wR`` (rad/s), wheel radius ``r`` (m),
track width ``B`` (m) and slip factor ``chi >= 1``: skid-steer wheels slide sideways in a turn, which
moves the instantaneous centres of rotation of the wheel contacts outwards (an ICR expansion of
``chi``) and lowers the yaw rate below that of a differential drive (``chi = 1``).
"""

from __future__ import annotations

import numpy as np

from sacnav.config import RobotConfig


def body_velocity(wheel_left, wheel_right, robot: RobotConfig):
    """(v m/s, omega rad/s) in the robot frame from left and right wheel speeds (rad/s)."""
    r = robot.wheel_radius
    v = 0.5 * r * (np.asarray(wheel_left) + np.asarray(wheel_right))
    omega = r * (np.asarray(wheel_right) - np.asarray(wheel_left)) / (robot.slip_factor * robot.track_width)
    return v, omega


def wheel_speeds(v, omega, robot: RobotConfig):
    """(wL, wR) rad/s that produce forward speed ``v`` (m/s) and yaw rate ``omega`` (rad/s)."""
    half_track = 0.5 * robot.slip_factor * robot.track_width
    r = robot.wheel_radius
    return (np.asarray(v) - omega * half_track) / r, (np.asarray(v) + omega * half_track) / r


def command_to_wheels(v: float, omega: float, robot: RobotConfig) -> tuple[float, float]:
    """(left, right) wheel speeds (rad/s) for ``(v m/s, omega rad/s)``, within ``max_wheel_speed``:
    when one wheel would exceed it, both are scaled down together, which keeps the curvature
    ``omega / v`` (the path) and gives up speed. The one wheel saturation of sacnav, used by every
    controller that commands ``(v, omega)``."""
    wl, wr = wheel_speeds(float(v), float(omega), robot)
    peak = max(abs(float(wl)), abs(float(wr)))
    scale = min(1.0, robot.max_wheel_speed / peak) if peak > 0 else 1.0
    return float(wl) * scale, float(wr) * scale


def action_to_wheels(action: np.ndarray, mode: str, limit: float) -> np.ndarray:
    """Map a policy action to (left, right) wheel speeds (rad/s), clipped to ``+-limit``.

    ``decoupled``: the action is (left, right). ``coupled``: left = A1 + A2, right = A1 - A2
    (thesis eq. 4.5): A1 drives forward and back, A2 turns on the spot (positive A2 turns
    clockwise, to the right).
    """
    a = np.asarray(action, dtype=np.float64)
    a0, a1 = min(max(float(a[0]), -limit), limit), min(max(float(a[1]), -limit), limit)
    if mode == "coupled":
        a0, a1 = a0 + a1, a0 - a1
    elif mode != "decoupled":
        raise ValueError(f"unknown action mode {mode!r}; valid choices: decoupled, coupled")
    return np.array([min(max(a0, -limit), limit), min(max(a1, -limit), limit)])


def wheels_to_action(wheels: np.ndarray, mode: str) -> np.ndarray:
    """The action that :func:`action_to_wheels` maps to ``wheels`` (left, right, rad/s, within the
    limit): ``decoupled`` the wheels themselves, ``coupled`` A1 = (left + right) / 2,
    A2 = (left - right) / 2."""
    left, right = (float(w) for w in np.asarray(wheels, dtype=np.float64))
    if mode == "coupled":
        return np.array([0.5 * (left + right), 0.5 * (left - right)])
    if mode != "decoupled":
        raise ValueError(f"unknown action mode {mode!r}; valid choices: decoupled, coupled")
    return np.array([left, right])
