"""The lidar: exact ranges to walls and circles, the 18-bin pooling, noise and dropouts."""

import math

import numpy as np
import pytest

from sacnav.config import LidarConfig
from sacnav.sim.geometry import Shapes
from sacnav.sim.lidar import Lidar, bin_center_angles, cast_reference, pool_min_bins

CFG = LidarConfig()


def square_room(size=4.0, t=0.2):
    """Interior [0, size]^2 with walls of thickness t outside it."""
    h = size / 2
    return Shapes.boxes([(h, -t / 2), (h, size + t / 2), (-t / 2, h), (size + t / 2, h)],
                        [(h + t, t / 2), (h + t, t / 2), (t / 2, h + t), (t / 2, h + t)])


def lidar_for(shapes, config=CFG):
    lidar = Lidar(config)
    lidar.set_static(shapes)
    return lidar


def test_ranges_to_walls_from_the_centre():
    lidar = lidar_for(square_room())
    ranges = lidar.scan(np.array([2.0, 2.0]), 0.0)
    angles = np.deg2rad(np.arange(360))
    # Distance to the square's boundary along each ray: 2 / max(|cos|, |sin|).
    expected = 2.0 / np.maximum(np.abs(np.cos(angles)), np.abs(np.sin(angles)))
    np.testing.assert_allclose(ranges, expected, atol=1e-9)


def test_robot_frame_convention_forward_and_left():
    lidar = lidar_for(square_room())
    # At (1, 3) facing +y (heading pi/2): forward wall 1 m away, left (-x) wall 1 m, right 3 m.
    ranges = lidar.scan(np.array([1.0, 3.0]), math.pi / 2)
    assert ranges[0] == pytest.approx(1.0)
    assert ranges[90] == pytest.approx(1.0)
    assert ranges[180] == pytest.approx(3.0)
    assert ranges[270] == pytest.approx(3.0)


def test_circle_range_and_angular_extent():
    circle = Shapes.circles([(3.0, 0.0)], 0.5)
    ranges = lidar_for(circle).scan(np.array([0.0, 0.0]), 0.0)
    assert ranges[0] == pytest.approx(2.5)
    # Rays at k degrees hit while sin(k) <= 0.5 / 3, at the near root of the quadratic.
    half = math.degrees(math.asin(0.5 / 3.0))
    for k in range(1, 12):
        a = math.radians(k)
        if k <= half:
            b = 3.0 * math.cos(a)
            assert ranges[k] == pytest.approx(b - math.sqrt(b * b - 9.0 + 0.25))
            assert ranges[-k] == pytest.approx(ranges[k])
        else:
            assert ranges[k] == CFG.range_max


def test_moving_circles_and_range_limits():
    lidar = lidar_for(Shapes.empty())
    ranges = lidar.scan(np.array([0.0, 0.0]), 0.0, circles=(np.array([[0.0, 1.0], [0.1, 0.0]]), np.array([0.2, 0.02])))
    assert ranges[90] == pytest.approx(0.8)
    assert ranges[0] == CFG.range_min  # 0.08 m away: below the minimum range
    assert ranges[180] == CFG.range_max  # nothing there


@pytest.mark.parametrize("seed", range(5))
def test_matches_brute_force_reference(seed):
    rng = np.random.default_rng(seed)
    shapes = Shapes.concat([
        square_room(10.0),
        Shapes.boxes(rng.uniform(1, 9, (15, 2)), rng.uniform(0.05, 0.6, (15, 2)), rng.uniform(0, np.pi, 15)),
        Shapes.circles(rng.uniform(1, 9, (30, 2)), rng.uniform(0.01, 0.4, 30)),
    ])
    lidar = lidar_for(shapes)
    tested = 0
    while tested < 4:
        origin = rng.uniform(0.3, 9.7, 2)
        if shapes.signed_distance(origin[None])[0] < 0.05:
            continue
        heading = rng.uniform(-10, 10)
        np.testing.assert_allclose(lidar.scan(origin, heading), cast_reference(origin, heading, shapes, CFG),
                                   atol=1e-9)
        tested += 1


def test_pooling_takes_the_minimum_of_each_sector_centred_ahead():
    ranges = np.full(360, 8.0)
    ranges[355] = 1.0  # 5 degrees to the right of straight ahead: bin 0
    ranges[10] = 2.0  # bin 1 starts at 10 degrees
    ranges[189] = 3.0  # bin 9 covers [170, 190)
    ranges[80] = 4.0  # bin 4 covers [70, 90)
    bins = pool_min_bins(ranges, 18)
    assert bins.shape == (18,)
    assert bins[0] == 1.0 and bins[1] == 2.0 and bins[9] == 3.0 and bins[4] == 4.0
    assert np.all(np.delete(bins, [0, 1, 4, 9]) == 8.0)
    # Batched input pools the last axis.
    assert pool_min_bins(np.stack([ranges, ranges]), 18).shape == (2, 18)
    np.testing.assert_allclose(np.rad2deg(bin_center_angles(18))[:3], [0, 20, 40])


def test_pooling_rejects_indivisible_sizes():
    with pytest.raises(ValueError, match="multiple"):
        pool_min_bins(np.ones(100), 18)


def test_noise_and_dropouts():
    room = square_room()
    noisy = lidar_for(room, LidarConfig(noise_std=0.01))
    clean = lidar_for(room).scan(np.array([2.0, 2.0]), 0.0)
    rng = np.random.default_rng(0)
    err = noisy.scan(np.array([2.0, 2.0]), 0.0, rng=rng) - clean
    assert 0.008 < err.std() < 0.012 and abs(err.mean()) < 0.003
    drop = lidar_for(room, LidarConfig(dropout_prob=0.3))
    out = np.stack([drop.scan(np.array([2.0, 2.0]), 0.0, rng=rng) for _ in range(20)])
    assert 0.25 < (out == CFG.range_max).mean() < 0.35
