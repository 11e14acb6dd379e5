"""sac_astar's success against the spacing of its A* via-points (the thesis: 4 m).

Runs ``sacnav.evaluate`` with ``sac_astar`` (and, once per spacing, the reference controllers,
which follow the path itself and use the spacing only to decide when to replan) on the seeded
test set for each policy and each ``navigator.via_spacing``, and prints one markdown row per
(controller, policy, spacing) with success, collision and timeout rates and their Wilson 95 %
intervals; ``--csv`` also writes them. ``--lookaheads`` sweeps carrot following too
(``navigator.lookahead``; 0 is the thesis's via-points, the spacing then only sets how often A*
runs again), ``--reach-radius`` sets when a via-point counts as reached.

    python benchmarks/via_spacing.py results/thesis/claim3/action_freq_5hz/seed{0,1,2}/actor.npz \\
        --spacings 0.75,1,1.5,2,4 --scenario long_range --episodes 100 --workers 2 --csv via_spacing.csv
    python benchmarks/via_spacing.py policies/thesis_5hz_two_rooms.npz --spacings 1 --lookaheads 0.5,1
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import tempfile
from pathlib import Path

RATES = ("success_rate", "collision_rate", "timeout_rate")


def _rate(summary: dict, key: str) -> str:
    m = summary[key]
    return f"{m['value']:.2f} [{m['low']:.2f}, {m['high']:.2f}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoints", nargs="+", help="policies (.pt, .npz or .onnx)")
    parser.add_argument("--spacings", default="1,2,4", help="comma-separated via-point spacings (m)")
    parser.add_argument("--lookaheads", default="0", help="comma-separated carrot distances (m); 0: via-points")
    parser.add_argument("--reach-radius", type=float, default=None, help="m (default: NavigatorConfig's)")
    parser.add_argument("--scenario", default="long_range")
    parser.add_argument("--world", default="two_rooms")
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--references", default="", help="comma-separated reference controllers, e.g. dwa_astar")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--csv", type=Path, default=None)
    args = parser.parse_args()
    try:
        spacings = [float(s) for s in args.spacings.split(",")]
        lookaheads = [float(s) for s in args.lookaheads.split(",")]
    except ValueError:
        parser.error(f"--spacings and --lookaheads must be comma-separated numbers (m), got {args.spacings!r} "
                     f"and {args.lookaheads!r}")

    from sacnav.navigation.evaluation import EvaluateConfig, evaluate
    from sacnav.navigation.navigator import NavigatorConfig

    jobs_policy = [("sac_astar", c) for c in args.checkpoints]
    references = [(r, None) for r in args.references.split(",") if r]
    rows = []
    extra = {} if args.reach_radius is None else {"reach_radius": args.reach_radius}
    print("| controller | policy | via spacing (m) | lookahead (m) | success | collision | timeout |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for spacing in spacings:
            # The references follow the A* path themselves, so they run once per spacing in via-point
            # mode (lookahead 0): carrot following would only change when they replan.
            runs = [(c, p, 0.0) for c, p in references] + [(c, p, la) for la in lookaheads for c, p in jobs_policy]
            for controller, checkpoint, lookahead in runs:
                navigator = NavigatorConfig(via_spacing=spacing, lookahead=lookahead, **extra)
                config = EvaluateConfig(controller=controller, episodes=args.episodes, scenario=args.scenario,
                                        checkpoint=checkpoint, out=tmp, figures=False, workers=args.workers,
                                        navigator=navigator)
                with contextlib.redirect_stdout(io.StringIO()):  # evaluate() prints its own tables
                    summary = evaluate(config, {"world": args.world}, progress=False)["summary"][controller]
                row = {"controller": controller, "policy": checkpoint or "-", "via_spacing": spacing,
                       "lookahead": lookahead, "reach_radius": navigator.reach_radius,
                       "scenario": args.scenario, "episodes": args.episodes,
                       **{k: summary[k]["value"] for k in RATES}}
                rows.append(row)
                print(f"| {controller} | {row['policy']} | {spacing:g} | {lookahead:g} | "
                      + " | ".join(_rate(summary, k) for k in RATES) + " |", flush=True)
    if args.csv:
        with args.csv.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)


if __name__ == "__main__":
    main()
