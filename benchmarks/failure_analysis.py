"""Where and how a navigator fails: every failed episode of a test set, what it hit and when.

Runs one controller (default ``sac_astar``) on the seeded test set of ``sacnav.evaluate`` and, for
each episode that does not succeed, records the outcome, the obstacle nearest the chassis at the
end (its class: outer wall, door frame, dividing wall, thin leg, other furniture, pedestrian), the
seconds since the last via-point switch, whether the last command drove backwards, the distance
left to the goal and to the current via-point, and how far the robot moved over the last stall
window; then tabulates the classes (collisions; timeouts split into stalled, standing and slow
ones) and draws the failed trajectories. Over every episode it also counts the control steps
driven backwards, the base rate of that column.

    python benchmarks/failure_analysis.py --checkpoint results/thesis/claim3/action_freq_5hz/seed0/weights.pt \\
        --scenario long_range --episodes 100 --out benchmarks/results/failures/long_range

Writes ``failures.csv``, ``summary.md`` and ``figures/failure_<k>.png`` (first ``--figures``).
"""

from __future__ import annotations

import argparse
import csv
from collections import Counter
from pathlib import Path

import numpy as np
from episode_args import add_navigator_arguments, add_test_set_arguments, navigator_overrides

from sacnav.sim.geometry import Shapes
from sacnav.sim.layouts import Layout

THIN_LEG = 0.03  # m: circles up to this radius are table and chair legs
DOOR_REACH = 0.5  # m: dividing-wall contacts this close to the door's centre count as the door frame
STANDING = 0.05  # m: a stalled robot that moved less than this over the stall window stood still


def chassis_outline(pose: np.ndarray, length: float, width: float, n: int = 8) -> np.ndarray:
    """Points (4 n, 2) on the chassis rectangle at ``pose`` (x, y, heading), world frame."""
    t = np.linspace(-0.5, 0.5, n, endpoint=False)
    hx, hy = length / 2, width / 2
    local = np.concatenate([np.stack([hx * np.ones(n), 2 * hy * t], 1), np.stack([-hx * np.ones(n), 2 * hy * t], 1),
                            np.stack([2 * hx * t, hy * np.ones(n)], 1), np.stack([2 * hx * t, -hy * np.ones(n)], 1)])
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return pose[:2] + local @ np.array([[c, s], [-s, c]])


def obstacle_classes(layout: Layout, world: str) -> dict[str, Shapes]:
    """The layout's static solids split by class."""
    walls = layout.walls
    outer = Shapes.boxes(walls.box_centers[:4], walls.box_half[:4], walls.box_angles[:4])
    classes = {"outer wall": outer}
    if world == "two_rooms" and walls.n_boxes > 4:
        classes["dividing wall"] = Shapes.boxes(walls.box_centers[4:], walls.box_half[4:], walls.box_angles[4:])
    s = layout.solids
    thin = s.circle_radii <= THIN_LEG
    classes["thin leg"] = Shapes.circles(s.circle_centers[thin], s.circle_radii[thin])
    classes["other furniture"] = Shapes.concat([Shapes.boxes(s.box_centers, s.box_half, s.box_angles),
                                                Shapes.circles(s.circle_centers[~thin], s.circle_radii[~thin])])
    return classes


def nearest_class(layout: Layout, world: str, pose: np.ndarray, length: float, width: float) -> tuple[str, float]:
    """The class of the static solid nearest the chassis at ``pose`` and its distance (m)."""
    outline = chassis_outline(pose, length, width)
    best, dist = "none", np.inf
    for name, shapes in obstacle_classes(layout, world).items():
        if not (shapes.n_boxes or shapes.n_circles):
            continue
        d = float(shapes.signed_distance(outline).min())
        if d < dist:
            best, dist = name, d
    if best == "dividing wall":
        door = np.array([layout.size[0] / 2, layout.size[1] / 2])
        if np.hypot(*(pose[:2] - door)) < DOOR_REACH + 0.5 * np.hypot(length, width):
            best = "door frame"
    return best, dist


def backwards_share(trajectory: np.ndarray) -> float:
    """Share of the control steps of a trajectory (N, 3: x, y in m, heading in rad, world frame)
    that moved the robot backwards (its displacement against its heading); NaN if it never moved."""
    step = np.diff(trajectory[:, :2], axis=0)
    along = step[:, 0] * np.cos(trajectory[:-1, 2]) + step[:, 1] * np.sin(trajectory[:-1, 2])
    moving = np.abs(along) > 1e-3  # m per control step; turning on the spot does not count
    return float(np.mean(along[moving] < 0)) if moving.any() else float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", required=True, help="a training checkpoint or weights.pt")
    parser.add_argument("--controller", default="sac_astar")
    add_test_set_arguments(parser, via_spacing=4.0, reach_radius=None)  # the thesis navigator
    add_navigator_arguments(parser)
    parser.add_argument("--lookahead", type=float, default=0.0, help="m, navigator.lookahead (0: via-points; > 0: "
                        "carrot following, a 'switch' is then a replan after progress)")
    parser.add_argument("--switch-window", type=float, default=2.0, help="s after a via-point switch")
    parser.add_argument("--stall-window", type=float, default=30.0, help="s: a timeout with no via-point reached "
                        "in its last this many seconds counts as stalled (deadlocked), not slow")
    parser.add_argument("--figures", type=int, default=6)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/failures"))
    args = parser.parse_args()

    from sacnav.config import from_dict
    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import make_controller
    from sacnav.navigation.evaluation import evaluation_env_config, run_episode
    from sacnav.navigation.figures import plot_trajectories
    from sacnav.navigation.navigator import NavigatorConfig
    from sacnav.navigation.scenarios import make_test_set, reference_length
    from sacnav.policy import load_policy

    policy = load_policy(args.checkpoint)
    env_config = evaluation_env_config({"world": args.world}, policy)
    env = SkidSteerNavEnv(config=env_config)
    robot = env_config.robot
    extra = {} if args.reach_radius is None else {"reach_radius": args.reach_radius}
    navigator = from_dict(NavigatorConfig, {"via_spacing": args.via_spacing, "lookahead": args.lookahead, **extra,
                                            **navigator_overrides(args.navigator)}, prefix="navigator.")
    controller = make_controller(args.controller, env_config, policy, navigator)
    specs = make_test_set(env, args.scenario, args.episodes, args.seed)
    rows, outcomes = [], Counter()
    gait: dict[bool, list[float]] = {True: [], False: []}  # success -> each episode's backwards share
    args.out.mkdir(parents=True, exist_ok=True)
    drawn = 0
    for spec in specs:
        env.reset(seed=spec.seed, options=spec.options or None)
        ref = reference_length(env.layout, robot.circumscribed_radius)[0]
        run = run_episode(env, controller, spec, args.scenario, ref)
        rec = run.record
        outcomes[rec.outcome] += 1
        gait[rec.outcome == "success"].append(backwards_share(np.asarray(run.trajectory)))
        if rec.outcome == "success":
            continue
        pose = run.trajectory[-1]
        hit, clearance = nearest_class(env.layout, args.world, pose, robot.length, robot.width)
        if rec.outcome == "collision_pedestrian":
            hit = "pedestrian"
        nav = controller.navigator
        switches = [e.time for e in nav.events if e.reason == "reached"] if nav is not None else []
        since = rec.time - max(switches) if switches else np.inf
        backwards = float(np.sum(env.wheels)) < 0
        traj = np.asarray(run.trajectory)
        window = min(len(traj) - 1, round(args.stall_window * env_config.control_hz))
        moved = float(np.hypot(*(traj[-1, :2] - traj[-1 - window, :2])))
        to_via = float(np.hypot(*(pose[:2] - run.via_points[-1]))) if len(run.via_points) else np.nan
        rows.append({"episode": spec.index, "seed": spec.seed, "outcome": rec.outcome, "nearest": hit,
                     "clearance_m": round(clearance, 3), "time_s": rec.time,
                     "since_switch_s": round(since, 2), "backwards": int(backwards),
                     "final_distance_m": round(rec.final_distance, 2), "to_via_m": round(to_via, 2),
                     "moved_window_m": round(moved, 3), "x": round(pose[0], 2),
                     "y": round(pose[1], 2)})
        if drawn < args.figures:
            plot_trajectories(env.layout, {args.controller: {"trajectory": run.trajectory, "via_points": run.via_points,
                                                             "outcome": rec.outcome}},
                              args.out / "figures" / f"failure_{spec.index}.png",
                              f"{args.world} {args.scenario} episode {spec.index} (seed {spec.seed}): {rec.outcome}, "
                              f"nearest {hit}")
            drawn += 1
    with (args.out / "failures.csv").open("w", newline="") as f:
        if rows:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    n = len(specs)
    collisions = [r for r in rows if r["outcome"].startswith("collision")]
    lines = [f"# Failures of {args.controller} on {args.world} {args.scenario} ({n} episodes, {args.checkpoint}, "
             + (f"a carrot {navigator.lookahead:g} m ahead, replanned every {navigator.via_spacing:g} m)"
                if navigator.lookahead > 0 else
                f"via-points {navigator.via_spacing:g} m apart, reached at {navigator.reach_radius:g} m)"), "",
             "| outcome | episodes | share |", "|---|---|---|"]
    lines += [f"| {k} | {v} | {v / n:.2f} |" for k, v in sorted(outcomes.items())]
    lines += ["", "Collisions by what the chassis was nearest to:", "", "| obstacle | collisions | within "
              f"{args.switch_window:g} s of a via-point switch | driving backwards |", "|---|---|---|---|"]
    for name, count in Counter(r["nearest"] for r in collisions).most_common():
        mine = [r for r in collisions if r["nearest"] == name]
        lines.append(f"| {name} | {count} | {sum(r['since_switch_s'] <= args.switch_window for r in mine)} | "
                     f"{sum(r['backwards'] for r in mine)} |")
    # The base rate for the collisions' "driving backwards" column: how the policy drives anyway.
    share = {k: f"{np.nanmedian(v):.2f}" if v and not np.all(np.isnan(v)) else "-" for k, v in gait.items()}
    lines += ["", f"Share of moving control steps driven backwards, median over episodes: {share[True]} in the "
              f"successful ones, {share[False]} in the failed ones."]
    timeouts = [r for r in rows if r["outcome"] == "timeout"]
    if timeouts:
        d = np.array([r["final_distance_m"] for r in timeouts])
        lines += ["", f"Timeouts: {len(timeouts)}, distance left to the goal median {np.median(d):.2f} m "
                  f"(min {d.min():.2f}, max {d.max():.2f}).", "",
                  "Timeouts by what the chassis was nearest to at the end:", "",
                  f"| obstacle | timeouts | stalled (no via-point reached in the last {args.stall_window:g} s) | "
                  f"standing (moved under {STANDING:g} m in that time) | median clearance (m) | "
                  "median distance to the current via-point (m) |", "|---|---|---|---|---|---|"]
        for name, count in Counter(r["nearest"] for r in timeouts).most_common():
            mine = [r for r in timeouts if r["nearest"] == name]
            lines.append(f"| {name} | {count} | {sum(r['since_switch_s'] > args.stall_window for r in mine)} | "
                         f"{sum(r['moved_window_m'] < STANDING for r in mine)} | "
                         f"{np.median([r['clearance_m'] for r in mine]):.2f} | "
                         f"{np.median([r['to_via_m'] for r in mine]):.2f} |")
    (args.out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
