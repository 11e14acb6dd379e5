"""A* on a :class:`~sacnav.planning.Costmap`: 8-connected, octile heuristic, numba-compiled.

Graph. Nodes are the costmap's cells; each has up to eight neighbours, straight steps of length
``res`` and diagonal ones of ``res sqrt(2)``. A step into cell ``b`` costs
``length * (1 + cost_weight * cost[b] / 252)``: with ``cost_weight = 0`` (or no graded cost in the
costmap) the search returns a shortest path; with a positive weight it trades length for clearance
as Nav2's Smac planner's ``cost_travel_multiplier`` does. Which steps exist:

- never into an occupied (``LETHAL``) cell;
- from a cell outside the inflated zone (cost < ``INSCRIBED``) only into cells outside it;
- from a cell inside the inflated zone (only reachable as the start, or from such a cell) into any
  cell outside it, or into inflated cells whose clearance is no smaller: the robot near a wall may
  leave the zone, never go deeper into it. The start cell itself is allowed to be anything, even
  occupied (a pose estimate a few centimetres into a mapped wall still plans);
- a diagonal step needs both cells it cuts past to be outside the inflated zone (from a cell
  outside it) or not occupied (from a cell inside it): no squeezing between two obstacles.

Search. A binary min-heap of ``(key, cell)`` entries in flat arrays, with lazy deletion (an
improved cell is pushed again, stale entries skipped), over the costmap flattened with a one-cell
lethal border (no bounds checks), keyed on ``f = g + h`` with the
octile distance ``h = res (max(di, dj) + (sqrt(2) - 1) min(di, dj))``, which never overestimates
since every step costs at least its length (consistent, so closed cells are never reopened). Ties
are broken towards larger ``g`` (closer to the goal): ``h`` is scaled by ``1 + 1e-6`` and the key
is ``f - 1e-9 g``; the cost found is within a relative 1e-6 of the optimum (the tests check it
against Dijkstra). Before
searching, the start and goal are looked up in the costmap's connected components
(:meth:`Costmap.components`, one ``scipy.ndimage.label`` per costmap): when they are apart the
result is ``"no_path"`` at once, with ``expanded = 0``, instead of a search of everything reachable.

:func:`plan_path` works in world coordinates: it maps start and goal to cells, handles a goal
inside an obstacle or the inflated zone (:class:`PlannerConfig`, ``goal_snap_radius``), runs
:func:`astar` and returns the path from the exact start to the exact goal through cell centres.
No path is a normal result: ``found=False`` with a ``reason``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numba
import numpy as np

from sacnav.config import ConfigError
from sacnav.planning.costmap import INSCRIBED, LETHAL, Costmap

TIE_EPS = 1e-6


@dataclass
class PlannerConfig:
    """Options of :func:`plan_path`.

    ``cost_weight``: weight of the costmap's graded cost (0: shortest path). ``goal_snap_radius``:
    a goal in an occupied or inflated cell is moved to the nearest cell outside the inflated zone
    within this distance (m) and the path ends there (``PlanResult.goal_snapped``); 0 or nothing
    found within it: ``found=False``, reason ``"goal_blocked"``. ``simplify``: shorten the path by
    line-of-sight shortcuts over cells outside the inflated zone (:func:`simplify_path`); off by
    default, so that ``length`` and ``cost`` describe the grid path.
    """

    cost_weight: float = 2.0
    goal_snap_radius: float = 0.5
    simplify: bool = False

    def validate(self) -> PlannerConfig:
        for key in ("cost_weight", "goal_snap_radius"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ConfigError(f"planner.{key} must be a number >= 0, got {value!r}")
        return self


@dataclass
class PlanResult:
    """Outcome of a planning call.

    ``path`` (N, 2) world m, from the start to the goal (N >= 2 when found, empty otherwise);
    ``length`` its arc length (m); ``cost`` the search's cost from the start cell's centre to the
    goal cell's (m, weighted by the graded cost; inf when not found); ``expanded`` cells taken off
    the heap; ``time_s`` wall time of the call.
    ``reason``: ``"ok"``, ``"no_path"`` (the goal is not reachable), ``"goal_blocked"``,
    ``"start_off_map"``, ``"goal_off_map"``. ``cells`` (N', 2) the grid path as (i, j);
    ``goal`` the point the path ends at (the requested goal unless snapped).
    """

    found: bool
    path: np.ndarray
    length: float
    cost: float
    expanded: int
    time_s: float
    reason: str = "ok"
    cells: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))
    goal: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    goal_snapped: bool = False


def _not_found(reason: str, t0: float, expanded: int = 0, goal=None) -> PlanResult:
    return PlanResult(False, np.zeros((0, 2)), math.inf, math.inf, expanded, time.perf_counter() - t0, reason,
                      goal=np.full(2, np.nan) if goal is None else np.asarray(goal, float))


def astar(costmap: Costmap, start_cell, goal_cell, cost_weight: float = 2.0) -> PlanResult:
    """A* from cell ``start_cell`` to ``goal_cell`` (each ``(i, j)``) on ``costmap``.

    The goal cell must be outside the inflated zone to be reachable (else ``"no_path"``);
    ``path`` is the cell centres. See the module docstring for the graph.
    """
    t0 = time.perf_counter()
    si, sj = int(start_cell[0]), int(start_cell[1])
    gi, gj = int(goal_cell[0]), int(goal_cell[1])
    if not costmap.in_bounds(np.array([si, sj])):
        return _not_found("start_off_map", t0)
    if not costmap.in_bounds(np.array([gi, gj])):
        return _not_found("goal_off_map", t0)
    if (gi, gj) != (si, sj):
        labels = costmap.components(through_inflated=bool(costmap.cost[si, sj] >= INSCRIBED))
        if labels[gi, gj] == 0 or (labels[si, sj] != 0 and labels[si, sj] != labels[gi, gj]):
            return _not_found("no_path", t0)
    cost_flat, clear_flat, width = costmap.padded()
    cells, cost, expanded = _astar_kernel(cost_flat, clear_flat, width, si, sj, gi, gj,
                                          costmap.resolution, float(cost_weight), TIE_EPS)
    if len(cells) == 0:
        return _not_found("no_path", t0, int(expanded))
    path = costmap.cell_to_world(cells)
    return PlanResult(True, path, path_length(path), float(cost), int(expanded), time.perf_counter() - t0,
                      cells=cells, goal=path[-1].copy())


def plan_path(costmap: Costmap, start_xy, goal_xy, config: PlannerConfig | None = None) -> PlanResult:
    """Plan from world point ``start_xy`` to ``goal_xy`` (m) on ``costmap``.

    The path starts at ``start_xy`` exactly, runs through the centres of the grid path's inner
    cells and ends at ``goal_xy`` exactly (or, when the goal was snapped, at the snapped cell's
    centre). A start inside the inflated zone (next to a wall) plans out of it; see the module
    docstring.
    """
    t0 = time.perf_counter()
    cfg = (config or PlannerConfig()).validate()
    start_xy = np.asarray(start_xy, float)[:2]
    goal_xy = np.asarray(goal_xy, float)[:2]
    s = costmap.world_to_cell(start_xy)
    g = costmap.world_to_cell(goal_xy)
    if not costmap.in_bounds(s):
        return _not_found("start_off_map", t0)
    if not costmap.in_bounds(g):
        return _not_found("goal_off_map", t0)
    snapped = False
    if costmap.lethal[g[0], g[1]]:
        g = _nearest_free_cell(costmap, g, cfg.goal_snap_radius)
        if g is None:
            return _not_found("goal_blocked", t0, goal=goal_xy)
        snapped = True
    res = astar(costmap, s, g, cfg.cost_weight)
    if not res.found:
        res.time_s = time.perf_counter() - t0
        res.goal = goal_xy if not snapped else costmap.cell_to_world(g)
        return res
    end = costmap.cell_to_world(g) if snapped else goal_xy
    inner = res.path[1:-1]
    path = np.concatenate([start_xy[None], inner, end[None]])
    if cfg.simplify:
        path = simplify_path(path, costmap)
    res.path = path
    res.length = path_length(path)
    res.goal = end.copy()
    res.goal_snapped = snapped
    res.time_s = time.perf_counter() - t0
    return res


def _nearest_free_cell(costmap: Costmap, cell, radius: float):
    """Nearest cell (Euclidean, between centres) to ``cell`` outside the inflated zone within
    ``radius`` (m), or None."""
    r = math.floor(radius / costmap.resolution)
    if r <= 0:
        return None
    ny, nx = costmap.shape
    i0, i1 = max(cell[0] - r, 0), min(cell[0] + r + 1, ny)
    j0, j1 = max(cell[1] - r, 0), min(cell[1] + r + 1, nx)
    ii, jj = np.mgrid[i0:i1, j0:j1]
    d2 = (ii - cell[0]) ** 2 + (jj - cell[1]) ** 2
    ok = ~costmap.lethal[i0:i1, j0:j1] & (d2 <= r * r)
    if not ok.any():
        return None
    k = np.argmin(np.where(ok, d2, np.iinfo(np.int64).max))
    return np.array([ii.flat[k], jj.flat[k]])


def path_length(path: np.ndarray) -> float:
    """Arc length (m) of a polyline (N, 2)."""
    path = np.asarray(path, float)
    if len(path) < 2:
        return 0.0
    return float(np.hypot(*np.diff(path, axis=0).T).sum())


def segment_clear(costmap: Costmap, a, b, allow_inscribed: bool = False) -> bool:
    """Whether the straight segment from world point ``a`` to ``b`` crosses only cells outside the
    inflated zone (or, with ``allow_inscribed``, only cells that are not occupied); sampled every
    quarter cell."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(int(np.ceil(np.hypot(*(b - a)) / (0.25 * costmap.resolution))), 1)
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    cost = costmap.cost_at(a + t * (b - a))
    return bool(np.all(cost < (LETHAL if allow_inscribed else INSCRIBED)))


def simplify_path(path: np.ndarray, costmap: Costmap) -> np.ndarray:
    """Greedy line-of-sight shortcutting ("string pulling"): from each kept point jump to the
    farthest later point whose segment stays outside the inflated zone. The first and last
    points are kept; segments leaving an inflated start are allowed through inflated cells."""
    path = np.asarray(path, float)
    if len(path) <= 2:
        return path.copy()
    keep = [0]
    i = 0
    while i < len(path) - 1:
        j = len(path) - 1
        start_inflated = bool(costmap.cost_at(path[i]) >= INSCRIBED)
        while j > i + 1 and not segment_clear(costmap, path[i], path[j], allow_inscribed=start_inflated):
            j -= 1
        keep.append(j)
        i = j
    return path[keep]


# ---------------------------------------------------------------------- numba kernel
@numba.njit(cache=True, nogil=True)
def _astar_kernel(cost, clearance, w, si, sj, gi, gj, res, weight, tie_eps):  # pragma: no cover - compiled
    """A* on flat padded arrays (row length ``w``, a LETHAL border all round); (i, j) unpadded.

    The open list is a binary heap of (key, node) entries with lazy deletion: an improved node is
    pushed again, and an entry popped for a closed node is stale (the node's best entry, with the
    lowest key, came out first). ``key = f - 1e-9 g`` breaks ties of f towards larger g.
    """
    n = cost.shape[0]
    g = np.full(n, np.inf)
    parent = np.empty(n, np.int32)
    closed = np.zeros(n, np.bool_)
    cap = 1024
    hf = np.empty(cap, np.float64)
    hn = np.empty(cap, np.int32)
    sqrt2 = math.sqrt(2.0)
    hscale = res * (1.0 + tie_eps)
    octile = sqrt2 - 1.0
    inv252 = weight / 252.0
    offsets = np.array([-w - 1, -w, -w + 1, -1, 1, w - 1, w, w + 1])
    side_a = np.array([-1, 0, 1, 0, 0, -1, 0, 1])  # the column neighbour a diagonal cuts past
    side_b = np.array([-w, 0, -w, 0, 0, w, 0, w])  # and the row neighbour
    steps = np.array([res * sqrt2, res, res * sqrt2, res, res, res * sqrt2, res, res * sqrt2])
    start = (si + 1) * w + sj + 1
    goal = (gi + 1) * w + gj + 1
    gi1, gj1 = gi + 1, gj + 1
    empty = np.zeros((0, 2), np.int64)
    if cost[goal] >= INSCRIBED and goal != start:
        return empty, np.inf, 0

    g[start] = 0.0
    parent[start] = -1
    ai, aj = abs(gi - si), abs(gj - sj)
    hf[0] = hscale * (max(ai, aj) + octile * min(ai, aj))
    hn[0] = start
    size = 1
    expanded = 0
    while size > 0:
        node = hn[0]
        # Pop: move the last entry to the root and sift it down.
        size -= 1
        if size > 0:
            lf, ln = hf[size], hn[size]
            k = 0
            while True:
                c = 2 * k + 1
                if c >= size:
                    break
                if c + 1 < size and hf[c + 1] < hf[c]:
                    c += 1
                if hf[c] < lf:
                    hf[k] = hf[c]
                    hn[k] = hn[c]
                    k = c
                else:
                    break
            hf[k] = lf
            hn[k] = ln
        if closed[node]:
            continue  # a stale entry: the node's best entry came out earlier
        gtop = g[node]
        closed[node] = True
        expanded += 1
        if node == goal:
            break
        inside = cost[node] >= INSCRIBED
        clear_here = clearance[node]
        for k in range(8):
            nb = node + offsets[k]
            cb = cost[nb]
            if cb == LETHAL or closed[nb]:
                continue
            if cb >= INSCRIBED and not (inside and clearance[nb] >= clear_here):
                continue
            if side_b[k] != 0:
                c1 = cost[node + side_a[k]]
                c2 = cost[node + side_b[k]]
                if inside:
                    if c1 == LETHAL or c2 == LETHAL:
                        continue
                elif c1 >= INSCRIBED or c2 >= INSCRIBED:
                    continue
            gnew = gtop + steps[k] * (1.0 + inv252 * cb)
            if gnew >= g[nb]:
                continue
            g[nb] = gnew
            parent[nb] = node
            ni, nj = nb // w, nb % w
            ai, aj = abs(gi1 - ni), abs(gj1 - nj)
            fnew = gnew + hscale * (max(ai, aj) + octile * min(ai, aj)) - 1e-9 * gnew
            if size == cap:
                cap *= 2
                hf2, hn2 = np.empty(cap, np.float64), np.empty(cap, np.int32)
                hf2[:size] = hf[:size]
                hn2[:size] = hn[:size]
                hf, hn = hf2, hn2
            # Push: sift up from the end.
            j = size
            size += 1
            while j > 0:
                p = (j - 1) >> 1
                if fnew < hf[p]:
                    hf[j] = hf[p]
                    hn[j] = hn[p]
                    j = p
                else:
                    break
            hf[j] = fnew
            hn[j] = nb
    if not closed[goal]:
        return empty, np.inf, expanded
    count = 0
    node = goal
    while node != -1:
        count += 1
        node = parent[node]
    cells = np.empty((count, 2), np.int64)
    node = goal
    for k in range(count - 1, -1, -1):
        cells[k, 0] = node // w - 1
        cells[k, 1] = node % w - 1
        node = parent[node]
    return cells, g[goal], expanded
