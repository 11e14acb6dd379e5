"""The safety filter of sac_astar_shield against hand-worked geometry."""

import numpy as np
import pytest

from sacnav.config import ConfigError, RobotConfig
from sacnav.navigation.shield import SafetyShield, ShieldConfig
from sacnav.navigation.state import NavState, ScanGeometry
from sacnav.navigation.tracking import ClusterTracker, TrackingConfig, split_clusters
from sacnav.planning import scan_to_points
from sacnav.planning.dwa import arc_rollout, trajectory_clearance
from sacnav.sim.kinematics import body_velocity

ROBOT = RobotConfig()
SCAN = ScanGeometry.uniform(360, 0.12, 8.0)


def wall_scan(distance: float) -> np.ndarray:
    """Ranges (m) of the sacnav lidar at the origin, heading +x, with a wall x = ``distance``
    across the whole field of view ahead and nothing else in range."""
    cos = np.cos(SCAN.angles)
    with np.errstate(divide="ignore"):
        ranges = np.where(cos > 1e-9, distance / cos, np.inf)
    return np.minimum(ranges, SCAN.range_max)


def state(ranges: np.ndarray) -> NavState:
    zero = np.zeros(2)
    return NavState(np.zeros(3), zero, zero, ranges, np.array([5.0, 0.0]))


def test_full_speed_at_a_wall_is_cut_to_the_nearest_safe_command():
    # Full ahead is 0.275 m/s (r w_max = 0.055 x 5): in the 1 s horizon the front face (0.133 m
    # ahead of the centre) would reach 0.408 m, through a wall 0.3 m away.
    shield = SafetyShield(ShieldConfig(), ROBOT, SCAN)
    ranges = wall_scan(0.3)
    wheels = shield.filter(state(ranges), np.array([5.0, 5.0]))
    assert shield.interventions == 1
    assert not np.allclose(wheels, [5.0, 5.0])
    # What it sends stays clear over the horizon ...
    v, omega = body_velocity(wheels[0], wheels[1], ROBOT)
    traj = arc_rollout(np.zeros(3), np.array([[v, omega]]), shield.times)
    points = np.stack([np.full(41, 0.3), np.linspace(-1.0, 1.0, 41)], 1)
    clear, _ = trajectory_clearance(traj, points, np.zeros(3), ROBOT, "rectangle", 1.0)
    assert clear[0] >= ShieldConfig().safety_margin - 1e-6
    # ... and is the admissible grid command nearest to the policy's (brute force).
    seen = scan_to_points(np.zeros(3), ranges, SCAN.angles, SCAN.range_max)
    ok = shield.admissible(np.zeros(3), shield.candidates, seen)
    nearest = shield.candidates[ok][np.argmin(((shield.candidates[ok] - [5.0, 5.0]) ** 2).sum(1))]
    np.testing.assert_allclose(wheels, nearest)
    # Straight ahead at 0.3 m a 1 s hold allows at most (0.3 - 0.133 - 0.03) m of travel.
    assert v <= (0.3 - 0.5 * ROBOT.length - 0.03) / 1.0 + 1e-9
    # A command that is not the policy's (the recovery's DWA) is filtered alike but not counted.
    np.testing.assert_array_equal(shield.filter(state(ranges), np.array([5.0, 5.0]), count=False), wheels)
    assert shield.interventions == 1


def test_commands_that_keep_clear_pass_unchanged():
    shield = SafetyShield(ShieldConfig(), ROBOT, SCAN)
    ranges = wall_scan(0.3)
    for wheels in ([-5.0, -5.0], [2.0, -2.0], [0.0, 0.0]):  # backing away, turning on the spot, standing
        np.testing.assert_array_equal(shield.filter(state(ranges), np.array(wheels)), wheels)
    # Nothing in range: full speed is fine.
    np.testing.assert_array_equal(shield.filter(state(np.full(360, SCAN.range_max)), np.array([5.0, 5.0])),
                                  [5.0, 5.0])
    assert shield.interventions == 0
    # Far enough for the whole horizon at full speed: 0.133 + 0.275 + 0.03 < 0.5.
    np.testing.assert_array_equal(shield.filter(state(wall_scan(0.5)), np.array([5.0, 5.0])), [5.0, 5.0])
    shield.filter(state(ranges), np.array([5.0, 5.0]))
    assert shield.interventions == 1
    shield.reset()
    assert shield.interventions == 0


def test_a_robot_already_too_close_may_still_back_off_and_not_go_closer():
    # 0.14 m from the wall: the front face is 7 mm off it, inside the 3 cm margin.
    shield = SafetyShield(ShieldConfig(), ROBOT, SCAN)
    ranges = wall_scan(0.14)
    np.testing.assert_array_equal(shield.filter(state(ranges), np.array([-3.0, -3.0])), [-3.0, -3.0])
    wheels = shield.filter(state(ranges), np.array([1.0, 1.0]))
    v, _ = body_velocity(wheels[0], wheels[1], ROBOT)
    assert v <= 1e-9


@pytest.mark.parametrize(("key", "value", "match"), [
    ("horizon", 0.0, r"shield.horizon"),
    ("sim_dt", 2.0, r"shield.sim_dt \(2.0\) must not exceed shield.horizon"),
    ("safety_margin", -0.1, r"shield.safety_margin"),
    ("footprint", "square", r"unknown shield.footprint 'square'"),
    ("wheel_samples", 1, r"shield.wheel_samples must be an integer >= 2, got 1"),
])
def test_bad_shield_options_name_the_key(key, value, match):
    with pytest.raises(ConfigError, match=match):
        ShieldConfig(**{key: value}).validate()


def disc_scan(centre, radius: float = 0.2) -> np.ndarray:
    """Ranges (m) of the sacnav lidar at the origin, heading +x, seeing only a disc (a person)."""
    c = np.asarray(centre, float)
    u = np.stack([np.cos(SCAN.angles), np.sin(SCAN.angles)], 1)
    along = u @ c
    miss2 = (c @ c) - along**2
    with np.errstate(invalid="ignore"):
        hit = along - np.sqrt(radius**2 - miss2)
    return np.where((miss2 <= radius**2) & (along > 0), hit, SCAN.range_max)


def test_split_clusters_breaks_at_gaps_and_closes_the_turn():
    pts = np.array([[1.0, 0.0], [1.0, 0.1], [3.0, 0.0], [3.0, 0.1], [1.0, -0.1]])
    runs = split_clusters(pts, 0.15)
    # The last point is next to the first: they are one cluster across the turn.
    assert sorted(map(sorted, (r.tolist() for r in runs))) == [[0, 1, 4], [2, 3]]
    assert split_clusters(np.zeros((0, 2)), 0.15) == []


def test_the_tracker_finds_a_walker_and_leaves_walls_and_still_things():
    tracker = ClusterTracker(TrackingConfig())
    wall = np.minimum(wall_scan(2.0), SCAN.range_max)  # a wall 2 m ahead, wider than any person

    def scene(x):
        ranges = np.minimum(wall, disc_scan([x, 0.8]))
        ranges = np.minimum(ranges, disc_scan([-1.0, -1.0], 0.03))  # a table leg, still
        return scan_to_points(np.zeros(3), ranges, SCAN.angles, SCAN.range_max)
    moving, static = tracker.update(scene(1.2), 0.0)
    assert moving == [] and static.all()  # one scan: no velocities yet
    moving, static = tracker.update(scene(1.1), 0.2)
    assert len(moving) == 1
    np.testing.assert_allclose(moving[0].velocity, [-0.5, 0.0], atol=0.05)  # the walker, 0.5 m/s towards -x
    assert (~static).sum() == len(moving[0].points)
    tracker.reset()
    assert tracker.update(scene(1.0), 0.4)[0] == []
    with pytest.raises(ConfigError, match=r"tracking\.min_speed"):
        TrackingConfig(min_speed=3.0).validate()


def test_with_prediction_the_shield_moves_out_of_a_walkers_way():
    # A person 0.9 m ahead walking at the robot at 0.8 m/s: standing still passes the plain filter
    # (nothing moves closer), but within the 1 s horizon the person would reach the chassis.
    plain = SafetyShield(ShieldConfig(), ROBOT, SCAN)
    predicting = SafetyShield(ShieldConfig(predict_moving=True), ROBOT, SCAN)
    still = zero = np.zeros(2)
    for t, x in ((0.0, 1.06), (0.2, 0.9)):
        scan = disc_scan([x, 0.0])
        s = NavState(np.zeros(3), zero, zero, scan, np.array([5.0, 0.0]), t)
        np.testing.assert_array_equal(plain.filter(s, still), still)
        sent = predicting.filter(s, still)
    assert predicting.interventions == 1 and plain.interventions == 0
    v, _ = body_velocity(sent[0], sent[1], ROBOT)
    assert v < 0  # it backs away from the walker
    with pytest.raises(ConfigError, match=r"shield\.tracking\.gap"):
        ShieldConfig(tracking=TrackingConfig(gap=0)).validate()


def test_when_nothing_keeps_clear_it_keeps_clear_the_longest():
    # A person 0.55 m ahead walking at the robot at 0.8 m/s: within the 2 s horizon no command
    # escapes, but backing away at full speed keeps the chassis clear for longer than anything else.
    shield = SafetyShield(ShieldConfig(predict_moving=True, horizon=2.0), ROBOT, SCAN)
    zero = np.zeros(2)
    for t, x in ((0.0, 0.71), (0.2, 0.55)):
        sent = shield.filter(NavState(np.zeros(3), zero, zero, disc_scan([x, 0.0]), np.array([5.0, 0.0]), t),
                             np.array([5.0, 5.0]))
    # What the filter saw at t = 0.2 s: the same two scans through a tracker of its own.
    pose, tracker = np.zeros(3), ClusterTracker(TrackingConfig())
    for t, x in ((0.0, 0.71), (0.2, 0.55)):
        points = scan_to_points(pose, disc_scan([x, 0.0]), SCAN.angles, SCAN.range_max)
        moving, static = tracker.update(points, t)
    assert len(moving) == 1 and not static.any()
    full, _ = shield.clearances(pose, shield.candidates, points[static], moving)
    assert (full < ShieldConfig().safety_margin).all()  # nothing is admissible over 2 s
    # What it sent keeps clear for as many checked poses as any command does.
    def first_contact(wheels):
        for k in range(1, len(shield.times) + 1):
            clear, start = shield.clearances(pose, wheels, points[static], moving, k)
            if clear[0] < min(ShieldConfig().safety_margin, start - 1e-9):
                return k
        return len(shield.times) + 1
    best = max(first_contact(w) for w in shield.candidates)
    assert first_contact(sent) == best
    assert shield.escapes == 1  # the first scan shows nothing moving; the second leaves no escape
    v, _ = body_velocity(sent[0], sent[1], ROBOT)
    assert v < 0
    # A policy already backing away at full speed keeps clear as long as anything: it is sent
    # unchanged, and an unchanged command is not an intervention.
    reverse = np.array([-5.0, -5.0])
    assert first_contact(reverse) == best
    shield.reset()
    for t, x in ((0.0, 0.71), (0.2, 0.55)):
        sent = shield.filter(NavState(pose, zero, zero, disc_scan([x, 0.0]), np.array([5.0, 0.0]), t), reverse)
    np.testing.assert_array_equal(sent, reverse)
    assert shield.interventions == 0 and shield.escapes == 1  # reset, then the same single escape


def test_a_lone_return_is_not_tracked_however_it_moves():
    # One end point alone (a wall seen edge-on far away), sliding 0.1 m per 0.2 s: too few points
    # to be a person; three close together moving the same way are tracked.
    tracker = ClusterTracker(TrackingConfig())
    lone = [np.array([[3.0, 0.0]]), np.array([[3.0, 0.1]])]
    for t, points in zip((0.0, 0.2), lone, strict=True):
        moving, static = tracker.update(points, t)
    assert moving == [] and static.all()
    tracker.reset()
    trio = np.array([[3.0, -0.05], [3.0, 0.0], [3.0, 0.05]])
    for t, shift in ((0.0, 0.0), (0.2, 0.1)):
        moving, static = tracker.update(trio + np.array([0.0, shift]), t)
    assert len(moving) == 1 and not static.any()
    with pytest.raises(ConfigError, match=r"tracking\.min_points"):
        TrackingConfig(min_points=0).validate()


def test_a_scan_seen_twice_gives_the_tracker_the_same_answer():
    # On the robot the lidar can be slower than the loop: a scan stamped as before is no second
    # look (dt = 0 has no velocity), so the walker found on it stays found.
    tracker = ClusterTracker(TrackingConfig())
    trio = np.array([[3.0, -0.05], [3.0, 0.0], [3.0, 0.05]])
    tracker.update(trio, 0.0)
    first = tracker.update(trio + np.array([0.0, 0.1]), 0.2)
    again = tracker.update(trio + np.array([0.0, 0.1]), 0.2)
    assert len(first[0]) == 1 and again[0] is first[0]
    np.testing.assert_allclose(again[0][0].velocity, [0.0, 0.5])


def test_confirm_waits_for_agreeing_velocities_over_consecutive_pairs():
    # A trio walking steadily at 0.5 m/s is moving from the second pair on with confirm=2; one that
    # jumps back and forth (a static edge whose visible part changes with the viewpoint) never is.
    trio = np.array([[3.0, -0.05], [3.0, 0.0], [3.0, 0.05]])
    steady, jitter = ClusterTracker(TrackingConfig(confirm=2)), ClusterTracker(TrackingConfig(confirm=2))
    found_steady, found_jitter = [], []
    for k in range(5):
        t = 0.2 * k
        found_steady.append(len(steady.update(trio + np.array([0.0, 0.1 * k]), t)[0]))
        found_jitter.append(len(jitter.update(trio + np.array([0.0, 0.06 * (k % 2)]), t)[0]))
    assert found_steady == [0, 0, 1, 1, 1]
    assert found_jitter == [0] * 5
    # confirm=1 (the default) takes one pair, as before: the jitter is reported at once.
    once = ClusterTracker(TrackingConfig())
    assert [len(once.update(trio + np.array([0.0, 0.06 * (k % 2)]), 0.2 * k)[0]) for k in range(3)] == [0, 1, 1]
    with pytest.raises(ConfigError, match=r"tracking\.confirm must be an integer >= 1"):
        TrackingConfig(confirm=0).validate()
    with pytest.raises(ConfigError, match=r"tracking\.agree"):
        TrackingConfig(agree=0.0).validate()


def test_a_longer_moving_horizon_sees_a_walker_the_furniture_horizon_does_not():
    # A person 2.3 m ahead walking at the robot at 0.8 m/s: over 2 s it comes to 0.7 m (its near
    # edge 0.5 m off, the front face 0.133 m), clear of a still robot; over 4 s it would walk
    # through it. Static points are checked over 2 s in both.
    zero = np.zeros(2)
    short = SafetyShield(ShieldConfig(predict_moving=True, horizon=2.0), ROBOT, SCAN)
    long = SafetyShield(ShieldConfig(predict_moving=True, horizon=2.0, moving_horizon=4.0), ROBOT, SCAN)
    assert long.static_steps == 20 and long.moving_steps == 40 and len(long.times) == 40
    for t, x in ((0.0, 2.46), (0.2, 2.3)):
        s = NavState(np.zeros(3), zero, zero, disc_scan([x, 0.0]), np.array([5.0, 0.0]), t)
        np.testing.assert_array_equal(short.filter(s, zero), zero)
        sent = long.filter(s, zero)
    assert short.interventions == 0 and long.interventions == 1
    v, _ = body_velocity(sent[0], sent[1], ROBOT)
    assert v < 0  # nothing but the walker: it gives way, backing off
    # A wall 0.5 m behind the robot is furniture: checked over 2 s only, so backing off at
    # 0.275 m/s for 4 s (through it) is not ruled out by the wall, only 2 s of it is.
    wall = np.stack([np.full(41, -0.5), np.linspace(-1.0, 1.0, 41)], 1)
    back = np.array([[-5.0, -5.0], [-1.0, -1.0]])
    clear, _ = long.clearances(np.zeros(3), back, wall)
    assert clear[0] < ShieldConfig().safety_margin <= clear[1]  # full speed reaches it within 2 s
    with pytest.raises(ConfigError, match=r"shield\.moving_horizon"):
        ShieldConfig(moving_horizon=0.0).validate()
    with pytest.raises(ConfigError, match=r"shield\.sim_dt \(0\.1\) must not exceed shield\.moving_horizon"):
        ShieldConfig(moving_horizon=0.05).validate()


def test_a_berth_from_walkers_is_kept_where_it_can_be_and_never_bought_with_a_contact():
    # A person walking at the robot at 0.4 m/s, its near edge 1.5 m ahead: over 2 s it comes to
    # 0.7 m, 0.57 m off the front face, clear of a still robot by the 0.03 m margin but not by a
    # 0.6 m berth, so the filter backs off. Then, 1.0 m ahead with a wall 0.3 m behind: no
    # command keeps the berth for the whole horizon, and what keeps it the longest backs into
    # the wall; the filter keeps it as long as it can without coming within the margin of either.
    zero = np.zeros(2)
    cos = np.cos(SCAN.angles)
    behind = np.minimum(np.where(cos < -1e-9, -0.3 / np.minimum(cos, -1e-9), SCAN.range_max), SCAN.range_max)
    for wall, centre in ((np.full(360, SCAN.range_max), 1.7), (behind, 1.2)):
        plain = SafetyShield(ShieldConfig(predict_moving=True, horizon=2.0), ROBOT, SCAN)
        berth = SafetyShield(ShieldConfig(predict_moving=True, horizon=2.0, moving_margin=0.6), ROBOT, SCAN)
        tracker = ClusterTracker(TrackingConfig())
        for t, x in ((0.0, centre + 0.08), (0.2, centre)):
            ranges = np.minimum(wall, disc_scan([x, 0.0]))
            s = NavState(np.zeros(3), zero, zero, ranges, np.array([5.0, 0.0]), t)
            np.testing.assert_array_equal(plain.filter(s, zero), zero)
            sent = berth.filter(s, zero)
            points = scan_to_points(np.zeros(3), ranges, SCAN.angles, SCAN.range_max)
            moving, static = tracker.update(points, t)
        assert len(moving) == 1 and berth.interventions == 1 and berth.escapes == 0
        pose, points = np.zeros(3), points[static]
        v, _ = body_velocity(sent[0], sent[1], ROBOT)
        assert v < 0
        # What it sends keeps clear without the berth, of the walker and of the wall.
        assert plain.admissible(pose, sent[None], points, moving)[0]
        if wall is behind:
            assert not berth.admissible(pose, berth.candidates, points, moving).any()
            # Keeping the berth the longest over every command, contacts included, backs into the wall.
            longest = berth._longest(pose, berth.candidates, points, moving, np.ones(len(berth.candidates), bool), True)
            assert not plain.admissible(pose, berth.candidates[longest], points, moving).any()
        else:
            assert berth.admissible(pose, sent[None], points, moving)[0]
    with pytest.raises(ConfigError, match=r"shield\.moving_margin"):
        ShieldConfig(moving_margin=-0.1).validate()
