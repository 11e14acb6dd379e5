"""Fixed, seeded test sets: the same episodes for every controller, so results pair up.

Episode ``k`` of a test set with base seed ``S`` is the env reset with ``seed=S + k``: that seed
fixes the layout (obstacles re-placed, restaurant furniture jittered), the start, the goal, the
pedestrians' starts and their random walk. Scenarios:

- ``standard``: start and goal as the world samples them (the training distribution).
- ``same_room``: the ``standard`` episodes whose start and goal lie in the same room of
  ``two_rooms`` (left or right of the dividing wall); in the other worlds, ``standard``. Episode
  ``k`` is the ``k``-th such seed from ``S`` on.
- ``long_range``: start and goal more than ``min_distance`` m apart (default 8 m) on the same
  layout; in ``two_rooms`` in different rooms, so the path leads through the door (thesis
  Fig. 4.13); drawn from a generator seeded with the episode seed, then passed to
  ``reset(options=...)``. Layouts without such a pair (an obstacle closing the door) are skipped,
  so episode ``k`` has the ``k``-th usable seed from ``S`` on (the seed is in every record).

Reference paths for SPL are A* on the true map (walls and furniture, no people) inflated by the
robot's circumscribed radius, at 0.05 m.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sacnav.config import ConfigError
from sacnav.sim.layouts import Layout

SCENARIOS = ("standard", "same_room", "long_range")


@dataclass
class EpisodeSpec:
    """One test episode: the reset seed and, for some scenarios, the start and goal."""

    index: int
    seed: int
    options: dict = field(default_factory=dict)


def make_test_set(env, scenario: str, episodes: int, seed: int, min_distance: float = 8.0) -> list[EpisodeSpec]:
    """The ``episodes`` episodes of ``scenario`` for ``env`` (a :class:`SkidSteerNavEnv`)."""
    if scenario not in SCENARIOS:
        raise ConfigError(f"unknown scenario {scenario!r}; valid choices: {', '.join(SCENARIOS)}")
    if episodes < 1:
        raise ConfigError(f"episodes must be >= 1, got {episodes!r}")
    if scenario == "standard" or (scenario == "same_room" and env.config.world != "two_rooms"):
        return [EpisodeSpec(k, seed + k) for k in range(episodes)]
    if scenario == "same_room":
        half = env.generator.size[0] / 2

        def same_room(s: int) -> dict | None:
            env.reset(seed=s)
            return {} if (env.layout.start[0] < half) == (env.layout.goal[0] < half) else None

        return _seeds_where(same_room, episodes, seed, "two_rooms episodes with start and goal in the same room")

    def long_range(s: int) -> dict | None:
        env.reset(seed=s)
        pair = long_range_pair(env, env.layout, np.random.default_rng(s), min_distance)
        return None if pair is None else {"start": pair[0], "goal": pair[1]}

    return _seeds_where(long_range, episodes, seed,
                        f"{env.config.world} layouts with a reachable start and goal {min_distance} m apart")


def _seeds_where(accept, episodes: int, seed: int, what: str) -> list[EpisodeSpec]:
    """Episode ``k`` is the ``k``-th seed from ``seed`` on for which ``accept(seed)`` gives reset
    options (a dict, maybe empty) rather than ``None``."""
    specs: list[EpisodeSpec] = []
    s = seed
    while len(specs) < episodes:
        if s - seed >= 10 * episodes + 100:
            raise RuntimeError(f"found only {len(specs)} of {episodes} {what}")
        options = accept(s)
        if options is not None:
            specs.append(EpisodeSpec(len(specs), s, options))
        s += 1
    return specs


def long_range_pair(env, layout: Layout, rng: np.random.Generator, min_distance: float,
                    tries: int = 20) -> tuple[np.ndarray, np.ndarray] | None:
    """A free start (x, y, heading) and goal (x, y) at least ``min_distance`` m apart, in
    different rooms of ``two_rooms``, reachable from each other; ``None`` if ``tries`` batches of
    candidates hold none (an obstacle may close the door of a two_rooms layout)."""
    gen = env.generator
    sx, sy = layout.size
    if np.hypot(sx, sy) <= min_distance:
        raise ConfigError(f"long_range needs {min_distance} m between start and goal but {env.config.world!r} "
                          f"is only {sx} x {sy} m")
    for _ in range(tries):
        pts = rng.uniform((0.0, 0.0), (sx, sy), size=(400, 2))
        free = pts[gen.free_points(pts, layout.static_solids, layout.footprints)]
        if len(free) < 2:
            continue
        a, b = free[: len(free) // 2], free[len(free) // 2:]
        n = min(len(a), len(b))
        a, b = a[:n], b[:n]
        ok = np.hypot(*(a - b).T) > min_distance
        if env.config.world == "two_rooms":
            ok &= (a[:, 0] < sx / 2) != (b[:, 0] < sx / 2)
        for i in np.flatnonzero(ok):
            start = np.array([a[i, 0], a[i, 1], rng.uniform(-np.pi, np.pi)])
            candidate = Layout(layout.size, layout.walls, layout.solids, layout.footprints, start, b[i].copy())
            if gen.reachable(candidate):
                return start, b[i].copy()
    return None


def true_map_plan(layout: Layout, robot_radius: float, resolution: float = 0.05):
    """A* from start to goal on the true map (walls and furniture, no people) inflated by
    ``robot_radius``, at ``resolution`` m (a :class:`~sacnav.planning.PlanResult`)."""
    from sacnav.planning import Costmap, CostmapConfig, OccupancyGrid, PlannerConfig, plan_path

    grid = OccupancyGrid.from_layout(layout, resolution)  # walls (outside [0, size]) included
    costmap = Costmap.from_grid(grid, CostmapConfig(robot_radius=robot_radius, margin=0.0,
                                                    inflation_radius=robot_radius, cost_scaling=0.0,
                                                    unknown_is_free=False))
    return plan_path(costmap, layout.start[:2], layout.goal, PlannerConfig(cost_weight=0.0, goal_snap_radius=0.0))


def true_map_path(layout: Layout, robot_radius: float, resolution: float = 0.05) -> np.ndarray | None:
    """The path (N, 2) of :func:`true_map_plan`, world frame, or ``None`` if there is none."""
    result = true_map_plan(layout, robot_radius, resolution)
    return np.asarray(result.path, dtype=np.float64) if result.found else None


def reference_length(layout: Layout, robot_radius: float, resolution: float = 0.05) -> tuple[float, bool]:
    """Length (m) of the A* path from start to goal on the true map inflated by ``robot_radius``,
    and whether one was found (if not, the straight-line distance is returned)."""
    result = true_map_plan(layout, robot_radius, resolution)
    if result.found:
        return float(result.length), True
    return float(np.hypot(*(layout.goal - layout.start[:2]))), False
