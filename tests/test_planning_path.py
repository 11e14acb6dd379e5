"""Via-points by arc length and the polyline helpers."""

import numpy as np
import pytest

from sacnav.planning import cumulative_length, distance_to_path, point_at, project, via_points


def test_via_points_on_a_straight_path():
    path = np.array([[0.0, 0.0], [10.0, 0.0]])
    vias = via_points(path, spacing=4.0)
    np.testing.assert_allclose(vias, [[4.0, 0.0], [8.0, 0.0], [10.0, 0.0]])
    np.testing.assert_allclose(via_points(path, spacing=5.0), [[5.0, 0.0], [10.0, 0.0]])  # no duplicate goal
    np.testing.assert_allclose(via_points(path, 4.0, min_last_gap=2.5), [[4.0, 0.0], [10.0, 0.0]])
    np.testing.assert_allclose(via_points(path, spacing=20.0), [[10.0, 0.0]])


def test_via_points_follow_arc_length_round_corners():
    # An L of 3 m + 5 m through many grid-like vertices, then the goal off the last vertex.
    leg1 = np.stack([np.linspace(0, 3, 31), np.zeros(31)], 1)
    leg2 = np.stack([np.full(50, 3.0), np.linspace(0.1, 5, 50)], 1)
    goal = np.array([[3.02, 5.03]])
    path = np.concatenate([leg1, leg2, goal])
    vias = via_points(path, spacing=2.0)
    np.testing.assert_array_equal(vias[-1], goal[0])  # exactly the goal
    np.testing.assert_allclose(vias[:-1], [[2.0, 0.0], [3.0, 1.0], [3.0, 3.0], [3.0, 5.0]], atol=1e-12)
    # Each via-point is `spacing` further along the path than the previous one.
    s = [project(path, v)[0] for v in vias[:-1]]
    np.testing.assert_allclose(np.diff(s), 2.0)
    assert cumulative_length(path)[-1] - s[-1] < 2.0


def test_via_points_degenerate_and_bad_input():
    np.testing.assert_array_equal(via_points(np.array([[1.0, 2.0]])), [[1.0, 2.0]])
    np.testing.assert_array_equal(via_points(np.array([[1.0, 2.0], [1.0, 2.0]])), [[1.0, 2.0]])
    with pytest.raises(ValueError, match="spacing"):
        via_points(np.zeros((2, 2)), spacing=0.0)
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        via_points(np.zeros((0, 2)))


def test_projection_and_distance():
    path = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    s, d, k = project(path, (2.5, 1.0))
    assert (s, d, k) == (pytest.approx(3.0), pytest.approx(0.5), 1)
    np.testing.assert_allclose(point_at(path, [0.5, 3.0, 9.0]), [[0.5, 0.0], [2.0, 1.0], [2.0, 2.0]])
    np.testing.assert_allclose(distance_to_path(path, [[1.0, -1.0], [3.0, 3.0], [1.0, 0.0]]),
                               [1.0, np.sqrt(2), 0.0])
