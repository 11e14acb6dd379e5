"""The report of a study, built from ``results/`` alone: ``python -m sacnav.study thesis --report-only``.

Writes ``docs/reproduction.md`` (a summary table, then per claim: the thesis's statement, learning
curves with 95 % bands over seeds against env steps, training episodes and simulated seconds, the
final metrics per arm, every contrast with its interval and verdict, the budget and the command)
and its figures beside it in ``docs/reproduction/``. Claims whose runs are not all there are listed
as pending with what is missing; their verdicts are not computed. Evaluation claims name the code
commit that wrote each of their folders (``--verify`` checks them against today's code).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from sacnav.study.evaluation import read_selection, recorded_commits
from sacnav.study.runs import run_status
from sacnav.study.spec import EVAL_METRICS, Claim, Contrast, Study
from sacnav.study.stats import (
    Difference,
    Reach,
    RunCurve,
    StudyError,
    mean_band,
    paired_difference,
    read_curve,
    seeded_values,
    speed_up,
    verdict,
    welch_difference,
)

# Metric name -> (how it reads, +1 if higher is the thesis's "better", -1 if lower is).
TRAIN_METRICS = {"final": ("final success", 1), "mean": ("success averaged over milestones", 1),
                 "spread": ("spread between milestones (steadiness)", -1),
                 "drop": ("fall between milestones (steadiness, rises not counted)", -1)}


@dataclass
class Row:
    """One line of a verdict table."""

    claim: str
    contrast: Contrast
    metric: str  # a key of TRAIN_METRICS, or of EVAL_METRICS for evaluation claims
    diff: Difference | None
    verdict: str
    note: str = ""
    scenario: str = ""  # evaluation claims: the test set


@dataclass
class ClaimResult:
    claim: Claim
    curves: dict[str, dict[int, RunCurve]] = field(default_factory=dict)  # arm -> seed -> curve
    rows: list[Row] = field(default_factory=list)
    pending: list[str] = field(default_factory=list)
    evaluations: dict[int, dict] = field(default_factory=dict)  # seed -> {"summary": ..., "pairs": ...}
    references: dict = field(default_factory=dict)
    commits: dict[str, set[str]] = field(default_factory=dict)  # evaluation folder -> short commits that wrote it


def _control_hz(run: Path) -> float:
    cfg = OmegaConf.load(run / ".hydra" / "config.yaml")
    return float(cfg.env.get("control_hz", 1.0))


def collect_training(results: Path, study: Study, claim: Claim) -> ClaimResult:
    out = ClaimResult(claim)
    for arm in claim.arms:
        curves: dict[int, RunCurve] = {}
        for seed in claim.seeds:
            # Arms of other claims or studies are read at this claim's budget (the same runs).
            status = run_status(results, study, claim, arm, seed)
            if status.state != "complete":
                out.pending.append(f"{status.label} ({status.state})")
                continue
            try:
                curves[seed] = read_curve(status.path, claim.budget, claim.milestones, _control_hz(status.path))
            except StudyError as err:
                out.pending.append(f"{status.label}: {err}")
        out.curves[arm] = curves
    for c in claim.contrasts:
        for metric in c.metrics:
            sign = TRAIN_METRICS[metric][1]
            try:
                better = seeded_values(c.better, {s: getattr(r, metric) for s, r in out.curves[c.better].items()},
                                       claim.seeds)
                worse = seeded_values(c.worse, {s: getattr(r, metric) for s, r in out.curves[c.worse].items()},
                                      claim.seeds)
            except StudyError as err:
                out.rows.append(Row(claim.key, c, metric, None, "pending", str(err)))
                continue
            # Arms whose runs of a seed start from the same weights (two fine-tunes of one policy)
            # pair by seed; independent arms compare by Welch.
            if study.same_runs(c.better, c.worse):
                d = paired_difference([b - w for b, w in zip(better, worse, strict=True)])
                note = f"paired over {len(better)} seeds, each arm's run of a seed from the same weights"
            else:
                d, note = welch_difference(better, worse), ""
            # Lower is better: shown as measured, judged negated.
            out.rows.append(Row(claim.key, c, metric, d, verdict(d if sign > 0 else d.negated(), c.direction), note))
    return out


# Per-episode values of the metrics a one-policy contrast can interval over its test episodes.
_EPISODE_METRICS = {
    "success_rate": lambda r: float(r["outcome"] == "success"),
    "collision_rate": lambda r: float(r["outcome"].startswith("collision")),
    "collision_static_rate": lambda r: float(r["outcome"] == "collision_static"),
    "timeout_rate": lambda r: float(r["outcome"] == "timeout"),
    "spl": lambda r: float(r["spl"]),
}


def _episode_values(path: Path, value: Callable[[dict[str, str]], float]) -> dict[tuple[str, str], dict[int, float]]:
    """``value`` of each row of an evaluation's episodes.csv, by (controller, scenario) and episode."""
    import csv

    out: dict[tuple[str, str], dict[int, float]] = {}
    if (path / "episodes.csv").exists():
        with (path / "episodes.csv").open(newline="") as f:
            for r in csv.DictReader(f):
                out.setdefault((r["controller"], r["scenario"]), {})[int(r["episode"])] = value(r)
    return out


def episode_success(path: Path) -> dict[tuple[str, str], dict[int, bool]]:
    """Success per episode index, by (controller, scenario), from an evaluation's episodes.csv."""
    success = _episode_values(path, _EPISODE_METRICS["success_rate"])
    return {k: {i: bool(v) for i, v in d.items()} for k, d in success.items()}


def mcnemar(a: dict[int, bool], b: dict[int, bool]) -> dict:
    """Paired success of two controllers on the episodes both ran (exact two-sided McNemar)."""
    from sacnav.navigation.metrics import mcnemar_exact_p

    keys = sorted(set(a) & set(b))
    only_a = sum(a[k] and not b[k] for k in keys)
    only_b = sum(b[k] and not a[k] for k in keys)
    return {"episodes": len(keys), "only_a": only_a, "only_b": only_b, "p_value": mcnemar_exact_p(only_a, only_b)}


def episode_difference(a: tuple[Path, str], b: tuple[Path, str], scenario: str, metric: str) -> Difference:
    """``a - b`` for one policy on each side: the paired t interval over the test episodes both
    ran (``(evaluation folder, controller)`` each), where a contrast has one seed and so no
    interval across seeds. :class:`StudyError` for a metric without per-episode values."""
    if metric not in _EPISODE_METRICS:
        raise StudyError(f"one policy: no per-episode values of {metric} to take an interval over")
    va, vb = (_episode_values(path, _EPISODE_METRICS[metric]).get((controller, scenario), {})
              for path, controller in (a, b))
    keys = sorted(set(va) & set(vb))
    if len(keys) < 2:
        raise StudyError(f"{a[1]} in {a[0]} and {b[1]} in {b[0]}: {len(keys)} {scenario} episodes that both ran, "
                         f"an interval over episodes needs 2 or more")
    d = paired_difference([va[k] - vb[k] for k in keys])
    return Difference(d.value, d.low, d.high, 1, 1, "paired t over episodes")


def collect_evaluation(results: Path, study: Study, claim: Claim) -> ClaimResult:
    """Per seed and scenario: success of every controller; per contrast: McNemar per policy and
    the paired t interval across policies (references, which use no policy, pair with each)."""
    out = ClaimResult(claim)
    base = results / study.name / claim.key

    def summaries(path: Path) -> dict[tuple[str, str], dict]:
        if not (path / "summary.json").exists():
            return {}
        commits = recorded_commits(path, claim.scenarios)
        if commits:
            out.commits[path.relative_to(results).as_posix()] = commits
        return {(e["controller"], e["scenario"]): e["metrics"] for e in json.loads((path / "summary.json").read_text())}

    ref_dir = results / study.name / (claim.references_from or claim.key) / "references"
    refs, ref_eps = summaries(ref_dir), episode_success(ref_dir)
    out.references = refs
    for seed in claim.seeds:
        path = base / f"seed{seed}"
        summary = summaries(path)
        missing = [sc for sc in claim.scenarios if not all((c, sc) in summary for c in claim.controllers)]
        if missing:
            out.pending.append(f"{claim.key}/seed{seed} ({', '.join(missing)} missing)")
        if summary:
            out.evaluations[seed] = {"summary": summary, "episodes": episode_success(path)}
    for c in claim.contrasts:
        if any(side.split("/", 1)[0] != claim.key for side in (c.better, c.worse)):
            out.rows += _policy_contrast(results, study, claim, out, c)
            continue
        a, b = c.better.split("/", 1)[1], c.worse.split("/", 1)[1]
        for scenario in claim.scenarios:
            for metric in c.metrics:
                values, pairs = {}, {}
                for seed, e in out.evaluations.items():
                    sa = e["summary"].get((a, scenario), refs.get((a, scenario)))
                    sb = e["summary"].get((b, scenario), refs.get((b, scenario)))
                    if sa is None or sb is None or not sa.get(metric, {}).get("n") or not sb.get(metric, {}).get("n"):
                        continue
                    values[seed] = sa[metric]["value"] - sb[metric]["value"]
                    if metric == "success_rate":
                        ea = e["episodes"].get((a, scenario), ref_eps.get((a, scenario), {}))
                        eb = e["episodes"].get((b, scenario), ref_eps.get((b, scenario), {}))
                        pairs[seed] = mcnemar(ea, eb)
                try:
                    diffs = seeded_values(f"{claim.key} ({a} - {b}, {scenario}, {metric})", values, claim.seeds)
                except StudyError as err:
                    out.rows.append(Row(claim.key, c, metric, None, "pending", str(err), scenario))
                    continue
                note = "; ".join(f"seed {s}: {m['only_a']}:{m['only_b']} discordant, p = {m['p_value']:.2g}"
                                 for s, m in sorted(pairs.items()))
                if len(diffs) == 1:  # one policy: the interval is over its test episodes
                    path = base / f"seed{claim.seeds[0]}"
                    summary = out.evaluations[claim.seeds[0]]["summary"]
                    try:
                        side_a, side_b = ((path if (x, scenario) in summary else ref_dir, x) for x in (a, b))
                        d = episode_difference(side_a, side_b, scenario, metric)
                    except StudyError as err:
                        out.rows.append(Row(claim.key, c, metric, None, "pending", str(err), scenario))
                        continue
                    note = "one policy, over its test episodes" + (f"; {note}" if note else "")
                else:
                    d = paired_difference(diffs)
                judged = d if EVAL_METRICS[metric] > 0 else d.negated()
                out.rows.append(Row(claim.key, c, metric, d, verdict(judged, c.direction), note, scenario))
    return out


def _policy_contrast(results: Path, study: Study, claim: Claim, out: ClaimResult, c: Contrast) -> list[Row]:
    """Rows of a contrast between two claims' policies on the same episodes (e.g. two levers
    under the same controller): Welch over the policies, each side's seeds its own claim's. Where
    both claims evaluate the same policies (one deployment option against another, e.g. the
    critics choosing against the mean always), checkpoints chosen from the same runs, or runs
    that start from the same seed's weights (a fine-tune against its start), the seeds pair:
    Student's t on the per-seed differences, with McNemar per seed on the success of the same
    episodes."""
    owners = [side.split("/", 1)[0] for side in (c.better, c.worse)]
    arms = [study.claims[o].policies for o in owners]
    seed_sets = [set(study.claims[o].seeds) for o in owners]
    # An ensemble's seed k is a group of runs, not run k: it pairs with nothing of the other side.
    ensembles = any(study.claims[o].ensemble is not None for o in owners)
    # Pairs over the seeds of the smaller side where the other holds them all (e.g. a bench of
    # five runs against one of nine of the same arm), from 3 seeds: with 2, equal differences
    # (a policy failing once more on each seed) give a t interval of no width.
    nested = seed_sets[0] <= seed_sets[1] or seed_sets[1] <= seed_sets[0]
    shared_seeds = min(seed_sets, key=len) if nested else set()
    paired = (study.same_runs(*arms) and not ensembles
              and (seed_sets[0] == seed_sets[1] or len(shared_seeds) >= 3))

    def episodes(side: str, seed: int, scenario: str) -> dict:
        owner, controller = side.split("/", 1)
        if owner == claim.key:
            return out.evaluations.get(seed, {}).get("episodes", {}).get((controller, scenario), {})
        return episode_success(results / study.name / owner / f"seed{seed}").get((controller, scenario), {})

    def values(side: str, scenario: str, metric: str) -> tuple[dict[int, float], list[int]]:
        owner, controller = side.split("/", 1)
        if owner == claim.key:
            found = {s: e["summary"].get((controller, scenario)) for s, e in out.evaluations.items()}
            seeds = claim.seeds
        else:
            seeds = study.claims[owner].seeds
            found = {}
            for s in seeds:
                path = results / study.name / owner / f"seed{s}" / "summary.json"
                rows = json.loads(path.read_text()) if path.exists() else []
                found[s] = next((e["metrics"] for e in rows
                                 if e["controller"] == controller and e["scenario"] == scenario), None)
        return {s: m[metric]["value"] for s, m in found.items() if m and m.get(metric, {}).get("n")}, seeds

    def one_seed(seed: int, scenario: str, metric: str) -> tuple[Difference, str]:
        """A side with one policy: its seed against the same seed of the other side, over the
        episodes (e.g. a longer run of a configuration against the shorter run it continues)."""
        if not all(seed in study.claims[o].seeds for o in owners):
            raise StudyError(f"one policy (seed {seed}) on a side: both sides need seed {seed} to pair over "
                             f"episodes")
        sides = [(results / study.name / owner / f"seed{seed}", controller)
                 for owner, controller in (side.split("/", 1) for side in (c.better, c.worse))]
        d = episode_difference(sides[0], sides[1], scenario, metric)
        note = f"seed {seed} of each, over the same test episodes"
        if metric == "success_rate":
            m = mcnemar(episodes(c.better, seed, scenario), episodes(c.worse, seed, scenario))
            note += f"; {m['only_a']}:{m['only_b']} discordant, p = {m['p_value']:.2g}"
        return d, note

    def over_seeds(scenario: str, metric: str) -> tuple[Difference, str]:
        if not paired:
            better = seeded_values(f"{c.better} ({scenario}, {metric})", *values(c.better, scenario, metric))
            worse = seeded_values(f"{c.worse} ({scenario}, {metric})", *values(c.worse, scenario, metric))
            return welch_difference(better, worse), f"{len(better)} against {len(worse)} policies"
        seeds = sorted(shared_seeds)
        better, worse = (seeded_values(f"{side} ({scenario}, {metric})", values(side, scenario, metric)[0], seeds)
                         for side in (c.better, c.worse))
        d = paired_difference([x - y for x, y in zip(better, worse, strict=True)])
        # A claim that selects evaluates its own choice from each run, not the run's actor.npz.
        selecting = any(study.claims[o].select is not None for o in owners)
        if arms[0] != arms[1]:
            note = f"paired over {len(better)} seeds, each side's run of a seed from the same weights"
        else:
            note = f"paired over the same {len(better)} {'runs' if selecting else 'policies'}"
        if metric == "success_rate":
            tests = {s: mcnemar(episodes(c.better, s, scenario), episodes(c.worse, s, scenario)) for s in seeds}
            note += "; " + "; ".join(f"seed {s}: {m['only_a']}:{m['only_b']} discordant, p = {m['p_value']:.2g}"
                                     for s, m in sorted(tests.items()))
        return d, note

    single = next((study.claims[o].seeds[0] for o in owners if len(study.claims[o].seeds) == 1), None)
    rows = []
    for scenario in claim.scenarios:
        for metric in c.metrics:
            try:
                d, note = over_seeds(scenario, metric) if single is None else one_seed(single, scenario, metric)
            except StudyError as err:
                rows.append(Row(claim.key, c, metric, None, "pending", str(err), scenario))
                continue
            judged = d if EVAL_METRICS[metric] > 0 else d.negated()
            rows.append(Row(claim.key, c, metric, d, verdict(judged, c.direction), note, scenario))
    return rows


def collect(results: Path, study: Study) -> dict[str, ClaimResult]:
    return {key: (collect_evaluation if claim.kind == "evaluate" else collect_training)(results, study, claim)
            for key, claim in study.claims.items()}


# ---------------------------------------------------------------------- figures
def plot_claim(result: ClaimResult, out: Path) -> Path | None:
    """Success on the held-out set, mean and 95 % band over seeds, against env steps, training
    episodes and simulated seconds; one line per arm."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    arms = {a: c for a, c in result.curves.items() if c}
    if not arms:
        return None
    axes_spec = (("milestones", "env steps"), ("episodes", "training episodes"), ("seconds", "simulated seconds"))
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharey=True)
    for arm, curves in arms.items():
        runs = list(curves.values())
        success = np.stack([r.success for r in runs])
        m, lo, hi = mean_band(success)
        lo, hi = np.clip(lo, 0.0, 1.0), np.clip(hi, 0.0, 1.0)
        for ax, (attr, label) in zip(axes, axes_spec, strict=True):
            x = np.stack([getattr(r, attr) for r in runs]).astype(float).mean(axis=0)
            ax.plot(x, m, marker="o", label=f"{arm.split('/')[-1]} (n={len(runs)})")
            ax.fill_between(x, lo, hi, alpha=0.2)
            ax.set_xlabel(label + (" (mean over seeds)" if attr != "milestones" else ""))
    axes[0].set_ylabel("held-out success")
    axes[0].set_ylim(-0.02, 1.02)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[-1].legend(fontsize=8, loc="best")
    fig.suptitle(f"{result.claim.key}: {result.claim.title}", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


# ---------------------------------------------------------------------- markdown
def _fmt_diff(d: Difference | None) -> str:
    return "-" if d is None else str(d)


def _arm_table(result: ClaimResult) -> list[str]:
    lines = ["| arm | seeds | final success | collision | timeout | averaged over milestones | spread | fall | "
             "episodes at budget | simulated time at budget |", "|---|---|---|---|---|---|---|---|---|---|"]
    for arm, curves in result.curves.items():
        if not curves:
            lines.append(f"| {arm} | 0 | - | - | - | - | - | - | - | - |")
            continue
        runs = list(curves.values())

        def band(values) -> str:
            m, lo, hi = mean_band(np.asarray(values, dtype=float)[:, None])
            lo, hi = np.clip(lo, 0.0, 1.0), np.clip(hi, 0.0, 1.0)  # rates and their spreads lie in [0, 1]
            return f"{m[0]:.2f} [{lo[0]:.2f}, {hi[0]:.2f}]" if len(values) > 1 else f"{m[0]:.2f}"

        lines.append(f"| {arm} | {len(runs)} | {band([r.final for r in runs])} | "
                     f"{band([r.collision[-1] for r in runs])} | {band([r.timeout[-1] for r in runs])} | "
                     f"{band([r.mean for r in runs])} | {band([r.spread for r in runs])} | "
                     f"{band([r.drop for r in runs])} | "
                     f"{np.mean([r.episodes[-1] for r in runs]):.0f} | "
                     f"{np.mean([r.seconds[-1] for r in runs]):.0f} s |")
    return lines


# Columns of an evaluation table: summary.json metric -> heading. The pedestrian ones only where
# the world has people.
EVAL_COLUMNS = {"success_rate": "success", "collision_rate": "collision", "timeout_rate": "timeout", "spl": "SPL"}
PEDESTRIAN_COLUMNS = {"collision_pedestrian_rate": "pedestrian collision",
                      "collision_pedestrian_active_rate": "of which driven into",
                      "discomfort_frequency": "discomfort",
                      "min_pedestrian_distance": "min. distance to people (m)"}
EVAL_NAMES = {"success_rate": "success", "collision_rate": "collisions", "collision_static_rate": "static collisions",
              "collision_pedestrian_rate": "pedestrian collisions",
              "collision_pedestrian_active_rate": "pedestrian collisions driven into",
              "timeout_rate": "timeouts", "spl": "SPL",
              "discomfort_frequency": "discomfort"}


def _policy_label(c: Claim, seed: int) -> str:
    """How the evaluation table names a claim's policy of ``seed``."""
    if c.ensemble is None:
        return f"{c.policies} seed {seed}"
    members = ", ".join(str(m) for m in c.ensemble.members[seed])
    return f"ensemble {seed}: {c.ensemble.of} seeds {members}"


def _evaluation_table(result: ClaimResult) -> list[str]:
    """One row per policy, test set and controller (then the references, which need no policy),
    each metric with its 95 % interval over the episodes."""
    c = result.claim
    entries = [(_policy_label(c, seed), scenario, k, e["summary"].get((k, scenario)))
               for seed, e in sorted(result.evaluations.items()) for scenario in c.scenarios for k in c.controllers]
    entries += [("reference", scenario, k, m) for (k, scenario), m in sorted(result.references.items(),
                                                                            key=lambda x: (x[0][1], x[0][0]))
                if scenario in c.scenarios]
    columns = dict(EVAL_COLUMNS)
    if any((m or {}).get("min_pedestrian_distance", {}).get("n") for *_, m in entries):
        # A metric added after some evaluations were made shows only once one of them has it.
        columns |= {k: v for k, v in PEDESTRIAN_COLUMNS.items() if any(k in (m or {}) for *_, m in entries)}
    lines = ["| policy | scenario | controller | " + " | ".join(columns.values()) + " |",
             "|---" * (len(columns) + 3) + "|"]
    for policy, scenario, k, m in entries:
        lines.append(f"| {policy} | {scenario} | {k} | "
                     + " | ".join(_estimate((m or {}).get(name)) for name in columns) + " |")
    return lines


def _selection_table(results: Path, study: Study, claim: Claim) -> list[str]:
    """Each seed's milestones: the held-out policy-alone success (the step best.pt holds starred)
    beside the validation success and collisions under the selection's controller, the chosen
    milestone in bold."""
    s = claim.select
    assert s is not None
    chosen = {seed: read_selection(results / study.name / claim.key / f"seed{seed}") for seed in claim.seeds}
    chosen = {seed: rows for seed, rows in chosen.items() if rows}
    head = (f"Checkpoint selection: each milestone's `{s.controller}` on {s.episodes} validation episodes of "
            f"{s.scenario} (seed {s.seed:,} on; not the test sets), success (collisions), against its held-out "
            "policy-alone success; * the step best.pt holds (the held-out choice), **bold** the chosen one "
            "(highest validation success, then fewer collisions, higher SPL, later step).")
    if s.ensemble_top:
        head += (f" The best {s.ensemble_top} of each seed, all in bold, are deployed together: the median of "
                 "their actions (a snapshot ensemble).")
    if s.confirm_top:
        head += (f" The best {s.confirm_top} of each seed were scored on {s.confirm_episodes} more validation "
                 f"episodes (the same sequence continued) and the choice among them made on all "
                 f"{s.episodes + s.confirm_episodes} pooled, given after the arrow.")
    if not chosen:
        return [head, "", "No selection made yet."]
    # Evaluations fall at the first episode end past each milestone, so seeds differ in the step:
    # rows are the milestones, the exact steps are in selection.csv.
    trainer = study.trainer(claim.policies)
    every = trainer.eval_every if trainer is not None else 1

    def milestone(step: int) -> int:
        return step // every * every

    steps = sorted({milestone(r["step"]) for rows in chosen.values() for r in rows})
    lines = [head, "", "| milestone (steps) | " + " | ".join(f"seed {k} held-out | seed {k} validation"
                                                             for k in chosen) + " |",
             "|---" * (1 + 2 * len(chosen)) + "|"]
    for step in steps:
        cells = []
        for rows in chosen.values():
            r = next((x for x in rows if milestone(x["step"]) == step), None)
            if r is None:
                cells += ["-", "-"]
                continue
            held = f"{r['held_out_success_rate']:.2f}" + ("*" if r["held_out_best"] else "")
            val = f"{r['success_rate']:.2f} ({r['collision_rate']:.2f})"
            if r.get("confirmed"):
                val += f" -> {r['pooled_success_rate']:.3f} ({r['pooled_collision_rate']:.3f})"
            cells += [held, f"**{val}**" if r["chosen"] else val]
        lines.append(f"| {step:,} | " + " | ".join(cells) + " |")
    return lines


def _provenance(commits: dict[str, set[str]], study: str, claim: str) -> str:
    """Which code wrote each evaluation folder, and how to check it against today's."""
    by_commit: dict[str, list[str]] = {}
    for folder, cs in sorted(commits.items()):
        _, owner, name = folder.split("/", 2)
        by_commit.setdefault(" and ".join(sorted(cs)), []).append(name if owner == claim else f"{owner}/{name}")
    parts = [f"{c} ({', '.join(folders)})" for c, folders in sorted(by_commit.items())]
    return (f"Evaluated by the code at commit{'s' if len(parts) > 1 else ''} {'; '.join(parts)}. "
            f"`python -m sacnav.study {study} --claims {claim} --verify` re-runs the failed episodes of this "
            "claim's own folders with today's code and names any row that differs (another claim's references: "
            "verify that claim).")


def _when(r: Reach | None) -> str:
    if r is None:
        return "not by its budget"
    return f"{'by ' if r.at_first else ''}{r.steps:,.0f} steps, {r.episodes:,.0f} episodes, {r.seconds:,.0f} s"


def _speed_table(result: ClaimResult) -> list[str]:
    """For each contrast with a direction and every seed present: how much sooner the better arm
    reached the worse arm's final success (the thesis's "faster"), at milestone resolution."""
    c = result.claim
    rows = []
    for contrast in c.contrasts:
        better, worse = (list(result.curves.get(arm, {}).values()) for arm in (contrast.better, contrast.worse))
        if contrast.direction == "none" or len(better) < len(c.seeds) or len(worse) < len(c.seeds):
            continue
        s = speed_up(better, worse)
        ratios = ("-" if s.bound is None else
                  ", ".join(f"{'' if s.bound == '=' else s.bound + ' '}{s.ratios[a]:.1f}x {name}"
                            for a, name in (("steps", "steps"), ("episodes", "episodes"), ("seconds", "time"))
                            if a in s.ratios))
        rows.append(f"| {contrast.label} | {s.level:.2f} | {_when(s.better)} | {_when(s.worse)} | {ratios} |")
    if not rows:
        return []
    return ["", "How much sooner (descriptive, no interval): the first milestone at which each arm's success, "
            "averaged over seeds, reached the worse arm's final success; \"by\" where that was the first milestone "
            "(it may have been sooner: the better arm's gives a lower bound on the speed-up, the worse arm's an upper "
            "one), and against the whole budget where the better arm never got there (an upper bound).", "",
            "| contrast | level | better arm there at | worse arm there at | speed-up |",
            "|---|---|---|---|---|", *rows]


def _estimate(e: dict | None) -> str:
    if not e or not e.get("n"):
        return "-"
    return f"{e['value']:.2f} [{e['low']:.2f}, {e['high']:.2f}]"


def claim_command(study: Study, claim: Claim) -> str:
    return f"python -m sacnav.study {study.name} --claims {claim.key.removeprefix('claim')}"


def _summary(study: Study, collected: dict[str, ClaimResult]) -> list[str]:
    """Two tables, training claims (one row per contrast) and evaluation claims (one row per
    contrast and test set, a column per metric), then the claims with no result yet in one line."""

    def cell(row: Row | None) -> str:
        return "-" if row is None else f"{_fmt_diff(row.diff)} **{row.verdict}**"

    started = [k for k in study.order if any(row.verdict != "pending" for row in collected[k].rows)]
    # A claim with no contrast of its own (a curve, or runs that benches choose from) waits for
    # nothing once its runs are in.
    complete = [k for k in study.order if k not in started and not collected[k].claim.contrasts
                and not collected[k].pending]
    waiting = [k for k in study.order if k not in started and k not in complete]
    lines: list[str] = []
    train = [k for k in started if collected[k].claim.kind == "train"]
    if train:
        lines += ["| claim | contrast | budget | final success | success averaged over milestones | "
                  "spread (steadiness) | fall (steadiness) |", "|---|---|---|---|---|---|---|"]
        for key in train:
            r = collected[key]
            for contrast in r.claim.contrasts:
                by_metric = {row.metric: row for row in r.rows if row.contrast == contrast}
                lines.append(f"| {key}: {r.claim.title} | {contrast.label} | {r.claim.budget:,} steps | "
                             + " | ".join(cell(by_metric.get(m)) for m in ("final", "mean", "spread", "drop")) + " |")
    evaluation = [k for k in started if collected[k].claim.kind == "evaluate"]
    if evaluation:
        metrics = list(dict.fromkeys(m for k in evaluation for c in collected[k].claim.contrasts for m in c.metrics))
        lines += [""] if lines else []
        lines += ["| claim | contrast | test set | " + " | ".join(EVAL_NAMES[m] for m in metrics) + " |",
                  "|---|---|---|" + "---|" * len(metrics)]
        for key in evaluation:
            r = collected[key]
            for contrast in r.claim.contrasts:
                cells = {(row.scenario, row.metric): row for row in r.rows if row.contrast == contrast}
                for scenario in r.claim.scenarios:
                    lines.append(f"| {key}: {r.claim.title} | {contrast.label} | {scenario} | "
                                 + " | ".join(cell(cells.get((scenario, m))) for m in metrics) + " |")
    if waiting:
        lines += [""] if lines else []
        lines += ["Pending, no verdict yet: " + ", ".join(f"`{k}`" for k in waiting)
                  + " (each claim's section below lists the runs or seeds missing)."]
    if complete:
        lines += [""] if lines else []
        lines += ["Complete, no contrast of their own (compared where their policies are benchmarked, or a "
                  "curve): " + ", ".join(f"`{k}`" for k in complete) + "."]
    return lines


def render(results: Path, study: Study, figures: Path, report: Path) -> str:
    collected = collect(results, study)
    lines = [f"# {study.title}", "",
             "Generated by `python -m sacnav.study " + study.name + " --report-only` from the committed results in "
             f"`results/{study.name}/`; do not edit by hand. Each claim's arms are trained over seeds "
             f"{', '.join(map(str, study.default_seeds or study.seeds))} (unless the claim names others) and "
             "evaluated with the deterministic policy on the same "
             f"{study.eval_episodes} held-out episodes (reset seeds {study.eval_seed} to "
             f"{study.eval_seed + study.eval_episodes - 1}) at each milestone. Differences are between arm means "
             "with Welch's 95 % interval over seeds (Student's t on the per-seed differences where both arms' runs "
             "of a seed start from the same weights, e.g. two fine-tunes of one policy; evaluation claims: "
             "Student's t on the differences paired by policy; Welch's over the policies where a contrast names "
             "another claim's, e.g. a lever's policies against the thesis's on the same episodes, and paired again "
             "over the seeds both have where both claims evaluate the same runs, e.g. one deployment option "
             "against another, or runs from the same seed's weights, e.g. a fine-tune against its start); the "
             "verdict is read from the interval: "
             "**holds** if it "
             "excludes 0 in the thesis's direction, **contradicted** if it excludes 0 the other way, "
             "**inconclusive** otherwise.", "",
             "## Summary", ""]
    lines += _summary(study, collected)
    for key in study.order:
        r = collected[key]
        c = r.claim
        lines += ["", f"## {key}: {c.title}", "", f"Thesis: {c.thesis}", "",
                  f"World: {c.world}. Budget: "
                  + (f"{c.budget:,} env steps per run, {c.milestones} held-out evaluations (every "
                     f"{c.eval_every:,} steps)." if c.kind == "train" else "evaluation of trained policies.")
                  + (f" Seeds: {', '.join(map(str, c.seeds))} only." if c.seeds != study.seeds else "")
                  + f" Command: `{claim_command(study, c)}`."]
        if c.note:
            lines += ["", c.note]
        if r.pending:
            lines += ["", f"Pending ({len(r.pending)}): " + ", ".join(r.pending) + "."]
        if c.kind == "train":
            fig = plot_claim(r, figures / f"{key}.png")
            if fig is not None:
                lines += ["", f"![{key}]({figures.name}/{fig.name})"]
            lines += ["", *_arm_table(r)]
        else:
            lines += ["", *_evaluation_table(r)]
            if c.select is not None:
                lines += ["", *_selection_table(results, study, c)]
            if c.chosen_by:
                lines += ["", f"Each seed's policy is the checkpoint `{c.chosen_by}` chose (its selection.csv "
                              f"and actor.npz), not chosen again here."]
            if r.commits:
                lines += ["", _provenance(r.commits, study.name, key)]
        lines += ["", "| contrast | metric | difference [95 % CI] | interval | verdict | note |",
                  "|---|---|---|---|---|---|"]
        for row in r.rows:
            name = (TRAIN_METRICS[row.metric][0] if row.metric in TRAIN_METRICS
                    else f"{EVAL_NAMES[row.metric]}, {row.scenario}")
            method = "-" if row.diff is None else row.diff.method
            lines.append(f"| {row.contrast.label} | {name} | {_fmt_diff(row.diff)} | {method} | **{row.verdict}** | "
                         f"{row.note} |")
        if c.kind == "train":
            lines += _speed_table(r)
    return "\n".join(lines) + "\n"


def write_report(results: Path, study: Study, report: Path) -> Path:
    figures = report.parent / report.stem
    text = render(results, study, figures, report)
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text(text)
    return report
