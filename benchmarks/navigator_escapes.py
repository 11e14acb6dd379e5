"""Where the via-point navigator itself fails: plans that leave the building, and plans that fail.

Runs one controller (default ``dwa_astar``, which needs no policy) on a seeded test set of
``sacnav.evaluate`` and prints, per episode, its outcome, how many of the via-points handed out
lay outside the world's walls (A* routing through a stretch of outer wall the lidar has not seen,
unknown cells being free), how many A* calls found no path and how many paths were found only
with ``navigator.relaxed_margin``. ``--bounds`` and ``--relaxed-margin`` turn on the navigator's
two options against these (docs/evaluation.md), so the same episodes can be run with and without.

    python benchmarks/navigator_escapes.py --scenario long_range --episodes 100
    python benchmarks/navigator_escapes.py --scenario long_range --episodes 100 --bounds 0,0,12,6 \\
        --relaxed-margin 0 --only 9,59,74,82

Writes ``episodes.csv`` and ``summary.md`` under ``--out``.
"""

from __future__ import annotations

import argparse
import csv
from collections import Counter
from pathlib import Path

import numpy as np
from episode_args import add_test_set_arguments


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--controller", default="dwa_astar")
    parser.add_argument("--checkpoint", default=None, help="a policy, for the SAC controllers")
    add_test_set_arguments(parser)
    parser.add_argument("--bounds", default="", help="x_min,y_min,x_max,y_max (m): navigator.bounds")
    parser.add_argument("--relaxed-margin", type=float, default=None, help="m, navigator.relaxed_margin")
    parser.add_argument("--only", default="", help="comma-separated test-set indices to run (default: all)")
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/navigator_escapes"))
    args = parser.parse_args()

    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import make_controller
    from sacnav.navigation.evaluation import evaluation_env_config, run_episode
    from sacnav.navigation.navigator import NavigatorConfig
    from sacnav.navigation.scenarios import make_test_set, reference_length
    from sacnav.policy import load_policy

    policy = load_policy(args.checkpoint) if args.checkpoint else None
    env_config = evaluation_env_config({"world": args.world}, policy)
    env = SkidSteerNavEnv(config=env_config)
    bounds = tuple(float(v) for v in args.bounds.split(",")) if args.bounds else None
    navigator = NavigatorConfig(via_spacing=args.via_spacing, reach_radius=args.reach_radius, bounds=bounds,
                                relaxed_margin=args.relaxed_margin)
    controller = make_controller(args.controller, env_config, policy, navigator)
    specs = make_test_set(env, args.scenario, args.episodes, args.seed)
    if args.only:
        wanted = {int(k) for k in args.only.split(",")}
        specs = [s for s in specs if s.index in wanted]
    rows = []
    for spec in specs:
        env.reset(seed=spec.seed, options=spec.options or None)
        size = np.asarray(env.layout.size, float)
        run = run_episode(env, controller, spec, args.scenario,
                          reference_length(env.layout, env_config.robot.circumscribed_radius)[0])
        nav = controller.navigator
        assert nav is not None, f"{args.controller} has no navigator"
        handed = np.concatenate([e.via_points for e in nav.events])
        outside = int(np.sum(np.any((handed < 0) | (handed > size), axis=1)))
        rows.append({"episode": spec.index, "seed": spec.seed, "outcome": run.record.outcome,
                     "via_points": len(handed), "outside": outside, "plans": nav.replans,
                     "plan_failures": nav.plan_failures, "relaxed_plans": nav.relaxed_plans})
        print(rows[-1], flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    with (args.out / "episodes.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    outcomes = Counter(r["outcome"] for r in rows)
    leaving = [r for r in rows if r["outside"]]
    failing = [r for r in rows if r["plan_failures"]]
    relaxed = [r for r in rows if r["relaxed_plans"]]
    lines = [f"# The navigator under {args.controller}, {args.world} {args.scenario} ({len(rows)} episodes; "
             f"bounds {list(bounds) if bounds else 'none'}, relaxed margin {args.relaxed_margin})", "",
             "| outcome | episodes |", "|---|---|", *(f"| {k} | {v} |" for k, v in sorted(outcomes.items())), "",
             f"Episodes handed a via-point outside the walls: {len(leaving)} "
             f"({', '.join(str(r['episode']) + ' ' + r['outcome'] for r in leaving) or 'none'}).",
             f"Episodes with a failed A* call: {len(failing)} "
             f"({', '.join(str(r['episode']) + ' ' + r['outcome'] for r in failing) or 'none'}).",
             f"Episodes with a path found only at the relaxed margin: {len(relaxed)} "
             f"({', '.join(str(r['episode']) + ' ' + r['outcome'] for r in relaxed) or 'none'})."]
    (args.out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
