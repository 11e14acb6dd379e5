"""The navigation benchmark: every controller on the seeded test sets of two_rooms and the restaurant.

Runs ``python -m sacnav.evaluate controller=all`` for each world and scenario into one output
directory (each world with its own policy: the static-world policy in two_rooms, the transferred
one in the restaurant), then prints the summary and the paired comparisons from the merged
``episodes.csv``, so the tables can be regenerated from the CSV alone with ``--tabulate``.

    python benchmarks/navigation.py --two-rooms-checkpoint RUN/checkpoints/best.pt \\
        --restaurant-checkpoint TRANSFER_RUN/checkpoints/best.pt --episodes 100
    python benchmarks/navigation.py --tabulate          # tables from an existing --out
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sacnav.navigation.evaluation import comparison_table, summary_table  # noqa: E402
from sacnav.navigation.metrics import EpisodeRecord, paired_success, summarize, summary_json  # noqa: E402

SCENARIOS = ("standard", "long_range")


def run(world: str, checkpoint: str, scenario: str, args) -> None:
    cmd = [sys.executable, "-m", "sacnav.evaluate", "controller=all", f"checkpoint={checkpoint}", f"env={world}",
           f"scenario={scenario}", f"episodes={args.episodes}", f"out={args.out}", "figure_episodes=3"]
    print(" ".join(cmd[1:]), flush=True)
    subprocess.run(cmd, cwd=ROOT, check=True)


def tabulate(out: Path) -> str:
    with (out / "episodes.csv").open() as f:
        records = [EpisodeRecord.from_row(r) for r in csv.DictReader(f)]
    groups: dict[tuple[str, str], dict[str, list[EpisodeRecord]]] = defaultdict(lambda: defaultdict(list))
    for r in records:
        groups[(r.world, r.scenario)][r.controller].append(r)
    parts = []
    for (world, scenario), by_controller in sorted(groups.items()):
        summary = {name: summary_json(summarize(rs)) for name, rs in by_controller.items()}
        names = list(by_controller)
        pairs = [paired_success(by_controller[a], by_controller[b]) for i, a in enumerate(names) for b in names[i + 1:]]
        parts.append(summary_table(summary, world, scenario) + "\n\nPaired success:\n\n" + comparison_table(pairs))
    return "\n\n".join(parts)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--two-rooms-checkpoint", help="policy for two_rooms (e.g. an action_freq_5hz run)")
    parser.add_argument("--restaurant-checkpoint", help="policy for the restaurant (e.g. a transfer_restaurant run)")
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--scenarios", nargs="+", default=list(SCENARIOS), choices=SCENARIOS)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "navigation")
    parser.add_argument("--tabulate", action="store_true", help="only print the tables of an existing --out")
    args = parser.parse_args()
    if not args.tabulate:
        worlds = [("two_rooms", args.two_rooms_checkpoint), ("restaurant", args.restaurant_checkpoint)]
        if not any(ckpt for _, ckpt in worlds):
            parser.error("give --two-rooms-checkpoint and/or --restaurant-checkpoint (or --tabulate)")
        for world, checkpoint in worlds:
            if checkpoint:
                for scenario in args.scenarios:
                    run(world, checkpoint, scenario, args)
    print(tabulate(args.out))


if __name__ == "__main__":
    main()
