"""Layouts, the distance field and the pedestrians."""

import numpy as np
import pytest

from sacnav.config import ConfigError, EnvConfig, PedestrianConfig, TaskConfig, WorldConfig
from sacnav.sim.distance_field import DistanceField
from sacnav.sim.geometry import Shapes, rasterize
from sacnav.sim.layouts import WorldGenerator
from sacnav.sim.pedestrians import make_crowd


def layouts(world, n, **kwargs):
    gen = WorldGenerator(EnvConfig(world=world, **kwargs).validate())
    rng = np.random.default_rng(0)
    return gen, [gen.sample(rng) for _ in range(n)]


@pytest.mark.parametrize("world", ["empty", "two_rooms", "restaurant"])
def test_start_and_goal_are_free_apart_and_reachable(world):
    gen, samples = layouts(world, 15)
    r = EnvConfig().robot.circumscribed_radius
    for layout in samples:
        pts = np.array([layout.start[:2], layout.goal])
        assert (layout.static_solids.signed_distance(pts) > r).all()
        if layout.footprints.n_boxes:
            assert (layout.footprints.signed_distance(pts) > r).all()  # never under a table
        assert np.linalg.norm(pts[0] - pts[1]) >= 1.0
        assert gen.reachable(layout)


def test_two_rooms_has_a_door_and_varied_obstacles():
    gen, samples = layouts("two_rooms", 10)
    sx, sy = gen.size
    # The dividing wall leaves exactly one gap of door_width at mid-height.
    ys = np.linspace(0.01, sy - 0.01, 600)
    wall_hit = gen.walls.signed_distance(np.stack([np.full_like(ys, sx / 2), ys], 1)) < 0
    gap = ys[~wall_hit]
    assert gap.min() == pytest.approx(sy / 2 - 0.4, abs=0.02) and gap.max() == pytest.approx(sy / 2 + 0.4, abs=0.02)
    counts = [layout.footprints.n_boxes + layout.footprints.n_circles for layout in samples]
    assert max(counts) == 10
    legs = [layout.solids.n_circles - layout.footprints.n_circles for layout in samples]
    assert max(legs) >= 4  # thin table or chair legs appear


def _door_width(layout) -> float:
    """The gap (m) the dividing wall of a two_rooms layout leaves, measured along x = sx / 2."""
    sx, sy = layout.size
    ys = np.linspace(0.0005, sy - 0.0005, 6000)
    gap = ys[layout.walls.signed_distance(np.stack([np.full_like(ys, sx / 2), ys], 1)) > 0]
    assert np.ptp(np.diff(gap)) < 1e-6, "one door"
    return float(gap.max() - gap.min())


def test_door_width_range_draws_a_door_per_layout_and_keeps_it_passable():
    gen, samples = layouts("two_rooms", 40, map=WorldConfig(door_width_range=(0.4, 0.8)))
    widths = np.array([_door_width(layout) for layout in samples])
    assert ((widths > 0.4 - 0.002) & (widths < 0.8 + 0.002)).all()
    assert np.ptp(widths) > 0.2 and (widths < 0.5).any()  # drawn, narrow ones included
    fixed = type(samples[0])(gen.size, gen.walls, Shapes.empty(), Shapes.empty())
    assert _door_width(fixed) == pytest.approx(0.8, abs=0.002)
    r = EnvConfig().robot.circumscribed_radius
    for layout in samples:
        pts = np.array([layout.start[:2], layout.goal])
        assert (layout.static_solids.signed_distance(pts) > r).all()
        assert gen.reachable(layout, 0.05)


def test_a_drawn_door_takes_its_own_draw_from_the_random_stream():
    """A range of one width gives that door but other layouts than the fixed door: the width is
    a draw of its own, made only with the option (that fixed-door layouts are what they were
    before the option is pinned by the golden env trajectories, tests/test_golden.py)."""
    _, fixed = layouts("two_rooms", 5)
    _, drawn = layouts("two_rooms", 5, map=WorldConfig(door_width_range=(0.8, 0.8)))
    assert all(_door_width(c) == pytest.approx(0.8, abs=0.002) for c in drawn)
    assert any(not np.array_equal(a.start, c.start) for a, c in zip(fixed, drawn, strict=True))


@pytest.mark.parametrize("bad", [(0.0, 0.5), (0.6, 0.5), (0.4, 7.0)])
def test_bad_door_width_range_names_the_key(bad):
    with pytest.raises(ConfigError, match=r"map\.door_width_range"):
        EnvConfig(world="two_rooms", map=WorldConfig(door_width_range=bad)).validate()


def test_tight_fraction_draws_layouts_whose_only_way_the_planners_margin_shuts():
    """With map.tight_fraction=1 every two_rooms layout is tight: open to the robot's disc and shut
    to the disc plus 5 cm, by the generator's grid and (nearly always) by the planner's A* on the
    true map; ordinary layouts rarely are. The option takes its own draw from the random stream."""
    from sacnav.navigation.scenarios import true_map_plan

    gen, tight = layouts("two_rooms", 4, map=WorldConfig(tight_fraction=1.0))
    r = EnvConfig().robot.circumscribed_radius
    assert all(gen.is_tight(layout) for layout in tight)
    assert all(true_map_plan(layout, r).found for layout in tight)
    assert sum(not true_map_plan(layout, r + 0.05).found for layout in tight) >= 3
    plain_gen, plain = layouts("two_rooms", 40)
    assert sum(plain_gen.is_tight(layout) for layout in plain) <= 2
    # tight_fraction=0 is the plain stream; a fraction of 0 < p draws its coin first.
    _, never = layouts("two_rooms", 5, map=WorldConfig(tight_fraction=1e-9))
    assert any(not np.array_equal(a.start, c.start) for a, c in zip(plain[:5], never, strict=True))


@pytest.mark.parametrize(("key", "bad", "world"), [("tight_fraction", 1.5, "two_rooms"),
                                                   ("tight_fraction", 0.2, "restaurant"),
                                                   ("tight_margin", 0.0, "two_rooms"),
                                                   ("tight_max_draws", 0, "two_rooms")])
def test_bad_tight_options_name_the_key(key, bad, world):
    with pytest.raises(ConfigError, match=rf"map\.{key}"):
        EnvConfig(world=world, map=WorldConfig(**{key: bad})).validate()


def test_goal_distance_range_is_respected():
    _, samples = layouts("restaurant", 10, task=TaskConfig(goal_distance=(5.0, 6.0)))
    for layout in samples:
        assert 5.0 <= np.linalg.norm(layout.start[:2] - layout.goal) <= 6.0


def test_unreachable_requests_fail_clearly():
    gen = WorldGenerator(EnvConfig(world="empty", task=TaskConfig(goal_distance=(50.0, 60.0))).validate())
    with pytest.raises(RuntimeError, match="goal_distance"):
        gen.sample(np.random.default_rng(0))


def test_rasterize_and_distance_field_bound_the_exact_distance():
    rng = np.random.default_rng(1)
    shapes = Shapes.concat([
        Shapes.boxes(rng.uniform(1, 5, (6, 2)), rng.uniform(0.1, 0.5, (6, 2)), rng.uniform(0, 3, 6)),
        Shapes.circles(rng.uniform(1, 5, (6, 2)), rng.uniform(0.05, 0.4, 6)),
    ])
    for inflation in (0.0, 0.2):
        grid = rasterize(shapes, (6.0, 6.0), 0.05, inflation)
        xs = (np.arange(120) + 0.5) * 0.05
        gx, gy = np.meshgrid(xs, xs)
        exact = (shapes.signed_distance(np.stack([gx.ravel(), gy.ravel()], 1)) < inflation).reshape(120, 120)
        np.testing.assert_array_equal(grid, exact)
    # Shapes thinner than a cell still mark the cell they stand in.
    legs = rasterize(Shapes.circles([(1.01, 1.01), (2.52, 3.03)], 0.01), (6.0, 6.0), 0.1)
    assert legs.sum() == 2 and legs[10, 10] and legs[30, 25]
    field = DistanceField(shapes, (6.0, 6.0), 0.05)
    pts = rng.uniform(0, 6, (4000, 2))
    # The field counts the map's edge as an obstacle too.
    exact = np.minimum(shapes.signed_distance(pts), np.minimum(pts, 6.0 - pts).min(1))
    assert (field.lower_bound(pts) <= exact + 1e-9).all()
    assert np.abs(field.distance(pts) - exact)[exact > 0].max() < 0.08
    # Gradients point away from the nearest shape.
    inner = (exact > 0.2) & (shapes.signed_distance(pts) < np.minimum(pts, 6.0 - pts).min(1))
    _, g_exact = shapes.distance_and_gradient(pts[inner], per_shape=False)
    assert (np.einsum("ij,ij->i", field.gradient(pts[inner]), g_exact) > 0.9).mean() > 0.95


@pytest.mark.parametrize("model", ["random_walk", "social_force"])
def test_pedestrians_stay_in_the_map_out_of_furniture_and_apart(model):
    _, (layout,) = layouts("restaurant", 1)
    obstacles = layout.pedestrian_obstacles
    cfg = PedestrianConfig(model=model)
    crowd = make_crowd(cfg, 8, DistanceField(obstacles, layout.size), layout.size, 0.18)
    rng = np.random.default_rng(2)
    crowd.reset(rng, np.array([layout.start[:2], layout.goal]))
    start = crowd.position.copy()
    robot = layout.start[:2]
    for _ in range(600):  # 60 s at 10 Hz
        crowd.update(rng, 0.1, robot)
        p = crowd.position
        assert (obstacles.signed_distance(p) >= cfg.radius - 1e-9).all()
        assert ((p > 0) & (p < layout.size)).all()
        gaps = np.linalg.norm(p[:, None] - p[None], axis=-1) + np.eye(len(p)) * 9
        assert gaps.min() >= 2 * cfg.radius - 1e-9
        assert (np.linalg.norm(crowd.velocity, axis=1) <= 1.3 * cfg.speed_range[1] + 1e-9).all()
    assert np.linalg.norm(crowd.position - start, axis=1).mean() > 1.0  # they do walk


def test_social_force_people_walk_to_their_goals_and_avoid_the_robot():
    _, (layout,) = layouts("empty", 1)
    cfg = PedestrianConfig(model="social_force", speed_range=(0.8, 0.8))
    field = DistanceField(layout.pedestrian_obstacles, layout.size)
    crowd = make_crowd(cfg, 1, field, layout.size, 0.18)
    rng = np.random.default_rng(0)
    crowd.reset(rng, np.zeros((0, 2)))
    crowd.position = np.array([[1.0, 4.0]])
    crowd.goal = np.array([[7.0, 4.0]])
    robot = np.array([4.0, 4.3])  # nearly in the way
    closest, furthest = np.inf, 0.0
    for _ in range(120):
        crowd.update(rng, 0.1, robot)
        closest = min(closest, float(np.linalg.norm(crowd.position[0] - robot)))
        furthest = max(furthest, float(crowd.position[0, 0]))
    assert furthest > 6.5  # within 0.5 m of the goal, where a new goal is drawn
    assert closest > 0.2 + 0.18 + 0.2  # passed the robot with room to spare
