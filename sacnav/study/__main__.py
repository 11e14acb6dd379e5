"""Run a study and write its report: ``python -m sacnav.study thesis``.

    python -m sacnav.study thesis                      # every missing run, then the report
    python -m sacnav.study thesis --claims 3,4 --seeds 0-2
    python -m sacnav.study thesis --dry-run            # what would run, with the estimated time
    python -m sacnav.study thesis --report-only        # docs/reproduction.md from results/ alone
    python -m sacnav.study navigator --claims bench_thesis_hybrid_via05 --verify   # rows still this code's?
    python -m sacnav.study navigator --verify --dry-run   # what --verify would re-run, and how long
    python -m sacnav.study thesis --launcher submitit_slurm -- hydra.launcher.partition=gpu

Complete runs are skipped and never redone, so the study can be carried forward over several
sittings and machines; partial ones continue from their last checkpoint. Extra arguments after
``--`` go to every Hydra multirun (e.g. launcher options). ``--verify`` runs nothing new: it
re-runs some episodes of each complete evaluation and says whether the committed rows are still
what this code gives (:mod:`sacnav.study.verify`). Exit codes: 0 done, 2 bad input, 1 a run failed
(or, with ``--verify``, a row differs).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sacnav.config import ConfigError
from sacnav.errors import fail
from sacnav.study.spec import Claim, Study, load_study, parse_selection

DEFAULT_RESULTS = Path("results")


def _claim_seeds(claim: Claim, seeds: list[int]) -> list[int]:
    """The selected seeds this claim runs (a claim may name fewer than the study)."""
    return [s for s in seeds if s in claim.seeds]


def _statuses(results: Path, study: Study, claim: Claim, seeds: list[int]):
    from sacnav.study.runs import run_status

    return [run_status(results, study, claim, arm, seed) for arm in claim.own_arms
            for seed in _claim_seeds(claim, seeds)]


def _hours(seconds: float) -> str:
    return f"{seconds / 3600:.1f} h" if seconds >= 3600 else f"{seconds / 60:.0f} min"


def plan(results: Path, study: Study, claims: list[str], seeds: list[int], jobs: int) -> list[str]:
    """Lines describing what would run and how long it would take."""
    from sacnav.study.evaluation import estimated_evaluation_seconds, evaluation_status, recorded_rates, sharing_claims
    from sacnav.study.runs import estimated_run_seconds, makespan

    lines, total, wall = [], 0.0, 0.0
    unestimated: set[str] = set()
    rates = recorded_rates(results, study)
    priced: set = set()  # validation scores one claim will make and another copy, priced once
    for key in claims:
        claim = study.claims[key]
        if claim.kind == "evaluate":
            evals = [s for s in evaluation_status(results, study, claim, _claim_seeds(claim, seeds))
                     if s.state != "complete"]
            seconds, unknown = 0.0, set[str]()
            shared, shared_confirm = sharing_claims(results, study, claim) if claim.select else ([], [])
            for s in evals:
                t, missing_rates = estimated_evaluation_seconds(claim, s, rates, shared, shared_confirm, priced)
                seconds, unknown = seconds + t, unknown | set(missing_rates)
            total, wall = total + seconds, wall + seconds / jobs  # one evaluation at a time, jobs workers
            unestimated |= unknown
            untimed = ", ".join(sorted(unknown))
            if not evals:
                time = ""
            elif unknown and not seconds:
                time = f"; time not estimated (no recorded time for {untimed})"
            else:
                time = f"; about {_hours(seconds)} of compute" + (f" (not counted: {untimed}, no recorded time)"
                                                                  if unknown else "")
            lines.append(f"{key}: {len(evals)} evaluation(s) to run: "
                         f"{', '.join(f'{s.label} ({s.state})' for s in evals) or 'none'}{time}")
            continue
        statuses = _statuses(results, study, claim, seeds)
        todo = [s for s in statuses if s.state != "complete"]
        per_run = estimated_run_seconds(results, study, claim, statuses)
        seconds = sum(per_run)
        total += seconds
        wall += makespan(per_run, jobs)  # claims run one after the other
        lines.append(f"{key}: {len(statuses) - len(todo)} of {len(statuses)} runs complete; "
                     f"to run: {len(todo)} x {claim.budget} steps, about {_hours(seconds)} of compute")
        lines += [f"  {s.label} ({s.state}{f', evaluated to step {s.last_eval_step}' if s.last_eval_step else ''})"
                  for s in todo]
    lines.append(f"total: about {_hours(total)} of compute, {_hours(wall)} of wall time with "
                 f"{jobs} job(s) side by side"
                 + (f", plus evaluations not estimated: no evaluation in this study has recorded the time of "
                    f"{len(unestimated)} of their controller, world and test set triples (listed above)"
                    if unestimated else ""))
    return lines


def run(results: Path, study: Study, claims: list[str], seeds: list[int], launcher: str, jobs: int, threads: int,
        extra: list[str]) -> int:
    from sacnav.study.evaluation import run_evaluations
    from sacnav.study.runs import clean_partial, launch, missing_inputs, sweep_command, sweeps

    log = results / study.name / "study.log"
    for key in claims:
        claim = study.claims[key]
        if claim.kind == "evaluate":
            if run_evaluations(results, study, claim, _claim_seeds(claim, seeds), jobs, log):
                return 1
            continue
        statuses = _statuses(results, study, claim, seeds)
        for s in statuses:
            clean_partial(s)
        for arms, arm_seeds in sweeps(statuses):
            missing = missing_inputs(results, study, claim, arms, arm_seeds)
            if missing:
                print(f"{key}: skipped {', '.join(arms)} x seeds {arm_seeds}: needs "
                      f"{', '.join(map(str, missing))} (run {', '.join(sorted(set(claim.starts_from.values())))} "
                      f"first)", file=sys.stderr)
                continue
            cmd = sweep_command(study, claim, arms, arm_seeds, results, launcher, jobs, threads, extra)
            print(f"{key}: training {', '.join(arms)} x seeds {arm_seeds} (log: {log})", flush=True)
            if launch(cmd, log):
                print(f"{key}: a run failed; see {log}", file=sys.stderr)
                return 1
    return 0


def verify(results: Path, study: Study, claims: list[str], seeds: list[int], first: int, jobs: int) -> int:
    """Print each evaluation's verification; 1 if any committed row is not what this code gives."""
    from sacnav.study.verify import verify_claim

    log = results / study.name / "verify.log"
    differ = 0
    for key in claims:
        claim = study.claims[key]
        if claim.kind != "evaluate":
            continue
        for check in verify_claim(results, study, claim, _claim_seeds(claim, seeds), first, jobs, log):
            print(check.line(), flush=True)
            differ += bool(check.differences)
    if differ:
        print(f"{differ} evaluation(s) differ from this code or could not be re-run (see above); delete the "
              "folders that differ and run their claims again", file=sys.stderr)
    return int(differ > 0)


def verify_dry_run(results: Path, study: Study, claims: list[str], seeds: list[int], first: int) -> list[str]:
    """What ``--verify`` would re-run, per evaluation folder and scenario, and in all."""
    from sacnav.study.evaluation import recorded_rates
    from sacnav.study.verify import verify_plan

    lines, episodes, steps, folders, seconds, unknown, timed = [], 0, 0, 0, 0.0, 0, 0
    rates = recorded_rates(results, study)
    for key in claims:
        claim = study.claims[key]
        if claim.kind != "evaluate":
            continue
        for check, n, t in verify_plan(results, study, claim, _claim_seeds(claim, seeds), first, rates):
            where = f"recorded at {check.recorded_at}" if check.recorded_at else "no commit recorded"
            time = "time not estimated" if t is None else f"about {_hours(t)}"
            lines.append(f"{check.label} {check.scenario}: {len(check.episodes)} episode(s), {n:,} controller "
                         f"steps to re-run ({where}; {time})")
            episodes, steps, folders = episodes + len(check.episodes), steps + n, folders + 1
            if n:
                seconds, unknown, timed = seconds + (t or 0.0), unknown + (t is None), timed + (t is not None)
    if unknown and not timed:
        time = "time not estimated (none of them has a recorded time)"
    else:
        time = f"about {_hours(seconds)} of compute" + (
            f", not counting {unknown} evaluation(s) and scenario(s) with no recorded time" if unknown else "")
    lines.append(f"total: {episodes:,} episode(s) over {folders} evaluation(s) and scenario(s), {steps:,} "
                 f"controller steps, as the committed rows took them; {time}")
    return lines


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    extra: list[str] = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    parser = argparse.ArgumentParser(prog="python -m sacnav.study", description=__doc__.splitlines()[0])
    parser.add_argument("study", help="a study in conf/study/, e.g. thesis")
    parser.add_argument("--claims", help="claims to run, e.g. 3,4 (default: all, in the study's order)")
    parser.add_argument("--seeds", help="seeds, e.g. 0-2 or 0,3 (default: the study's)")
    parser.add_argument("--results", type=Path, default=DEFAULT_RESULTS, help="results root (default: results)")
    parser.add_argument("--report", type=Path, help="report to write (default: the study's report, e.g. "
                        "docs/reproduction.md for thesis)")
    parser.add_argument("--launcher", default="joblib", help="Hydra launcher (joblib, basic, submitit_local, "
                        "submitit_slurm, ray)")
    parser.add_argument("--jobs", type=int, default=2, help="runs side by side (joblib; default 2)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads per run (default 1)")
    parser.add_argument("--dry-run", action="store_true",
                        help="list what would run, with the estimated time (with --verify: what it would re-run)")
    parser.add_argument("--report-only", action="store_true", help="only rebuild the report from results")
    parser.add_argument("--verify", type=int, nargs="?", const=3, metavar="FIRST",
                        help="re-run each complete evaluation's failed episodes and its first FIRST (default 3) "
                             "and compare with the committed rows; runs and writes nothing else")
    args = parser.parse_args(argv)
    try:
        if args.jobs < 1 or args.threads < 1:
            raise ConfigError(f"--jobs and --threads must be >= 1, got {args.jobs} and {args.threads}")
        if args.verify is not None and args.verify < 0:
            raise ConfigError(f"--verify takes the number of first episodes to re-run (>= 0), got {args.verify}")
        study = load_study(args.study)
        order = [k for k in study.order] + [k for k in study.claims if k not in study.order]
        claims = parse_selection(args.claims, order, "claims")
        seeds = parse_selection(args.seeds, study.seeds, "seeds")
    except ConfigError as err:
        fail("sacnav.study", err)
    if args.dry_run and args.verify is not None:
        print("\n".join(verify_dry_run(args.results, study, claims, seeds, args.verify)))
        return 0
    if args.dry_run:
        print("\n".join(plan(args.results, study, claims, seeds, args.jobs)))
        return 0
    if args.verify is not None:
        return verify(args.results, study, claims, seeds, args.verify, args.jobs)
    code = 0
    if not args.report_only:
        code = run(args.results, study, claims, seeds, args.launcher, args.jobs, args.threads, extra)
    from sacnav.study.report import write_report

    path = write_report(args.results, study, args.report or Path(study.report))
    print(f"report: {path}")
    return code


if __name__ == "__main__":
    sys.exit(main())
