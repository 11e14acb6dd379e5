"""Speed of the classic navigation stack: occupancy update, costmap, A*, DWA and pure pursuit.

- Occupancy update: one 360-ray scan (RPLIDAR A1 defaults, 8 m) into a 20 m x 20 m grid at 0.05 m,
  scans cast in the restaurant world from random free poses (realistic ranges, some max-range).
- Costmap: ``Costmap.from_grid`` on that 400 x 400 grid (distance transform and inflation).
- A*: ``plan_path`` on 20 m x 20 m at 0.05 m (400 x 400 cells), start and goal at opposite corners,
  on an open map and on a cluttered one (random boxes, seeded), with the default graded cost
  (``cost_weight=2``) and without it (``cost_weight=0``, shortest path); and two failures: the
  worst case, a search that exhausts every reachable cell (a goal behind a door narrower than the
  robot, the start next to a wall), and a goal walled in, found apart from the start by the
  costmap's connected components without a search. The "cold" row adds the components' labelling
  of a fresh costmap (once per costmap) to the first call.
- DWA: ``DWAController.compute`` per control step (default 11 x 21 samples, 1.5 s horizon) at
  poses along a planned path in the restaurant, with that pose's lidar points.
- Pure pursuit: ``PurePursuit.compute`` per step on the same path.

Every figure is the median (and the min and max) over ``--repeats`` timed calls after a warm-up
that includes numba's compile (or cache load). Run: ``python benchmarks/planner.py`` (add
``--json FILE`` to save).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from sacnav.config import EnvConfig, LidarConfig, RobotConfig
from sacnav.planning import (
    Costmap,
    CostmapConfig,
    DWAConfig,
    DWAController,
    GridConfig,
    OccupancyGrid,
    PlannerConfig,
    PurePursuit,
    plan_path,
    scan_to_points,
)
from sacnav.sim.layouts import WorldGenerator
from sacnav.sim.lidar import Lidar


def timed(fn, repeats: int) -> list[float]:
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return out


def cluttered_map(rng: np.random.Generator, n_boxes: int, shape=(400, 400)) -> np.ndarray:
    """Random axis-aligned boxes 0.2 to 1.5 m a side; the two corner starts kept clear."""
    occ = np.zeros(shape, bool)
    for _ in range(n_boxes):
        i, j = rng.integers(0, shape[0]), rng.integers(0, shape[1])
        h, w = rng.integers(4, 31, 2)
        occ[i : i + h, j : j + w] = True
    occ[:20, :20] = False
    occ[-20:, -20:] = False
    return occ


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--boxes", type=int, default=80, help="boxes on the cluttered A* map")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", help="write the results to this file")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    robot = RobotConfig()
    rows: list[dict] = []

    def record(name: str, samples: list[float], **extra) -> None:
        rows.append({"name": name, "median_ms": 1e3 * statistics.median(samples), "min_ms": 1e3 * min(samples),
                     "max_ms": 1e3 * max(samples), "n": len(samples), **extra})

    # ---------------------------------------------------------------- occupancy update
    generator = WorldGenerator(EnvConfig(world="restaurant"))
    layout = generator.sample(rng)
    lidar = Lidar(LidarConfig())
    lidar.set_static(layout.static_solids)
    poses = []
    while len(poses) < 20:
        p = np.array([rng.uniform(0.5, layout.size[0] - 0.5), rng.uniform(0.5, layout.size[1] - 0.5),
                      rng.uniform(-np.pi, np.pi)])
        if generator.is_free(layout, p[:2]):
            poses.append(p)
    scans = [lidar.scan(p[:2], p[2]) for p in poses]
    angles = lidar.ray_angles()
    max_range_share = float(np.mean([np.mean(s >= lidar.config.range_max) for s in scans]))
    grid = OccupancyGrid(GridConfig(resolution=0.05, size=(20.0, 20.0), origin=(-5.0, -6.0)))
    grid.update(poses[0], scans[0], angles, lidar.config.range_max)  # warm-up
    k = iter(range(10**9))

    def one_update():
        i = next(k) % len(scans)
        grid.update(poses[i], scans[i], angles, lidar.config.range_max)

    record("occupancy update, 1 scan of 360 rays", timed(one_update, args.repeats),
           grid="400 x 400", max_range_share=max_range_share)

    # ---------------------------------------------------------------- costmap and A*
    cfg = GridConfig(resolution=0.05, size=(20.0, 20.0))
    cm_cfg = CostmapConfig.for_robot(robot)
    open_grid = OccupancyGrid.from_occupied(np.zeros((400, 400), bool), cfg)
    clutter = cluttered_map(rng, args.boxes)
    clutter_grid = OccupancyGrid.from_occupied(clutter, cfg)
    Costmap.from_grid(clutter_grid, cm_cfg)
    record("costmap from a 400 x 400 grid (cluttered)", timed(lambda: Costmap.from_grid(clutter_grid, cm_cfg),
                                                              max(args.repeats // 5, 5)))
    start, goal = (0.3, 0.3), (19.7, 19.7)
    for name, g in (("open", open_grid), ("cluttered", clutter_grid)):
        cm = Costmap.from_grid(g, cm_cfg)
        for weight in (2.0, 0.0):
            pc = PlannerConfig(cost_weight=weight)
            result = plan_path(cm, start, goal, pc)  # warm-up (and JIT)
            if not result.found:
                raise SystemExit(f"no path on the {name} map; try another --seed or fewer --boxes")
            samples = timed(lambda cm=cm, pc=pc: plan_path(cm, start, goal, pc), args.repeats)
            record(f"A* 400 x 400, {name}, cost_weight={weight:g}", samples, expanded=result.expanded,
                   length_m=result.length, occupied_share=float(g.occupied().mean()))
    cold = []
    for _ in range(max(args.repeats // 5, 5)):
        cm = Costmap.from_grid(clutter_grid, cm_cfg)
        cold += timed(lambda cm=cm: plan_path(cm, start, goal), 1)
    record("A* 400 x 400, cluttered, cost_weight=2, cold (first call on a fresh costmap)", cold)

    # No path, and the components do not show it (the search must exhaust everything reachable):
    # the goal in a walled pen whose door is narrower than the robot, the start in the inflated
    # zone of a wall (so that its component runs through inflated cells, and through the door).
    penned = clutter.copy()
    penned[-32:-1, -32] = penned[-32, -32:-1] = penned[-2, -32:-1] = True
    penned[-32:-1, -2] = True
    penned[-20:-15, -32] = False  # a 0.25 m door
    penned[:20, 9] = True  # a wall 0.075 m from the start
    cm = Costmap.from_grid(OccupancyGrid.from_occupied(penned, cfg), cm_cfg)
    result = plan_path(cm, start, (19.2, 19.2))
    assert not result.found and result.expanded > 0
    record("A* 400 x 400, cluttered, no path, exhaustive search",
           timed(lambda: plan_path(cm, start, (19.2, 19.2)), max(args.repeats // 5, 5)), expanded=result.expanded)
    walled = penned.copy()
    walled[-20:-15, -32] = True  # door shut: the components are apart
    cm = Costmap.from_grid(OccupancyGrid.from_occupied(walled, cfg), cm_cfg)
    assert plan_path(cm, start, (19.2, 19.2)).expanded == 0
    plan_path(cm, start, (19.2, 19.2))
    record("A* 400 x 400, cluttered, goal walled in (components apart)",
           timed(lambda: plan_path(cm, start, (19.2, 19.2)), max(args.repeats // 5, 5)), expanded=0)

    # ---------------------------------------------------------------- controllers
    truth = OccupancyGrid.from_layout(layout, 0.05)
    path = None
    for _ in range(50):
        a, b = poses[rng.integers(len(poses))], poses[rng.integers(len(poses))]
        res = plan_path(Costmap.from_grid(truth, cm_cfg), a[:2], b[:2])
        if res.found and res.length > 4.0:
            path = res.path
            break
    if path is None:
        raise SystemExit("could not plan a path in the restaurant")
    dwa = DWAController(DWAConfig(), robot, 0.2)
    idx = np.linspace(0, len(path) - 41, 30).astype(int)  # poses at least 2 m before the goal
    cases = []
    for i in idx:
        d = path[i + 1] - path[i]
        pose = np.array([path[i, 0], path[i, 1], np.arctan2(d[1], d[0]) + rng.normal(0, 0.3)])
        pts = scan_to_points(pose, lidar.scan(pose[:2], pose[2]), angles, lidar.config.range_max)
        cases.append((pose, np.array([rng.uniform(0.0, robot.max_speed), rng.uniform(-0.5, 0.5)]), pts))
    for pose, vel, pts in cases:  # warm-up
        dwa.compute(pose, vel, path, pts)
    c = iter(range(10**9))

    def one_dwa():
        pose, vel, pts = cases[next(c) % len(cases)]
        dwa.compute(pose, vel, path, pts)

    record("DWA control step (restaurant, 360 lidar points)", timed(one_dwa, args.repeats),
           window_samples=len(dwa.window((0.1, 0.0))))
    pp = PurePursuit(robot=robot)
    record("pure pursuit control step", timed(lambda: pp.compute(cases[0][0], path), args.repeats))

    results = {"machine": {"python": platform.python_version(), "processor": platform.processor() or platform.machine(),
                           "cpus": os.cpu_count()}, "repeats": args.repeats, "seed": args.seed, "rows": rows}
    print(f"| operation | median ms (of {args.repeats}) | min | max | notes |")
    print("|---|---|---|---|---|")
    for r in rows:
        notes = ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in r.items()
                          if k not in ("name", "median_ms", "min_ms", "max_ms", "n"))
        print(f"| {r['name']} | {r['median_ms']:.3f} | {r['min_ms']:.3f} | {r['max_ms']:.3f} | {notes} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
