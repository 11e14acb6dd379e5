"""A* on the costmap: optimal against Dijkstra, inflation, the start near a wall, goals in obstacles,
no path; the costmap's values against a brute-force evaluation of Nav2's formula."""

import itertools
import math

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from sacnav.config import ConfigError
from sacnav.planning import (
    INSCRIBED,
    LETHAL,
    Costmap,
    CostmapConfig,
    GridConfig,
    OccupancyGrid,
    PlannerConfig,
    astar,
    path_length,
    plan_path,
    simplify_path,
)
from sacnav.planning.planner import TIE_EPS, segment_clear

RES = 0.1
CM = CostmapConfig(robot_radius=0.15, margin=0.05, inflation_radius=0.6, cost_scaling=4.0)


def random_occupied(rng, shape=(30, 40), n_boxes=14):
    occ = np.zeros(shape, bool)
    for _ in range(n_boxes):
        i, j = rng.integers(0, shape[0]), rng.integers(0, shape[1])
        h, w = rng.integers(1, 6, 2)
        occ[i : i + h, j : j + w] = True
    return occ


def costmap_of(occ, config=CM, res=RES):
    grid = OccupancyGrid.from_occupied(occ, GridConfig(resolution=res, size=(occ.shape[1] * res, occ.shape[0] * res)))
    return Costmap.from_grid(grid, config)


def reference_graph(cost, clearance, res, weight):
    """The planner's graph, written out edge by edge as the docstring of sacnav.planning.planner states it."""
    ny, nx = cost.shape
    rows, cols, vals = [], [], []
    for ai in range(ny):
        for aj in range(nx):
            inside = cost[ai, aj] >= INSCRIBED
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di == dj == 0:
                        continue
                    bi, bj = ai + di, aj + dj
                    if not (0 <= bi < ny and 0 <= bj < nx) or cost[bi, bj] == LETHAL:
                        continue
                    if cost[bi, bj] >= INSCRIBED and not (inside and clearance[bi, bj] >= clearance[ai, aj]):
                        continue
                    if di and dj:
                        sides = (cost[ai, bj], cost[bi, aj])
                        if inside and LETHAL in sides:
                            continue
                        if not inside and max(sides) >= INSCRIBED:
                            continue
                    step = res * (math.sqrt(2) if di and dj else 1.0)
                    rows.append(ai * nx + aj)
                    cols.append(bi * nx + bj)
                    vals.append(step * (1.0 + weight * cost[bi, bj] / 252.0))
    return csr_matrix((vals, (rows, cols)), shape=(ny * nx, ny * nx))


def path_cost(cells, cost, res, weight):
    total = 0.0
    for (ai, aj), (bi, bj) in itertools.pairwise(cells):
        assert max(abs(bi - ai), abs(bj - aj)) == 1, "path cells must be 8-neighbours"
        step = res * (math.sqrt(2) if ai != bi and aj != bj else 1.0)
        total += step * (1.0 + weight * cost[bi, bj] / 252.0)
    return total


@pytest.mark.parametrize("weight", [0.0, 2.0])
@pytest.mark.parametrize("seed", range(4))
def test_astar_cost_is_optimal_against_dijkstra(seed, weight):
    rng = np.random.default_rng(seed)
    cm = costmap_of(random_occupied(rng))
    free = np.argwhere(cm.cost < INSCRIBED)
    graph = reference_graph(cm.cost, cm.clearance, RES, weight)
    checked = 0
    for _ in range(6):
        s, g = free[rng.integers(len(free))], free[rng.integers(len(free))]
        ref = dijkstra(graph, directed=True, indices=s[0] * cm.shape[1] + s[1])[g[0] * cm.shape[1] + g[1]]
        res = astar(cm, s, g, cost_weight=weight)
        assert res.found == np.isfinite(ref)
        if res.found:
            checked += 1
            assert ref * (1 - 1e-12) <= res.cost <= ref * (1 + 10 * TIE_EPS)
            assert res.cost == pytest.approx(path_cost(res.cells, cm.cost, RES, weight), rel=1e-12)
            assert tuple(res.cells[0]) == tuple(s) and tuple(res.cells[-1]) == tuple(g)
        else:
            assert res.reason == "no_path" and res.path.shape == (0, 2) and res.cost == math.inf
    assert checked >= 3


def test_astar_from_inside_the_inflated_zone_matches_dijkstra():
    rng = np.random.default_rng(7)
    cm = costmap_of(random_occupied(rng))
    inflated = np.argwhere(cm.cost == INSCRIBED)
    free = np.argwhere(cm.cost < INSCRIBED)
    graph = reference_graph(cm.cost, cm.clearance, RES, 2.0)
    found = 0
    for _ in range(8):
        s, g = inflated[rng.integers(len(inflated))], free[rng.integers(len(free))]
        ref = dijkstra(graph, directed=True, indices=s[0] * cm.shape[1] + s[1])[g[0] * cm.shape[1] + g[1]]
        res = astar(cm, s, g, cost_weight=2.0)
        assert res.found == np.isfinite(ref)
        if res.found:
            found += 1
            assert ref * (1 - 1e-12) <= res.cost <= ref * (1 + 10 * TIE_EPS)
    assert found >= 4


def brute_clearance(occ, res):
    """Distance from every cell centre to the nearest occupied cell centre, minus half a cell."""
    occ_ij = np.argwhere(occ)
    ii, jj = np.indices(occ.shape)
    d = np.hypot(ii[..., None] - occ_ij[:, 0], jj[..., None] - occ_ij[:, 1]).min(-1) * res - 0.5 * res
    return np.where(occ, 0.0, np.maximum(d, 0.0))


def test_costmap_values_follow_the_inflation_formula():
    occ = np.zeros((25, 25), bool)
    occ[12, 12] = True
    occ[3, 3:8] = True
    cm = costmap_of(occ)
    clear = brute_clearance(occ, RES)
    np.testing.assert_allclose(cm.clearance, clear, atol=1e-12)
    r_in = CM.robot_radius + CM.margin
    expected = np.where(clear <= CM.inflation_radius,
                        np.floor(252 * np.exp(-CM.cost_scaling * (clear - r_in))).clip(0, 252), 0)
    expected[clear < r_in] = INSCRIBED
    expected[occ] = LETHAL
    np.testing.assert_array_equal(cm.cost, expected.astype(np.uint8))
    # A cell two cells straight away: clearance 0.15 m < 0.2 m inscribed; three cells: graded.
    assert cm.cost[12, 14] == INSCRIBED
    assert cm.cost[12, 15] == math.floor(252 * math.exp(-4.0 * (0.25 - 0.2)))


def test_costmap_without_graded_cost_and_unknown_as_lethal():
    occ = np.zeros((20, 20), bool)
    occ[10, 10] = True
    known = np.ones((20, 20), bool)
    known[:, :3] = False
    grid = OccupancyGrid.from_occupied(occ, GridConfig(resolution=RES, size=(2.0, 2.0)), known=known)
    flat = Costmap.from_grid(grid, CostmapConfig(robot_radius=0.15, margin=0.05, inflation_radius=0.0))
    assert set(np.unique(flat.cost)) == {0, INSCRIBED, LETHAL}
    assert (flat.cost[:, :3] == 0).all()  # unknown is free by default
    strict = Costmap.from_grid(grid, CostmapConfig(robot_radius=0.15, margin=0.05, unknown_is_free=False))
    assert (strict.cost[:, :3] == LETHAL).all() and (strict.cost[:, 3:5] == INSCRIBED).all()


@pytest.mark.parametrize("seed", range(3))
def test_path_keeps_the_inflated_radius_from_obstacles(seed):
    rng = np.random.default_rng(100 + seed)
    occ = random_occupied(rng, (40, 40), 18)
    cm = costmap_of(occ)
    free = np.argwhere(cm.cost < INSCRIBED)
    occ_xy = cm.cell_to_world(np.argwhere(occ))
    r_in = CM.robot_radius + CM.margin
    n_found = 0
    for _ in range(5):
        s, g = cm.cell_to_world(free[rng.integers(len(free))]), cm.cell_to_world(free[rng.integers(len(free))])
        res = plan_path(cm, s, g)
        if not res.found:
            continue
        n_found += 1
        # Independent check: every path cell centre keeps r_in from every occupied cell's near edge.
        d = np.hypot(*(res.path[:, None, :] - occ_xy[None]).transpose(2, 0, 1)).min(1) - 0.5 * RES
        assert d.min() >= r_in - 1e-9
        # Diagonal steps never cut past an inflated cell's corner.
        for (ai, aj), (bi, bj) in itertools.pairwise(res.cells):
            if ai != bi and aj != bj:
                assert cm.cost[ai, bj] < INSCRIBED and cm.cost[bi, aj] < INSCRIBED
    assert n_found >= 2


def test_plan_path_endpoints_length_and_straight_line():
    cm = costmap_of(np.zeros((30, 50), bool))
    res = plan_path(cm, (0.52, 1.53), (4.27, 1.53), PlannerConfig(cost_weight=0.0))
    assert res.found and res.reason == "ok"
    np.testing.assert_array_equal(res.path[0], [0.52, 1.53])
    np.testing.assert_array_equal(res.path[-1], [4.27, 1.53])
    assert res.length == pytest.approx(path_length(res.path))
    assert res.length == pytest.approx(3.75, abs=0.02)  # one row of cells, start and goal inside it
    assert res.cost == pytest.approx((42 - 5) * RES)
    assert res.time_s > 0 and res.expanded >= 38


def test_no_path_is_a_result():
    occ = np.zeros((30, 30), bool)
    occ[:, 15] = True  # a wall across the map
    cm = costmap_of(occ)
    res = plan_path(cm, (0.5, 1.5), (2.5, 1.5))
    assert not res.found and res.reason == "no_path"
    assert res.path.shape == (0, 2) and res.length == math.inf and res.cost == math.inf
    assert res.expanded == 0  # the components are apart: no search at all
    assert not plan_path(cm, (-1.0, 1.0), (2.5, 1.5)).found
    assert plan_path(cm, (-1.0, 1.0), (2.5, 1.5)).reason == "start_off_map"
    assert plan_path(cm, (0.5, 1.0), (9.0, 1.5)).reason == "goal_off_map"


def test_no_path_through_a_diagonal_wall_after_a_search():
    # A one-cell diagonal wall: its two sides touch corner to corner, so 8-connected labelling
    # joins them, but no step may cut past two wall cells: the search runs and fails.
    occ = np.eye(30, dtype=bool)
    cm = costmap_of(occ, CostmapConfig(robot_radius=0.0, margin=0.0, inflation_radius=0.0))
    res = plan_path(cm, (2.5, 0.5), (0.5, 2.5))
    assert not res.found and res.reason == "no_path" and res.expanded > 300
    graph = reference_graph(cm.cost, cm.clearance, RES, 2.0)
    assert np.isinf(dijkstra(graph, indices=cm.world_to_cell(np.array([2.5, 0.5])) @ [30, 1])[25 * 30 + 5])


def test_start_next_to_a_wall_plans_out_of_the_inflated_zone():
    occ = np.zeros((30, 30), bool)
    occ[:, :2] = True  # wall along x = 0 .. 0.2
    cm = costmap_of(occ, CostmapConfig(robot_radius=0.15, margin=0.05, inflation_radius=0.0))
    start = (0.26, 1.5)  # 0.06 m from the wall face: deep in the 0.2 m inflated zone
    assert cm.cost_at(np.array(start)) == INSCRIBED
    res = plan_path(cm, start, (2.5, 1.0))
    assert res.found
    clear = cm.clearance[res.cells[:, 0], res.cells[:, 1]]
    inside = cm.cost[res.cells[:, 0], res.cells[:, 1]] >= INSCRIBED
    n_in = int(np.argmin(inside))  # inflated cells come first, then never again
    assert n_in >= 1 and not inside[n_in:].any()
    assert np.all(np.diff(clear[: n_in + 1]) >= 0)  # the escape never gets closer to the wall
    # Even a start inside a mapped wall cell plans (a pose estimate a little off).
    assert plan_path(cm, (0.15, 1.5), (2.5, 1.0)).found


def test_goal_in_an_obstacle_snaps_or_fails():
    occ = np.zeros((30, 30), bool)
    occ[14:17, 14:17] = True
    cm = costmap_of(occ, CostmapConfig(robot_radius=0.15, margin=0.05, inflation_radius=0.0))
    goal = (1.55, 1.55)
    res = plan_path(cm, (0.5, 0.5), goal, PlannerConfig(goal_snap_radius=0.6))
    assert res.found and res.goal_snapped
    assert cm.cost_at(res.path[-1]) < INSCRIBED
    np.testing.assert_array_equal(res.path[-1], res.goal)
    # The snapped goal is the nearest cell outside the zone: 1.5 cells of box + 2 of inflation.
    assert np.hypot(*(res.goal - goal)) == pytest.approx(0.4, abs=0.051)
    strict = plan_path(cm, (0.5, 0.5), goal, PlannerConfig(goal_snap_radius=0.0))
    assert not strict.found and strict.reason == "goal_blocked"
    assert not plan_path(cm, (0.5, 0.5), goal, PlannerConfig(goal_snap_radius=0.2)).found


def test_graded_cost_keeps_the_path_away_from_a_wall():
    occ = np.zeros((24, 80), bool)
    occ[:2, :] = True  # wall along the bottom, y < 0.2
    cm = costmap_of(occ)
    start, goal = (0.5, 0.55), (7.5, 0.55)  # 0.35 m from the wall face: outside the lethal zone
    short = plan_path(cm, start, goal, PlannerConfig(cost_weight=0.0))
    graded = plan_path(cm, start, goal, PlannerConfig(cost_weight=3.0))
    assert short.found and graded.found
    assert np.ptp(short.path[:, 1]) < 0.11  # the shortest path hugs the wall
    assert cm.clearance_at(graded.path).max() > 0.55  # the graded one moves out to the low costs
    assert graded.length > short.length


def test_simplify_path_keeps_clear_of_the_inflated_zone():
    rng = np.random.default_rng(3)
    cm = costmap_of(random_occupied(rng, (40, 40), 12))
    free = cm.cell_to_world(np.argwhere(cm.cost < INSCRIBED))
    res = plan_path(cm, free[0], free[-1], PlannerConfig(cost_weight=0.0))
    assert res.found
    short = simplify_path(res.path, cm)
    assert len(short) <= len(res.path) and path_length(short) <= res.length + 1e-9
    np.testing.assert_array_equal(short[[0, -1]], res.path[[0, -1]])
    for a, b in itertools.pairwise(short):
        assert segment_clear(cm, a, b)


def test_planner_and_costmap_configs_validate():
    with pytest.raises(ConfigError, match=r"costmap.margin"):
        CostmapConfig(margin=-0.1).validate()
    with pytest.raises(ConfigError, match=r"planner.cost_weight"):
        PlannerConfig(cost_weight=float("nan")).validate()
