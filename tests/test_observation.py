"""Observation frames: layout, frames, the angle discontinuity, and the stack order."""

import math

import numpy as np
import pytest

from sacnav.config import LidarConfig, ObservationConfig
from sacnav.envs.observation import ObservationBuilder, relative_goal
from sacnav.sim.lidar import pool_min_bins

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


@pytest.mark.parametrize("velocity,bearing_deg,closing", [
    ((-0.5, 0.0), 0.0, 0.5),     # walking straight at the robot, dead ahead
    ((0.4, 0.0), 0.0, -0.4),     # walking away
    ((0.0, 0.6), 0.0, 0.0),      # crossing: no closing speed
    ((0.0, -0.3), 90.0, 0.3),    # to the left, walking at the robot
])
def test_motion_bins_give_the_closing_speed_in_the_persons_bin(velocity, bearing_deg, closing):
    from test_shield import SCAN, disc_scan

    from sacnav.envs.motion import MotionBins
    from sacnav.navigation.tracking import ClusterTracker, TrackingConfig
    from sacnav.planning.grid import scan_to_points

    motion, tracker = MotionBins(LIDAR), ClusterTracker(TrackingConfig())
    pose = np.zeros(3)  # disc_scan's lidar: at the origin, heading +x
    b = np.radians(bearing_deg)
    start = 2.0 * np.array([np.cos(b), np.sin(b)])
    moved = start + 0.2 * np.asarray(velocity)
    scans = [disc_scan(start), disc_scan(moved)]
    np.testing.assert_array_equal(motion(pose, scans[0], 0.0), 0.0)  # one scan: nothing to compare with yet
    out = motion(pose, scans[1], 0.2)
    k = round(bearing_deg / 20) % 18
    # Exactly the tracker's velocity projected on the line to the robot, in the bins the person
    # shows in (at 90 degrees, on the border of bins 4 and 5, both) and nowhere else.
    for t, ranges in zip((0.0, 0.2), scans, strict=True):
        (found, _) = tracker.update(scan_to_points(pose, ranges, SCAN.angles, SCAN.range_max), t)
    (cluster,) = found
    towards = -cluster.points.mean(0) / np.hypot(*cluster.points.mean(0))
    seen = pool_min_bins(scans[1], 18) < SCAN.range_max
    assert seen[k] and seen.sum() == (2 if bearing_deg == 90.0 else 1)
    np.testing.assert_allclose(out[seen], float(cluster.velocity @ towards), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(out[~seen], 0.0)
    # The tracker follows the centroid of the disc's visible arc, which shifts a little less than
    # the disc as the arc's shape changes with distance and bearing: within 0.1 m/s of the truth.
    assert out[k] == pytest.approx(closing, abs=0.1)
    # A new episode's clock restarts: the last scan is forgotten, not compared with.
    np.testing.assert_array_equal(motion(pose, scans[0], 0.0), 0.0)


def test_motion_bins_keep_a_static_scan_at_zero_and_the_frame_carries_them():
    from test_shield import disc_scan

    from sacnav.envs.motion import MotionBins

    pose = np.zeros(3)
    scan = disc_scan((1.5, 0.5))
    motion = MotionBins(LIDAR)
    for t in (0.0, 0.2, 0.4):
        np.testing.assert_array_equal(motion(pose, scan, t), 0.0)
    b = ObservationBuilder(ObservationConfig(frame_stack=1, motion=True), LIDAR, 5.0)
    assert b.frame_size == 26 + 18 and b.frame_names()[-1] == "motion_17"
    goal, wheels = np.array([3.0, 0.0]), np.zeros(2)
    b.frame(pose, goal, wheels, disc_scan((2.0, 0.0)), time=0.0)
    frame = b.frame(pose, goal, wheels, disc_scan((1.9, 0.0)), time=0.2)
    assert frame[26] == pytest.approx(0.5, abs=0.1) and b.space().contains(frame)
    np.testing.assert_array_equal(frame[27:], 0.0)
    scaled = ObservationBuilder(ObservationConfig(frame_stack=1, motion=True, scale=True), LIDAR, 5.0)
    assert scaled.divisor[26:].tolist() == [2.0] * 18  # the tracker's max_speed
    with pytest.raises(ValueError, match=r"observation\.motion needs the scan's time"):
        b.frame(pose, goal, wheels, scan)


def test_motion_needs_the_lidar():
    from sacnav.config import ConfigError, env_config_from_dict

    with pytest.raises(ConfigError, match=r"observation\.motion=true needs observation\.lidar=true"):
        env_config_from_dict({"world": "restaurant", "observation": {"motion": True, "lidar": False}})
