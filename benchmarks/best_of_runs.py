"""The best run of each group by its validation score, on the test sets: what training k runs and
deploying the one that scores best on validation episodes gives, against a reference controller.

A selection bench (``select:`` in conf/study/navigator.yaml) already chose each run's checkpoint by
its deployed success on validation episodes (selection.csv) and ran that checkpoint on the test
sets (summary.json, episodes.csv). Here each group of runs keeps the run whose chosen checkpoint
scored best on validation (ties: the higher validation SPL, then the lower seed), never looking at
the test sets; the groups are disjoint, so each is one replicate of the procedure:

    python benchmarks/best_of_runs.py bench_smooth_select_via05_mapped --groups 0,1,2 3,4,5 6,7,8

A claim that deploys another's choices under another controller (``chosen_by:``) keeps the same
runs, ranked by the selecting claim's validation scores (``--controller sac_astar_shield``).

Per group: the run kept, its test success and collisions per set, McNemar against the reference on
the same episodes; across groups: the mean difference with a Student-t 95 % interval.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path


def chosen_validation(folder: Path) -> tuple[float, float]:
    """(validation success, validation SPL) of the checkpoint a selection bench chose for a run."""
    path = folder / "selection.csv"
    if not path.exists():
        raise SystemExit(f"{path} missing: {folder.parent.name} is not a selection bench (select:) or has not run")
    rows = [r for r in csv.DictReader(path.open(newline="")) if r["chosen"] == "1"]
    if len(rows) != 1:
        raise SystemExit(f"{path}: {len(rows)} rows marked chosen, expected 1")
    return float(rows[0]["success_rate"]), float(rows[0]["spl"])


def summary_metrics(folder: Path, controller: str) -> dict[str, dict[str, float]]:
    """Scenario -> {metric: value} of ``controller`` in an evaluation folder's summary.json."""
    rows = json.loads((folder / "summary.json").read_text())
    return {r["scenario"]: {k: v["value"] for k, v in r["metrics"].items()}
            for r in rows if r["controller"] == controller}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("claim", help="a selection bench of the navigator study")
    parser.add_argument("--groups", nargs="+", required=True, help="disjoint groups of seeds, each as 0,1,2")
    parser.add_argument("--results", type=Path, default=Path("results"))
    parser.add_argument("--controller", default="sac_astar")
    parser.add_argument("--reference", default="dwa_astar")
    parser.add_argument("--validation", type=Path, help="score the kept runs on benchmarks/more_validation.py's "
                        "episodes in this folder (its --out; the reference driven there too) instead of the test sets")
    args = parser.parse_args()

    from sacnav.study.report import episode_success, mcnemar
    from sacnav.study.spec import load_study
    from sacnav.study.stats import paired_difference

    study = load_study("navigator")
    claim = study.claims.get(args.claim)
    if claim is None or (claim.select is None and not claim.chosen_by):
        raise SystemExit(f"{args.claim!r} is not a selection bench of the navigator study (a claim with select: "
                         f"or chosen_by:)")
    groups = [[int(s) for s in g.split(",")] for g in args.groups]
    flat = [s for g in groups for s in g]
    if len(set(flat)) != len(flat):
        raise SystemExit(f"--groups {' '.join(args.groups)}: a seed is in two groups; replicates must be disjoint")
    if missing := sorted(set(flat) - set(claim.seeds)):
        raise SystemExit(f"--groups names seed(s) {missing} that {args.claim} does not run (its seeds: {claim.seeds})")
    base = args.results / study.name / args.claim
    # A claim deploying another's choices is ranked by that claim's validation scores.
    ranking = args.results / study.name / (claim.chosen_by or claim.key)
    ref_dir = args.results / study.name / (claim.references_from or claim.key) / "references"
    scenarios = claim.scenarios
    if args.validation is not None:  # the episodes more_validation.py drove, none of which chose
        base, ref_dir = args.validation / args.claim, args.validation / args.reference
        scenarios = sorted({k[1] for k in episode_success(ref_dir)})
    ref, ref_eps = summary_metrics(ref_dir, args.reference), episode_success(ref_dir)

    diffs: dict[str, list[float]] = {s: [] for s in scenarios}
    print(f"{args.claim}: the best run of each group by validation success ({args.controller}), "
          f"against {args.reference}")
    for group in groups:
        scores = {s: chosen_validation(ranking / f"seed{s}") for s in group}
        kept = max(group, key=lambda s: (*scores[s], -s))
        folder = base / f"seed{kept}"
        metrics, eps = summary_metrics(folder, args.controller), episode_success(folder)
        line = [f"group {','.join(map(str, group))}: seed {kept} (validation "
                + ", ".join(f"{s} {scores[s][0]:.2f}" for s in group) + ")"]
        for scenario in scenarios:
            m = metrics[scenario]
            test = mcnemar(eps[(args.controller, scenario)], ref_eps[(args.reference, scenario)])
            diffs[scenario].append(m["success_rate"] - ref[scenario]["success_rate"])
            line.append(f"{scenario} {m['success_rate']:.2f} (collisions {m['collision_rate']:.2f}; "
                        f"{test['only_a']}:{test['only_b']} discordant, p = {test['p_value']:.2g})")
        print("  " + "; ".join(line))
    for scenario in scenarios:
        r = ref[scenario]
        d = paired_difference(diffs[scenario]) if len(groups) > 1 else None
        interval = f"{d.value:+.2f} [{d.low:+.2f}, {d.high:+.2f}]" if d else f"{diffs[scenario][0]:+.2f}"
        print(f"  {scenario}: kept - {args.reference} ({r['success_rate']:.2f}, collisions "
              f"{r['collision_rate']:.2f}) {interval} over {len(groups)} groups")


if __name__ == "__main__":
    main()
