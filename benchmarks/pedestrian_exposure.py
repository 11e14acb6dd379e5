"""How often people walk into each navigator, per episode and per second of driving.

Reads the committed ``episodes.csv`` of restaurant benchmark claims (``results/navigator/<claim>/``,
every seed, and the claim's ``references/`` rows of the classic controllers) and splits each
controller's pedestrian collisions into those the robot drove into (``pedestrian_contacts_active``
> 0) and those where a person walked into it. Walked-into collisions per episode are the product
of the time an episode lasts (exposure) and the rate per second of driving, so the table says
which of the two makes a navigator worse than another. No simulation is run.

    python benchmarks/pedestrian_exposure.py bench_restaurant_thesis_via05 \\
        bench_restaurant_thesis_shield_via05 bench_restaurant_thesis_hybrid_via05
"""

from __future__ import annotations

import argparse
import csv
import statistics
from collections import defaultdict
from pathlib import Path


def rows_of(claim_dir: Path) -> dict[str, list[dict[str, str]]]:
    """Episode rows by ``<controller>`` (references) or ``<claim>:<controller>`` (the claim's own)."""
    by: dict[str, list[dict[str, str]]] = defaultdict(list)
    files = sorted(claim_dir.glob("seed*/episodes.csv"))
    if not files:
        raise SystemExit(f"no seed*/episodes.csv under {claim_dir}: is the claim name right?")
    for path in files:
        for row in csv.DictReader(path.open()):
            if row["controller"] != "sac":  # the policy without a planner is not a navigator here
                by[f"{claim_dir.name}:{row['controller']}"].append(row)
    refs = claim_dir / "references" / "episodes.csv"
    if refs.exists():
        for row in csv.DictReader(refs.open()):
            by[row["controller"]].append(row)
    return by


def exposure(rows: list[dict[str, str]]) -> dict[str, float]:
    """Per-episode and per-second pedestrian collision figures of one controller's episodes."""
    n = len(rows)
    ped = [r for r in rows if r["outcome"] == "collision_pedestrian"]
    active = sum(int(r["pedestrian_contacts_active"]) > 0 for r in ped)
    seconds = sum(float(r["time"]) for r in rows)
    successes = [r for r in rows if r["outcome"] == "success"]
    return {
        "episodes": n,
        "success": len(successes) / n,
        "mean_time_s": seconds / n,
        "speed_mps": statistics.median(float(r["path_length"]) / float(r["time"]) for r in successes),
        "ped_per_episode": len(ped) / n,
        "driven_into_per_episode": active / n,
        "walked_into_per_episode": (len(ped) - active) / n,
        "walked_into_per_100s": 100 * (len(ped) - active) / seconds,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("claims", nargs="+", help="restaurant benchmark claims in results/navigator/")
    parser.add_argument("--results", type=Path, default=Path("results/navigator"))
    args = parser.parse_args()
    table: dict[str, list[dict[str, str]]] = {}
    for claim in args.claims:
        for name, rows in rows_of(args.results / claim).items():
            table.setdefault(name, rows)  # references shared by several claims count once
    print("| navigator | episodes | success | mean episode time (s) | median speed on successes (m/s) "
          "| pedestrian collisions / episode | driven into / episode | walked into / episode "
          "| walked into / 100 s driven |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, rows in table.items():
        e = exposure(rows)
        print(f"| {name} | {e['episodes']:.0f} | {e['success']:.2f} | {e['mean_time_s']:.1f} | {e['speed_mps']:.3f} "
              f"| {e['ped_per_episode']:.3f} | {e['driven_into_per_episode']:.3f} "
              f"| {e['walked_into_per_episode']:.3f} | {e['walked_into_per_100s']:.2f} |")


if __name__ == "__main__":
    main()
