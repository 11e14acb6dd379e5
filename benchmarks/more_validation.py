"""Benchmark claims' deployed policies on more validation episodes than their selection saw.

A 1-4 % failure rate is beyond a 100-episode test set: 0.97 and 0.99 differ by two episodes. This
drives each claim's policy for each seed (the checkpoint its selection chose, or the run's
``actor.npz`` for a claim without ``select:``) on the validation sequence *continued* past the
episodes the selection scored (episodes 50 .. 50 + N - 1 of the sequence from 3,000,000, under the
claim's own deployment overrides), so no episode that chose a checkpoint counts, and no test set
is touched. The first claim is the reference; each other is compared with it seed by seed on
the same episodes (exact McNemar) and across seeds (paired t over the per-seed differences).
``--reference dwa_astar`` also drives a classic controller once on the same episodes (the claims
must share their deployment overrides) and sets every claim against it the same way:

    python benchmarks/more_validation.py bench_smooth_start_via05_mapped \\
        bench_smooth_finetune_low_lr_select_via05_mapped --seeds 0,1,2 --episodes 400 --out DIR \\
        --reference dwa_astar

Evaluations already in ``DIR/<claim>/seed<k>`` (a summary.json) are reused, so an interrupted
call goes on where it stopped. Writes ``DIR/more_validation.csv`` (one row per claim and seed).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sacnav.study.evaluation import continued_command, policy_file  # noqa: E402
from sacnav.study.report import episode_success, mcnemar  # noqa: E402
from sacnav.study.spec import Claim, Selection, Study, load_study  # noqa: E402
from sacnav.study.stats import paired_difference  # noqa: E402


def validation_command(claim: Claim, actor: Path | None, out: Path, first: int, episodes: int, workers: int,
                       controller: str | None = None) -> list[str]:
    """``sacnav.evaluate`` on validation episodes ``first`` .. ``first + episodes - 1`` of the
    claim's selection sequence (its defaults where the claim does not select), driven by the
    selection's controller with ``actor``, or by a classic ``controller`` (no ``actor``): the
    study's own selection command, continued."""
    if claim.critic:
        raise SystemExit(f"{claim.key} chooses its commands with critics ({claim.critic}); not supported here")
    if (actor is None) == (controller is None):
        raise ValueError("pass an actor (the claim's policy) or a classic controller, one of the two")
    view = dataclasses.replace(claim, select=validation_selection(claim))
    if actor is None:
        # The claim's filter and recovery settings are its policy's, not the classic reference's.
        view = dataclasses.replace(view, select=dataclasses.replace(view.select, controller=controller),
                                   controller_overrides=[])
    cmd = continued_command(view, Path("."), actor or Path("."), out, workers, first, episodes)
    return cmd if actor is not None else [c for c in cmd if not c.startswith("checkpoint=")]


def evaluated(cmd: list[str], out: Path, controller: str, scenario: str, episodes: int) -> dict[int, bool]:
    """Success per episode of ``controller`` in ``out``, running ``cmd`` first if ``out`` holds no
    result yet."""
    if not (out / "summary.json").exists():
        out.mkdir(parents=True, exist_ok=True)
        with (out / "evaluate.log").open("w") as log:
            subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
    success = episode_success(out).get((controller, scenario), {})
    if len(success) != episodes:
        raise SystemExit(f"{out}: {len(success)} episodes recorded, expected {episodes}")
    return success


def run(study: Study, results: Path, key: str, seed: int, out: Path, first: int, episodes: int,
        workers: int) -> dict[int, bool]:
    """Success per validation episode of claim ``key``'s policy for ``seed`` (evaluating it if
    ``out`` holds no result yet)."""
    claim = study.claims[key]
    if claim.kind != "evaluate" or claim.ensemble is not None:
        raise SystemExit(f"{key} is not a single-policy benchmark claim")
    actor = policy_file(results, study, claim, seed)
    if not actor.exists() and not (out / "summary.json").exists():
        raise SystemExit(f"{actor} missing: run {key} seed {seed} first")
    s = validation_selection(claim)
    return evaluated(validation_command(claim, actor, out, first, episodes, workers), out, s.controller,
                     s.scenario, episodes)


def validation_selection(claim: Claim) -> Selection:
    """The claim's selection, or for a claim that does not select the default one (long-range
    episodes from 3,000,000) driven by its own controller: ``sac_astar`` where the claim has it,
    else its only one (e.g. ``sac_astar_shield`` for a ``chosen_by`` claim in the hybrid)."""
    if claim.select is not None:
        return claim.select
    s = Selection()
    if s.controller in claim.controllers:
        return s
    if len(claim.controllers) == 1:
        return dataclasses.replace(s, controller=claim.controllers[0])
    raise SystemExit(f"{claim.key} drives {claim.controllers}; expected sac_astar or a single controller")


def validation_sequence(claim: Claim) -> tuple[str, int]:
    """(scenario, first reset seed) of the claim's validation episodes."""
    s = validation_selection(claim)
    return s.scenario, s.seed


def compare(name: str, ref: str, success: dict, ref_success: dict, seeds: list[int]) -> str:
    """``name - ref`` in success: per seed the discordant episodes (exact McNemar), across seeds
    the paired t interval of the per-seed differences."""
    diffs, discordant = [], []
    for s in seeds:
        m = mcnemar(success[s], ref_success[s])
        diffs.append((m["only_a"] - m["only_b"]) / m["episodes"])
        discordant.append(f"{m['only_a']}:{m['only_b']} p={m['p_value']:.2f}")
    d = str(paired_difference(diffs)) if len(diffs) >= 2 else f"{diffs[0]:+.3f}"
    return f"  {name} - {ref}: {d} (paired t over seeds); per seed discordant {', '.join(discordant)}"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("claims", nargs="+", help="benchmark claims; the first is the reference")
    p.add_argument("--study", default="navigator")
    p.add_argument("--results", type=Path, default=ROOT / "results")
    p.add_argument("--seeds", default="0,1,2")
    p.add_argument("--episodes", type=int, default=400)
    p.add_argument("--first", type=int, default=50, help="first episode index (the selection scores 0 .. 49)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--reference", help="a classic controller (e.g. dwa_astar) driven on the same episodes")
    p.add_argument("--out", type=Path, required=True)
    a = p.parse_args()
    study = load_study(a.study)
    unknown = [k for k in a.claims if k not in study.claims]
    if unknown:
        raise SystemExit(f"unknown claims {unknown} in study {a.study}")
    seeds = [int(s) for s in a.seeds.split(",")]
    claims = [study.claims[k] for k in a.claims]
    if a.reference and len({(tuple(c.overrides), validation_sequence(c)) for c in claims}) > 1:
        raise SystemExit("--reference needs claims with the same navigator overrides and validation episodes")
    success = {(k, s): run(study, a.results, k, s, a.out / k / f"seed{s}", a.first, a.episodes, a.workers)
               for k in a.claims for s in seeds}
    rows = []
    for k in a.claims:
        for s in seeds:
            ok = success[(k, s)]
            rows.append({"claim": k, "seed": s, "episodes": len(ok), "success_rate": sum(ok.values()) / len(ok)})
    print(f"validation episodes {a.first}-{a.first + a.episodes - 1} per seed, seeds {seeds}")
    for k in a.claims:
        rates = " / ".join(f"{r['success_rate']:.3f}" for r in rows if r["claim"] == k)
        fails = sum(r["episodes"] - round(r["success_rate"] * r["episodes"]) for r in rows if r["claim"] == k)
        print(f"  {k}: {rates} ({fails} failures in {len(seeds) * a.episodes})")
    by_claim = {k: {s: success[(k, s)] for s in seeds} for k in a.claims}
    if a.reference:
        scenario, _ = validation_sequence(claims[0])
        ref_ok = evaluated(validation_command(claims[0], None, a.out / a.reference, a.first, a.episodes, a.workers,
                                              a.reference), a.out / a.reference, a.reference, scenario, a.episodes)
        rows.append({"claim": a.reference, "seed": "", "episodes": a.episodes,
                     "success_rate": sum(ref_ok.values()) / a.episodes})
        print(f"  {a.reference}: {rows[-1]['success_rate']:.3f} ({a.episodes - sum(ref_ok.values())} failures)")
        for k in a.claims:
            print(compare(k, a.reference, by_claim[k], {s: ref_ok for s in seeds}, seeds))
    for k in a.claims[1:]:
        print(compare(k, a.claims[0], by_claim[k], by_claim[a.claims[0]], seeds))
    with (a.out / "more_validation.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
