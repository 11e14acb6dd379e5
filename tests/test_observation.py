"""Observation frames: layout, frames, the angle discontinuity, and the stack order."""

import math

import numpy as np
import pytest

from sacnav.config import LidarConfig, ObservationConfig
from sacnav.envs.observation import ObservationBuilder, relative_goal

LIDAR = LidarConfig()
SCAN = np.linspace(1.0, 4.0, 360)


def test_relative_goal_in_robot_and_world_frames():
    pose = np.array([1.0, 1.0, math.pi / 2])  # facing +y
    offset, alpha = relative_goal(pose, np.array([1.0, 3.0]))
    np.testing.assert_allclose(offset, [2.0, 0.0], atol=1e-12)  # straight ahead
    assert alpha == pytest.approx(0.0)
    offset, alpha = relative_goal(pose, np.array([0.0, 1.0]))
    np.testing.assert_allclose(offset, [0.0, 1.0], atol=1e-12)  # to the left
    assert alpha == pytest.approx(math.pi / 2)
    offset, _ = relative_goal(pose, np.array([0.0, 1.0]), frame="world")
    np.testing.assert_allclose(offset, [-1.0, 0.0])


def test_sincos_frame_layout():
    b = ObservationBuilder(ObservationConfig(frame_stack=1), LIDAR, 5.0)
    frame = b.frame(np.array([0.0, 0.0, 0.0]), np.array([0.0, -2.0]), np.array([1.0, -2.0]), SCAN)
    assert frame.dtype == np.float32 and frame.shape == (b.frame_size,) == (26,)
    np.testing.assert_allclose(frame[:2], [0.0, -2.0], atol=1e-6)
    np.testing.assert_allclose(frame[2:4], [-1.0, 0.0], atol=1e-6)  # goal to the right: alpha = -pi/2
    np.testing.assert_allclose(frame[4:8], [1.0, 1.0, -2.0, -2.0])  # FL, RL, FR, RR
    np.testing.assert_allclose(frame[8:], np.minimum.reduceat(np.roll(SCAN, 10), np.arange(0, 360, 20)),
                               rtol=1e-6)
    assert b.space().contains(frame)


def test_angle_variant_wraps_to_zero_two_pi():
    b = ObservationBuilder(ObservationConfig(orientation="angle", lidar=False, frame_stack=1), LIDAR, 5.0)
    assert b.frame_size == 7  # eq. 4.1: x, y, alpha, e1..e4
    right = b.frame(np.zeros(3), np.array([1.0, -1e-3]), np.zeros(2), None)
    left = b.frame(np.zeros(3), np.array([1.0, 1e-3]), np.zeros(2), None)
    # The discontinuity the thesis found: a tiny change of bearing jumps by almost 2 pi.
    assert right[2] == pytest.approx(2 * math.pi - 1e-3, abs=1e-5)
    assert left[2] == pytest.approx(1e-3, abs=1e-5)


def test_frame_stack_is_newest_first_and_filled_on_reset():
    b = ObservationBuilder(ObservationConfig(frame_stack=4, lidar=False), LIDAR, 5.0)
    frames = [np.full(b.frame_size, i, np.float32) for i in range(6)]
    obs = b.reset(frames[0])
    assert obs.shape == (4 * b.frame_size,) and np.all(obs == 0)
    for f in frames[1:]:
        obs = b.push(f)
    np.testing.assert_array_equal(obs.reshape(4, -1)[:, 0], [5, 4, 3, 2])


def test_wrong_scan_size_is_rejected():
    b = ObservationBuilder(ObservationConfig(), LIDAR, 5.0)
    with pytest.raises(ValueError, match="360"):
        b.frame(np.zeros(3), np.ones(2), np.zeros(2), np.ones(100))
