"""The via-point navigator: replanning rules and the cheap blocked-path check."""

import math

import numpy as np
import pytest

from sacnav.config import ConfigError, RobotConfig
from sacnav.navigation.navigator import NavigatorConfig, ViaPointNavigator
from sacnav.navigation.state import ScanGeometry
from sacnav.planning import Costmap, GridConfig, OccupancyGrid

ROBOT = RobotConfig()
SCAN = ScanGeometry.uniform(360, 0.15, 8.0)


def free_scan() -> np.ndarray:
    return np.full(360, SCAN.range_max)


def navigator(**kw) -> ViaPointNavigator:
    return ViaPointNavigator(NavigatorConfig(map_size=(16.0, 16.0), **kw), ROBOT, SCAN)


def test_via_points_advance_to_the_goal_as_each_is_reached():
    nav = navigator(via_spacing=2.0)
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([7.0, 0.0])
    target = nav.reset(start, goal, free_scan())
    # In open space the first via-point is 2 m along a straight path.
    assert np.hypot(*target) == pytest.approx(2.0, abs=0.1)
    targets = [target.copy()]
    for _ in range(10):
        # Teleport the robot onto its target: each arrival replans and hands out the next one.
        pose = np.array([*nav.target, 0.0])
        targets.append(nav.update(pose, free_scan()).copy())
        if np.allclose(nav.target, goal):
            break
    np.testing.assert_allclose(targets[-1], goal)
    gaps = np.hypot(*np.diff(np.array(targets), axis=0).T)
    assert np.all(gaps <= 2.0 + 0.1)
    assert [e.reason for e in nav.events][:2] == ["start", "reached"]


def test_a_wall_seen_on_the_path_triggers_a_replan_around_it():
    nav = navigator(check_every=1)
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([6.0, 0.0])
    nav.reset(start, goal, free_scan())
    assert np.abs(nav.path[:, 1]).max() < 0.1  # straight through unknown space
    # A 2 m wall across the path at x = 3 appears in the scan.
    ranges = free_scan()
    angles = SCAN.angles
    ahead = np.abs(np.arctan2(np.sin(angles), np.cos(angles))) < np.arctan2(1.0, 3.0)
    ranges[ahead] = 3.0 / np.cos(angles[ahead])
    # The first free scan left those cells a little free; two hits make them occupied.
    nav.update(start, ranges)
    nav.update(start, ranges)
    assert nav.events[-1].reason == "blocked" and nav.events[-1].found
    # The new path goes round the end of the wall.
    assert np.abs(nav.path[:, 1]).max() > 1.0


def test_blocked_check_agrees_with_the_costmap():
    rng = np.random.default_rng(4)
    nav = navigator()
    nav.reset(np.array([0.0, 0.0, 0.0]), np.array([5.0, 5.0]), free_scan())
    config = nav.grid.config
    for _ in range(20):
        occupied = rng.random(nav.grid.shape) < 0.002
        nav.grid = OccupancyGrid.from_occupied(occupied, config)
        nav.path = np.cumsum(rng.normal(0.0, 0.3, (30, 2)), axis=0)
        pose = np.array([*nav.path[0], 0.0])
        costmap = Costmap.from_grid(nav.grid, nav.costmap_config)
        ahead = nav.path[np.hypot(*(nav.path - pose[:2]).T) > nav.costmap_config.inscribed]
        cells = costmap.world_to_cell(ahead)
        cells = cells[costmap.in_bounds(cells)]
        assert nav._blocked(pose) == bool(costmap.lethal[cells[:, 0], cells[:, 1]].any())


def test_no_path_is_counted_not_raised():
    nav = navigator()
    # The goal is walled in on the map: planning fails, the robot keeps heading for the goal.
    occupied = np.zeros(OccupancyGrid(GridConfig(size=(16.0, 16.0), origin=(-8.0, -8.0))).shape, bool)
    occupied[150:170, 150:170] = True
    occupied[155:165, 155:165] = False
    nav.reset(np.array([0.0, 0.0, 0.0]), np.array([-0.0, 0.0]), free_scan())
    nav.grid = OccupancyGrid.from_occupied(occupied, nav.grid.config)
    goal_cell = nav.grid.cell_to_world(np.array([160, 160]))
    nav.goal = goal_cell
    nav._replan(np.array([0.0, 0.0, 0.0]), "blocked", 1.0)
    assert nav.plan_failures == 1 and not nav.events[-1].found


def test_bad_navigator_config_is_named():
    with pytest.raises(ConfigError, match=r"navigator\.via_spacing"):
        NavigatorConfig(via_spacing=0).validate()
    with pytest.raises(ConfigError, match=r"navigator\.map_size"):
        NavigatorConfig(map_size=(10.0, -1.0)).validate()


def _walled_in_goal(nav: ViaPointNavigator) -> None:
    """Replace the map with one where a closed ring of wall surrounds the goal (A* fails)."""
    grid = nav.grid
    ring = np.zeros(grid.shape, bool)
    c = grid.world_to_cell(nav.goal[None])[0]
    ring[c[0] - 12 : c[0] + 13, c[1] - 12 : c[1] + 13] = True
    ring[c[0] - 8 : c[0] + 9, c[1] - 8 : c[1] + 9] = False
    nav.grid = OccupancyGrid.from_occupied(ring, grid.config)


def test_failed_plan_at_a_via_point_backs_off_and_moves_on():
    """A* fails from the moment the first via-point is reached, and the robot stays there for
    200 steps: the navigator hands out the next via-point of the old path at once, and retries
    with waits that double up to retry_max_steps instead of running A* on every step."""
    nav = navigator(via_spacing=2.0, check_every=1, retry_min_steps=1, retry_max_steps=16)
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([7.0, 0.0])
    nav.reset(start, goal, free_scan())
    old_vias = nav.vias.copy()
    _walled_in_goal(nav)
    pose = np.array([*nav.target, 0.0])
    # Scans that see nothing new keep the ring (free readings only clear cells along the rays,
    # and nothing lies between the robot and the ring but free space).
    ranges = np.full(360, 0.5)
    targets = []
    for k in range(1, 201):
        targets.append(nav.update(pose, ranges, t=float(k)).copy())
    np.testing.assert_allclose(targets[0], old_vias[1])  # passed on at the first failure
    assert nav.plan_failures == len(nav.events) - 1 and nav.plan_retries == nav.plan_failures - 1
    steps = np.array([e.time for e in nav.events[1:]])
    waits = np.diff(steps)
    assert np.all(waits >= 1) and np.all(np.diff(waits) >= 0) and waits.max() == 16
    # 1, 2, 4, 8, then every 16 steps: about 16 calls in 200 steps, not 200.
    assert len(steps) <= 5 + 200 // 16


def test_back_off_ends_with_a_found_path():
    nav = navigator(via_spacing=1.0, check_every=1)
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([7.0, 0.0])
    nav.reset(start, goal, free_scan())
    free_grid = nav.grid
    _walled_in_goal(nav)
    pose = np.array([*nav.target, 0.0])
    for k in range(1, 6):
        nav.update(pose, np.full(360, 0.5), t=float(k))
    assert nav.plan_failures >= 2
    nav.grid = free_grid  # the ring turns out to have been a ghost
    # Walking on along the old path: the next via-point reached after the back-off runs A*.
    for k in range(6, 80):
        nav.update(np.array([*nav.target, 0.0]), free_scan(), t=float(k))
        if nav.events[-1].found:
            break
    assert nav.events[-1].found and nav.events[-1].reason == "reached" and nav._wait == 0
    retries = nav.plan_retries
    nav.update(np.array([*nav.target, 0.0]), free_scan(), t=100.0)  # a normal replan, not a retry
    assert nav.events[-1].found and nav.plan_retries == retries


def test_bad_back_off_config_is_named():
    with pytest.raises(ConfigError, match=r"navigator\.retry_min_steps"):
        NavigatorConfig(retry_min_steps=0).validate()
    with pytest.raises(ConfigError, match=r"navigator\.retry_max_steps"):
        NavigatorConfig(retry_min_steps=4, retry_max_steps=2).validate()


# ---------------------------------------------------------------------- carrot following
def test_carrot_slides_along_the_path_a_lookahead_ahead():
    nav = navigator(lookahead=1.0, via_spacing=3.0)
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([7.0, 0.0])
    target = nav.reset(start, goal, free_scan())
    # Open space: a straight path, the carrot 1 m along it from the robot.
    assert target == pytest.approx([1.0, 0.0], abs=0.06)
    events = len(nav.events)
    for x in (0.3, 0.9, 1.7):
        # Beside the path (0.2 m off it): the carrot is 1 m beyond the robot's nearest path point.
        target = nav.update(np.array([x, 0.2, 0.0]), free_scan())
        assert target == pytest.approx([x + 1.0, 0.0], abs=0.06)
    assert len(nav.events) == events  # no replan before 3 m of progress
    nav.update(np.array([3.1, 0.0, 0.0]), free_scan())
    assert nav.events[-1].reason == "reached" and nav.events[-1].found
    assert nav.target == pytest.approx([4.1, 0.0], abs=0.06)
    # Within a lookahead of the end the target is the goal itself.
    assert nav.update(np.array([6.2, 0.0, 0.0]), free_scan()) == pytest.approx(goal)


def test_carrot_never_moves_back_when_the_robot_reverses():
    nav = navigator(lookahead=0.5)
    nav.reset(np.array([0.0, 0.0, 0.0]), np.array([6.0, 0.0]), free_scan())
    for x in (0.5, 1.0, 1.5):
        nav.update(np.array([x, 0.0, 0.0]), free_scan())
    ahead = nav.update(np.array([2.0, 0.0, 0.0]), free_scan()).copy()
    assert ahead == pytest.approx([2.5, 0.0], abs=0.06)
    back = nav.update(np.array([1.7, 0.0, 0.0]), free_scan())  # 0.3 m back: still on the path
    np.testing.assert_allclose(back, ahead)


def test_carrot_replans_when_the_robot_leaves_the_path():
    nav = navigator(lookahead=0.5, reach_radius=0.5)
    nav.reset(np.array([0.0, 0.0, 0.0]), np.array([6.0, 0.0]), free_scan())
    nav.update(np.array([1.0, 0.4, 0.0]), free_scan())
    assert nav.events[-1].reason == "start"  # 0.4 m off: still on it
    nav.update(np.array([1.0, 0.8, 0.0]), free_scan())
    assert nav.events[-1].reason == "off_path"
    # The new path starts at the robot: the carrot is half a metre from it again.
    assert np.hypot(*(nav.target - [1.0, 0.8])) == pytest.approx(0.5, abs=0.06)


def test_negative_lookahead_is_refused():
    with pytest.raises(ConfigError, match=r"navigator.lookahead must be >= 0, got -1.0"):
        NavigatorConfig(lookahead=-1.0).validate()


def test_failure_analysis_counts_backward_steps_against_the_heading():
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from failure_analysis import backwards_share

    heading = 0.5
    ahead = np.array([np.cos(heading), np.sin(heading)])
    # 3 steps forward, 1 back, 2 turning on the spot (not counted).
    xy = np.cumsum([[0, 0], *(0.05 * ahead,) * 3, -0.05 * ahead, [0, 0], [0, 0]], axis=0)
    trajectory = np.column_stack([xy, np.full(len(xy), heading)])
    assert backwards_share(trajectory) == pytest.approx(0.25)
    # The same path with the robot turned round is driven backwards three times in four.
    trajectory[:, 2] += np.pi
    assert backwards_share(trajectory) == pytest.approx(0.75)
    assert np.isnan(backwards_share(np.zeros((3, 3))))


def _wall_scan(x: float, y_low: float, y_high: float) -> np.ndarray:
    """Ranges from the origin (heading 0) to a thin wall along x = ``x`` between y_low and y_high."""
    angles = np.arctan2(np.sin(SCAN.angles), np.cos(SCAN.angles))
    ranges = free_scan()
    ahead = (angles > np.arctan2(y_low, x)) & (angles < np.arctan2(y_high, x))
    ranges[ahead] = x / np.cos(angles[ahead])
    return ranges


def test_bounds_keep_the_plan_inside_the_known_workspace():
    """A wall at x = 1 from y = -0.5 to 3 stands between start and goal: unbounded, A* takes the
    short way round its lower end, through unknown space; with the workspace's lower edge at
    y = -0.6 that gap (0.1 m) is shut and the path goes round the top, clear of the edge."""
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([2.0, 0.0])
    scan = _wall_scan(1.0, -0.5, 3.0)
    free = navigator()
    free.reset(start, goal, scan)
    free.update(start, scan)
    assert free.path[:, 1].min() < -0.5
    bounded = navigator(bounds=(-1.0, -0.6, 3.0, 4.0))
    bounded.reset(start, goal, scan)
    bounded.update(start, scan)
    assert bounded.events[-1].found and bounded.path[:, 1].max() > 3.0
    inscribed = bounded.costmap_config.inscribed
    assert bounded.path[:, 1].min() >= -0.6 + inscribed - bounded.config.resolution
    assert np.all(bounded.path[:, 0] <= 3.0 - inscribed + bounded.config.resolution)


def test_bounds_must_hold_start_and_goal():
    nav = navigator(bounds=(0.0, 0.0, 12.0, 6.0))
    with pytest.raises(ConfigError, match=r"navigator\.bounds .* must contain the goal, got \[13\.0, 1\.0\]"):
        nav.reset(np.array([1.0, 1.0, 0.0]), np.array([13.0, 1.0]), free_scan())
    with pytest.raises(ConfigError, match=r"navigator\.bounds .* must contain the start"):
        nav.reset(np.array([-1.0, 1.0, 0.0]), np.array([3.0, 1.0]), free_scan())


@pytest.mark.parametrize("bounds", [(0.0, 0.0, 12.0), (0.0, 0.0, -1.0, 6.0), (0.0, 0.0, 12.0, float("nan"))])
def test_bad_bounds_are_named(bounds):
    with pytest.raises(ConfigError, match=r"navigator\.bounds must be \[x_min, y_min, x_max, y_max\]"):
        NavigatorConfig(bounds=bounds).validate()


def _gap_scan(half_gap: float) -> np.ndarray:
    """Ranges from the origin to a wall along x = 1 with a door of half-width ``half_gap`` at y = 0."""
    angles = np.arctan2(np.sin(SCAN.angles), np.cos(SCAN.angles))
    ranges = free_scan()
    lo, hi = np.arctan2(half_gap, 1.0), np.arctan2(4.0, 1.0)
    wall = (np.abs(angles) > lo) & (np.abs(angles) < hi)
    ranges[wall] = 1.0 / np.cos(angles[wall])
    return ranges


def test_a_relaxed_margin_plans_through_a_gap_the_margin_shuts():
    """A door 0.5 m wide in a wall the robot cannot go round (it meets the bounds): the robot's
    disc (0.35 m across) fits with room to spare, its disc plus a 0.1 m margin on each side does
    not; with relaxed_margin=0 A* tries again and finds the way through the door."""
    start, goal = np.array([0.0, 0.0, 0.0]), np.array([2.0, 0.0])
    scan = _gap_scan(0.25)
    navs = {}
    for relaxed in (None, 0.0):
        nav = navigator(bounds=(-1.0, -4.0, 3.0, 4.0), margin=0.1, relaxed_margin=relaxed)
        nav.reset(start, goal, scan)
        nav.update(start, scan)  # the second hit makes the wall's cells occupied
        nav._replan(start, "blocked", 1.0)
        navs[relaxed] = nav
    strict, relaxed_nav = navs[None], navs[0.0]
    assert (strict.events[-1].found, strict.relaxed_plans) == (False, 0)
    assert relaxed_nav.events[-1].found and relaxed_nav.relaxed_plans >= 1
    path = relaxed_nav.path
    assert np.abs(path[np.abs(path[:, 0] - 1.0) < 0.05, 1]).max() < 0.1  # through the door


def test_relaxed_margin_must_be_below_the_margin():
    with pytest.raises(ConfigError, match=r"navigator\.relaxed_margin must be >= 0 and below navigator\.margin"):
        NavigatorConfig(relaxed_margin=0.05).validate()
    with pytest.raises(ConfigError, match=r"navigator\.relaxed_margin"):
        NavigatorConfig(relaxed_margin=-0.01).validate()


@pytest.mark.parametrize(("miss", "kept"), [(0.4, False), (0.45, True)])
def test_one_ray_crossing_a_cell_one_ray_hit_clears_it_only_at_the_default_miss_probability(miss, kept):
    """Log-odds: a hit adds logit(0.7) = 0.85, a crossing logit(p_miss); occupied above p = 0.65
    (log-odds 0.62). logit(0.4) = -0.41 leaves 0.44 (p 0.61, cleared); logit(0.45) = -0.20 leaves
    0.65 (p 0.657, still occupied). The navigator's grid takes both probabilities from its config."""
    nav = navigator(miss_probability=miss, hit_probability=0.7)
    start = np.array([0.0, 0.0, 0.0])
    nav.reset(start, np.array([6.0, 0.0]), free_scan())
    grid = nav.grid
    assert (grid.config.p_hit, grid.config.p_miss) == (0.7, miss)
    i, j = grid.world_to_cell([2.025, 0.025])
    grid.logodds[:] = 0.0
    grid.update([0.0, 0.025, 0.0], np.array([2.0]), np.array([0.0]), range_max=8.0)  # hit in (i, j)
    assert grid.occupied()[i, j]
    grid.update([0.0, 0.025, 0.0], np.array([3.0]), np.array([0.0]), range_max=8.0)  # crosses it
    assert grid.logodds[i, j] == pytest.approx(math.log(0.7 / 0.3) + math.log(miss / (1 - miss)))
    assert bool(grid.occupied()[i, j]) is kept


@pytest.mark.parametrize(("key", "value"), [("hit_probability", 0.5), ("hit_probability", 1.0),
                                            ("miss_probability", 0.5), ("miss_probability", 0.0),
                                            ("miss_probability", "0.4")])
def test_bad_sensor_model_probabilities_are_named(key, value):
    with pytest.raises(ConfigError, match=rf"navigator\.{key} must be a probability in"):
        NavigatorConfig(**{key: value}).validate()
