"""Which of a list of test-set episodes each seed of a study bench fails, from its episodes.csv.

The tight passages of docs/benchmarks.md are long-range episodes 9, 59, 74, 82, 98 and standard
83, 99 (the layouts ``benchmarks/shut_gaps.py`` finds shut at the navigator's margin, where the
good deployed policies fail); this counts how many of them each seed's policy fails, per claim:

    python benchmarks/listed_failures.py bench_smooth_tight_select_via05_mapped bench_smooth_select_via05_mapped
"""

from __future__ import annotations

import argparse
from pathlib import Path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("claims", nargs="+", help="bench claim folders under --results/navigator")
    parser.add_argument("--results", type=Path, default=Path("results"))
    parser.add_argument("--controller", default="sac_astar")
    parser.add_argument("--long-range", default="9,59,74,82,98", help="episode indices of the long_range set")
    parser.add_argument("--standard", default="83,99", help="episode indices of the standard set")
    args = parser.parse_args()

    from sacnav.study.report import episode_success

    listed = {"long_range": [int(i) for i in args.long_range.split(",") if i],
              "standard": [int(i) for i in args.standard.split(",") if i]}
    n_listed = sum(map(len, listed.values()))
    for claim in args.claims:
        folders = sorted((args.results / "navigator" / claim).glob("seed*"), key=lambda p: int(p.name[4:]))
        if not folders:
            raise SystemExit(f"no seed folders under {args.results / 'navigator' / claim}")
        total = 0
        for folder in folders:
            success = episode_success(folder)
            failed = []
            for scenario, indices in listed.items():
                ran = success.get((args.controller, scenario))
                if ran is None:
                    raise SystemExit(f"{folder}: no {args.controller} episodes of {scenario}")
                failed += [f"{scenario} {i}" for i in indices if not ran[i]]
            total += len(failed)
            print(f"{claim} {folder.name}: {len(failed)} of {n_listed} failed {failed}")
        print(f"{claim}: {total} of {n_listed * len(folders)} listed episodes failed over {len(folders)} seeds")


if __name__ == "__main__":
    main()
