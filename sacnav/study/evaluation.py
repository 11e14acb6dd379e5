"""Claims measured by ``python -m sacnav.evaluate`` on trained policies (e.g. the thesis's Fig. 4.13).

Each seed's policy (the ``actor.npz`` of that seed's run of ``claim.policies``, the file the robot
would run) drives the claim's controllers on the same seeded test sets into
``results/<study>/<claim>/seed<k>/``, one evaluation per scenario merged into one folder; the
reference controllers, which use no policy, run once into ``results/<study>/<claim>/references/``.
An evaluation is complete when its ``summary.json`` holds every controller for every scenario.

A claim with ``select`` evaluates instead the checkpoint it chooses among the run's milestone
networks (``checkpoints/eval_<step>.pt``) by their deployed score on validation episodes: each
milestone's evaluation goes to ``seed<k>/selection/step<step>/``, the scores to
``seed<k>/selection.csv`` and the chosen actor to ``seed<k>/actor.npz``, which the test sets then
evaluate (and ``--verify`` re-runs). With ``select.confirm_top`` the best milestones are scored again
on further validation episodes (``selection/step<step>/confirm/``) and the choice is made on all of
theirs pooled. The milestone networks are not committed; what was chosen is.
"""

from __future__ import annotations

import csv
import json
import re
import shutil
import statistics
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from sacnav.study.runs import launch, run_dir, write_weights
from sacnav.study.spec import Claim, Selection, Study

SELECTION_COLUMNS = ("step", "held_out_success_rate", "held_out_best", "success_rate", "collision_rate",
                     "timeout_rate", "spl", "chosen")
# With select.confirm_top: whether the milestone was scored again, and its scores over all its
# validation episodes pooled (NaN where it was not).
CONFIRM_COLUMNS = ("confirmed", "pooled_success_rate", "pooled_collision_rate", "pooled_timeout_rate", "pooled_spl")
METRICS = ("success_rate", "collision_rate", "timeout_rate", "spl")


@dataclass
class EvaluationStatus:
    label: str
    path: Path
    controllers: list[str]
    policy: Path | None
    missing: list[str]  # scenarios still to evaluate
    state: str  # "complete", "missing", "blocked" (its policy, or the file of its critics, is not there yet)
    critic: Path | None = None  # the run's file holding the critics (claim.critic)
    # A claim with select: the run's milestone networks (step -> eval_<step>.pt) to choose among,
    # empty once the choice is written (selection.csv and actor.npz).
    candidates: dict[int, Path] = field(default_factory=dict)
    run: Path | None = None  # the training run the policy comes from
    needs: str = ""  # what a blocked evaluation waits for
    expected: int = 0  # a claim with select: the milestone networks a complete run keeps


def recorded_commits(path: Path, scenarios: list[str]) -> set[str]:
    """The short commits that wrote the ``summary.json`` entries of ``scenarios`` in ``path``
    (empty where none is recorded)."""
    summary = path / "summary.json"
    if not summary.exists():
        return set()
    commits = {e.get("code", {}).get("commit", "")[:7] for e in json.loads(summary.read_text())
               if e.get("scenario") in scenarios}
    return commits - {""}


@dataclass
class RecordedRates:
    """Median wall seconds per episode and per controller step, by (controller, world, scenario),
    of every evaluation in a study that recorded its time (``summary.json``'s ``compute``)."""

    per_episode: dict[tuple[str, str, str], float]
    per_step: dict[tuple[str, str, str], float]


def recorded_rates(results: Path, study: Study) -> RecordedRates:
    """The rates recorded by every evaluation folder of ``study`` under ``results``."""
    episode: dict[tuple[str, str, str], list[float]] = {}
    step: dict[tuple[str, str, str], list[float]] = {}
    for path in sorted((results / study.name).glob("*/*/summary.json")):
        for e in json.loads(path.read_text()):
            compute = e.get("compute")
            if not compute or not e.get("episodes") or not compute.get("steps"):
                continue
            key = (e["controller"], e["world"], e["scenario"])
            episode.setdefault(key, []).append(compute["seconds"] / e["episodes"])
            step.setdefault(key, []).append(compute["seconds"] / compute["steps"])
    return RecordedRates({k: statistics.median(v) for k, v in episode.items()},
                         {k: statistics.median(v) for k, v in step.items()})


def _override(claim: Claim, key: str) -> str | None:
    """The value of the last ``key=...`` among the claim's overrides."""
    values = [o.split("=", 1)[1] for o in claim.overrides if o.split("=", 1)[0] == key]
    return values[-1] if values else None


def estimated_evaluation_seconds(claim: Claim, status: EvaluationStatus, rates: RecordedRates,
                                 shared: Sequence[Path] = (), shared_confirm: Sequence[Path] = (),
                                 priced: set | None = None) -> tuple[float, list[str]]:
    """Wall time (s, one process) the missing scenarios of ``status`` need, at the recorded rates,
    and the (controller, world, scenario) of each that has no recorded rate (not counted).

    A milestone already scored by a claim in ``shared`` (``shared_confirm`` for a confirmation),
    on the same validation episodes, is copied, not priced; ``priced`` (shared between the calls
    of one estimate) holds the milestones priced already, so two claims that will share scores,
    neither yet made, count them once."""
    from sacnav.navigation.evaluation import EvaluateConfig

    world = _override(claim, "env") or ""
    episodes = int(_override(claim, "episodes") or EvaluateConfig.episodes)
    seconds, unknown = 0.0, []
    s = claim.select
    if s is not None and (status.candidates or status.state == "blocked"):
        rate = rates.per_episode.get((s.controller, world, s.scenario))
        seed = status.path.name

        def scored(step: int | str, *below: str, where: Sequence[Path]) -> bool:
            """Whether the milestone's scores are there, in this claim's folder or another's."""
            return any(s.scenario in _done_scenarios(f.joinpath("selection", f"step{step}", *below), [s.controller])
                       for f in [status.path, *(p / seed for p in where)])

        def fresh(*key: object) -> bool:
            """Whether this unit is not yet priced by an earlier claim of the same estimate."""
            if priced is None:
                return True
            whole = (validation_key(claim), seed, *key)
            if whole in priced:
                return False
            priced.add(whole)
            return True

        # Milestones the run has not reached yet have no steps: slots stand for them.
        steps: list[int | str] = [*status.candidates,
                                  *(f"slot{k}" for k in range(len(status.candidates), status.expected))]
        todo = sum(not scored(k, where=shared) and fresh(k) for k in steps)
        confirm = 0
        if s.confirm_top and not (status.path / "selection.csv").exists():
            confirmed = sum(scored(k, "confirm", where=shared_confirm) for k in steps)
            confirm = sum(fresh("confirm", k) for k in range(max(s.confirm_top - confirmed, 0))) * s.confirm_episodes
        if rate is None:
            unknown.append(f"{s.controller} on {world} {s.scenario}")
        else:
            seconds += rate * (s.episodes * todo + confirm)
    for scenario in status.missing:
        for controller in status.controllers:
            rate = rates.per_episode.get((controller, world, scenario))
            if rate is None:
                unknown.append(f"{controller} on {world} {scenario}")
            else:
                seconds += rate * episodes
    return seconds, unknown


def _done_scenarios(path: Path, controllers: list[str]) -> set[str]:
    summary = path / "summary.json"
    if not summary.exists():
        return set()
    have: dict[str, set[str]] = {}
    for e in json.loads(summary.read_text()):
        have.setdefault(e["scenario"], set()).add(e["controller"])
    return {s for s, names in have.items() if set(controllers) <= names}


def milestone_networks(run: Path) -> dict[int, Path]:
    """Step -> ``checkpoints/eval_<step>.pt`` of a training run (``eval.keep_weights``)."""
    found = {}
    for p in (run / "checkpoints").glob("eval_*.pt"):
        m = re.fullmatch(r"eval_(\d+)\.pt", p.name)
        if m:
            found[int(m.group(1))] = p
    return dict(sorted(found.items()))


def _milestones(study: Study, claim: Claim) -> int:
    """How many milestone networks a complete run of ``claim.policies`` keeps."""
    trainer = study.trainer(claim.policies)
    return trainer.milestones if trainer is not None else 1


def evaluation_status(results: Path, study: Study, claim: Claim, seeds: list[int]) -> list[EvaluationStatus]:
    base = results / study.name / claim.key
    out = []
    for seed in seeds:
        run = run_dir(results, study, claim.policies, seed)
        path = base / f"seed{seed}"
        missing = [s for s in claim.scenarios if s not in _done_scenarios(path, claim.controllers)]
        if claim.ensemble is not None:
            from sacnav.policy import SEPARATOR  # here: the study's CLI does not load torch

            members = ensemble_members(results, study, claim, seed)
            policy = Path(SEPARATOR.join(str(m) for m in members))
            critic, expected = None, 0
            candidates: dict[int, Path] = {}
            ready = all(m.exists() for m in members)
            needs = " and ".join(str(m) for m in members if not m.exists())
        elif claim.select is None:
            policy = policy_file(results, study, claim, seed)
            critic = policy.parent / claim.critic if claim.critic else None
            ready = policy.exists() and (critic is None or critic.exists())
            needs, candidates, expected = f"{policy}" + (f" and {critic}" if critic else ""), {}, 0
        else:
            policy = policy_file(results, study, claim, seed)
            critic = path / claim.critic if claim.critic else None
            chosen = (path / "selection.csv").exists() and policy.exists() and (critic is None or critic.exists())
            candidates = {} if chosen else milestone_networks(run)
            expected = _milestones(study, claim)
            ready = chosen or ((run / "actor.npz").exists() and len(candidates) >= expected)
            needs = (f"the {expected} milestone networks {run}/checkpoints/eval_<step>.pt of a complete run "
                     f"(trained with eval.keep_weights=true; {len(candidates)} there)")
        state = "complete" if not missing and not candidates else ("missing" if ready else "blocked")
        out.append(EvaluationStatus(f"{claim.key}/seed{seed}", path, claim.controllers, policy, missing, state,
                                    critic, candidates, run, needs, expected))
    if claim.references:
        path = base / "references"
        missing = [s for s in claim.scenarios if s not in _done_scenarios(path, claim.references)]
        out.append(EvaluationStatus(f"{claim.key}/references", path, claim.references, None, missing,
                                    "missing" if missing else "complete"))
    return out


def policy_file(results: Path, study: Study, claim: Claim, seed: int) -> Path:
    """The policy a single-policy evaluation claim evaluates for ``seed``: its own chosen
    ``actor.npz`` where it selects, the one ``chosen_by`` chose, else the run's."""
    if claim.select is not None:
        return results / study.name / claim.key / f"seed{seed}" / "actor.npz"
    if claim.chosen_by:
        return results / study.name / claim.chosen_by / f"seed{seed}" / "actor.npz"
    return run_dir(results, study, claim.policies, seed) / "actor.npz"


def ensemble_members(results: Path, study: Study, claim: Claim, seed: int) -> list[Path]:
    """The member files of an ensemble claim's ``seed`` (the index of its group)."""
    e = claim.ensemble
    assert e is not None
    other = study.claims[e.of]
    return [policy_file(results, study, other, m) for m in e.members[seed]]


def selection_command(claim: Claim, network: Path, actor: Path, out: Path, workers: int) -> list[str]:
    """The ``sacnav.evaluate`` command scoring one milestone's ``actor`` (exported from ``network``,
    which also holds its critics) on the selection's validation episodes."""
    s = claim.select
    assert s is not None
    own = ("episodes", "seed", "scenario")  # the selection's, not the test sets'
    cmd = [sys.executable, "-m", "sacnav.evaluate", f"controller=[{s.controller}]",
           *[o for o in claim.overrides if o.split("=", 1)[0] not in own], *claim.controller_overrides,
           f"scenario={s.scenario}", f"episodes={s.episodes}", f"seed={s.seed}", f"out={out.resolve()}",
           "figures=false", f"workers={workers}", f"checkpoint={actor.resolve()}"]
    if claim.critic:
        cmd.append(f"selection.critic={network.resolve()}")
    return cmd


def continued_command(claim: Claim, network: Path, actor: Path, out: Path, workers: int, first: int,
                      count: int) -> list[str]:
    """:func:`selection_command` on episodes ``first`` .. ``first + count - 1`` of the selection's
    sequence (``only``): the same validation episodes continued, none of the first ``first``."""
    total = first + count
    cmd = [c for c in selection_command(claim, network, actor, out, workers) if not c.startswith("episodes=")]
    return [*cmd, f"episodes={total}", f"only=[{','.join(str(k) for k in range(first, total))}]"]


def confirm_command(claim: Claim, network: Path, actor: Path, out: Path, workers: int) -> list[str]:
    """The command scoring one milestone on the confirmation's validation episodes: the same
    sequence from the selection's seed, its episodes ``episodes`` on, so none repeats."""
    s = claim.select
    assert s is not None and s.confirm_top > 0
    return continued_command(claim, network, actor, out, workers, s.episodes, s.confirm_episodes)


def _validation_metrics(out: Path, s: Selection) -> dict[str, float]:
    entry = next(e for e in json.loads((out / "summary.json").read_text())
                 if e["controller"] == s.controller and e["scenario"] == s.scenario)
    return {name: entry["metrics"][name]["value"] for name in METRICS}


def _score(out: Path, s: Selection, network: Path, command, claim: Claim, workers: int, log: Path,
           what: str, scored: Sequence[Path] = ()) -> dict[str, float] | None:
    """The validation metrics in ``out``, evaluated first where they are not there yet (scored
    milestones are kept: a crashed selection goes on where it stopped), or copied from the first
    of ``scored`` (the same milestone scored on the same episodes by another claim) that has them;
    None if the evaluation failed."""
    from sacnav.export import export

    source = next((p for p in scored if s.scenario in _done_scenarios(p, [s.controller])), None)
    if s.scenario not in _done_scenarios(out, [s.controller]) and source is not None:
        print(f"{claim.key}: {what}: copied from {source}, scored on the same episodes", flush=True)
        # A confirmation below it is another stage, shared only where its episodes are the same.
        shutil.copytree(source, out, dirs_exist_ok=True, ignore=shutil.ignore_patterns("confirm"))
    if s.scenario not in _done_scenarios(out, [s.controller]):
        print(f"{claim.key}: scoring {what} (log: {log})", flush=True)
        with tempfile.TemporaryDirectory() as tmp:
            actor, _ = export(network, "npz", Path(tmp) / "actor.npz")
            if launch(command(claim, network, actor, out, workers), log):
                print(f"{claim.key}: scoring {what} failed; see {log}", file=sys.stderr)
                return None
    return _validation_metrics(out, s)


def _held_out(run: Path) -> tuple[dict[int, float], int | None]:
    """The run's held-out success by step, and the step its best.pt holds (the workspace's rule,
    for the sacnav worlds a study trains in)."""
    from sacnav.training.workspace import held_out_score

    try:
        with (run / "eval.csv").open(newline="") as f:
            rows = list(csv.DictReader(f))
    except FileNotFoundError:
        return {}, None
    success = {int(float(r["step"])): float(r["success_rate"]) for r in rows}
    best, score = None, -float("inf")
    for r in rows:
        value = held_out_score({"success_rate": float(r["success_rate"]), "return": float(r["return"])},
                               navigation=True)
        if value > score:
            best, score = int(float(r["step"])), value
    return success, best


def _preference(r: dict, prefix: str = "") -> tuple:
    return r[prefix + "success_rate"], -r[prefix + "collision_rate"], r[prefix + "spl"], r["step"]


def rank(rows: list[dict], prefix: str = "") -> list[dict]:
    """``rows`` in the order :class:`Selection` prefers them (on the ``prefix``-ed scores):
    highest success, fewer collisions, higher SPL, later step."""
    return sorted(rows, key=lambda r: _preference(r, prefix), reverse=True)


def choose(rows: list[dict]) -> dict:
    """The row :class:`Selection` prefers (the first of :func:`rank`)."""
    return rank(rows)[0]


def confirm_candidates(rows: list[dict], top: int) -> list[dict]:
    """The ``top`` rows :func:`rank` puts first, best first."""
    return rank(rows)[:top]


def pooled(first: dict[str, float], n_first: int, second: dict[str, float], n_second: int) -> dict[str, float]:
    """Rates (and SPL, a mean over episodes) over two sets of episodes together."""
    return {name: (first[name] * n_first + second[name] * n_second) / (n_first + n_second) for name in METRICS}


def validation_key(claim: Claim) -> tuple:
    """What a selecting claim's validation scores depend on: its runs, navigator and deployment
    options, and the selection's controller and episodes."""
    s = claim.select
    assert s is not None
    return (claim.policies, tuple(claim.overrides), tuple(claim.controller_overrides),
            s.controller, s.scenario, s.episodes, s.seed)


def same_validation(a: Claim, b: Claim) -> tuple[bool, bool]:
    """Whether two selecting claims score each milestone on the same validation episodes with the
    same controller, navigator and runs (so one's scores serve the other), and whether their
    confirmations do too."""
    sa, sb = a.select, b.select
    if sa is None or sb is None:
        return False, False
    first = validation_key(a) == validation_key(b)
    return first, first and sa.confirm_episodes == sb.confirm_episodes > 0


def sharing_claims(results: Path, study: Study, claim: Claim) -> tuple[list[Path], list[Path]]:
    """The folders of the other claims whose validation scores ``claim`` may copy, and those whose
    confirmation scores it may copy too (:func:`same_validation`)."""
    others = [(o, same_validation(claim, o)) for o in study.claims.values() if o.key != claim.key]
    return ([results / study.name / o.key for o, (first, _) in others if first],
            [results / study.name / o.key for o, (_, both) in others if both])


def select_checkpoint(claim: Claim, status: EvaluationStatus, workers: int, log: Path,
                      shared: Sequence[Path] = (), shared_confirm: Sequence[Path] = ()) -> int:
    """Score every milestone network of the status's run on the validation episodes (those already
    scored are kept; those another claim scored on the same episodes, in the same seed's folder of
    ``shared``, copied), the best ``confirm_top`` again on the confirmation's episodes where the
    selection asks it (likewise from ``shared_confirm``), write ``selection.csv`` and the chosen
    ``actor.npz``; 1 if an evaluation failed."""
    from sacnav.export import export
    from sacnav.policy import SEPARATOR

    s: Selection | None = claim.select
    assert s is not None and status.run is not None
    held_out, best = _held_out(status.run)
    rows: list[dict] = []
    seed = status.path.name
    for step, network in status.candidates.items():
        m = _score(status.path / "selection" / f"step{step}", s, network, selection_command, claim, workers, log,
                   f"{status.label} step {step} on {s.episodes} validation episodes of {s.scenario}",
                   [p / seed / "selection" / f"step{step}" for p in shared])
        if m is None:
            return 1
        rows.append({"step": step, "held_out_success_rate": held_out.get(step, float("nan")),
                     "held_out_best": int(step == best), **m, "chosen": 0})
    columns: tuple[str, ...] = SELECTION_COLUMNS
    if s.confirm_top:
        columns += CONFIRM_COLUMNS
        nan = {"confirmed": 0, **{f"pooled_{name}": float("nan") for name in METRICS}}
        rows = [r | nan for r in rows]
        for r in confirm_candidates(rows, s.confirm_top):
            m = _score(status.path / "selection" / f"step{r['step']}" / "confirm", s, status.candidates[r["step"]],
                       confirm_command, claim, workers, log,
                       f"{status.label} step {r['step']} on {s.confirm_episodes} more validation episodes",
                       [p / seed / "selection" / f"step{r['step']}" / "confirm" for p in shared_confirm])
            if m is None:
                return 1
            first = {name: r[name] for name in METRICS}
            r |= {"confirmed": 1, **{f"pooled_{k}": v for k, v in pooled(first, s.episodes, m,
                                                                          s.confirm_episodes).items()}}
        ranked = rank([r for r in rows if r["confirmed"]], "pooled_")
    else:
        ranked = rank(rows)
    picked = ranked[:max(s.ensemble_top, 1)]
    chosen = picked[0]
    for r in picked:
        r["chosen"] = 1
    network = status.candidates[int(chosen["step"])]
    status.path.mkdir(parents=True, exist_ok=True)
    if len(picked) == 1:
        export(network, "npz", status.path / "actor.npz")
    else:  # the snapshot ensemble, in one file
        with tempfile.TemporaryDirectory() as tmp:
            members = [export(status.candidates[int(r["step"])], "npz", Path(tmp) / f"step{r['step']}.npz")[0]
                       for r in picked]
            export(SEPARATOR.join(str(m) for m in members), "npz", status.path / "actor.npz")
    if claim.critic:
        write_weights(network, status.path / claim.critic)
    # Written last: with actor.npz, it marks the choice made.
    with (status.path / "selection.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    pooled_note = (f", {chosen['pooled_success_rate']:.3f} over {s.episodes + s.confirm_episodes}"
                   if s.confirm_top else "")
    steps = f"step {chosen['step']}" if len(picked) == 1 else \
        f"steps {', '.join(str(r['step']) for r in picked)} (their median ensemble; the best first)"
    print(f"{claim.key}: {status.label} chose {steps} (validation success "
          f"{chosen['success_rate']:.2f}{pooled_note}; held-out best step {best})", flush=True)
    return 0


def read_selection(path: Path) -> list[dict]:
    """The rows of a ``selection.csv`` (numbers parsed), empty if there is none."""
    try:
        with (path / "selection.csv").open(newline="") as f:
            return [{k: (int(float(v)) if k in ("step", "held_out_best", "chosen", "confirmed") else float(v))
                     for k, v in r.items()}
                    for r in csv.DictReader(f)]
    except FileNotFoundError:
        return []


def evaluate_command(claim: Claim, status: EvaluationStatus, scenario: str, workers: int,
                     out: Path | None = None) -> list[str]:
    """The ``sacnav.evaluate`` command of one scenario, writing into ``out`` (default: the
    status's own folder)."""
    out = status.path if out is None else out
    cmd = [sys.executable, "-m", "sacnav.evaluate", f"controller=[{','.join(status.controllers)}]",
           *claim.overrides, *claim.controller_overrides, f"scenario={scenario}", f"out={out.resolve()}",
           "figures=false", f"workers={workers}"]
    if status.policy is not None:
        from sacnav.policy import SEPARATOR, member_paths

        cmd.append("checkpoint=" + SEPARATOR.join(str(p.resolve()) for p in member_paths(status.policy)))
    if status.critic is not None:
        cmd.append(f"selection.critic={status.critic.resolve()}")
    return cmd


def run_evaluations(results: Path, study: Study, claim: Claim, seeds: list[int], workers: int, log: Path) -> int:
    """Run every missing evaluation of ``claim``; 1 if one failed."""
    for status in evaluation_status(results, study, claim, seeds):
        if status.state == "blocked":
            first = claim.ensemble.of if claim.ensemble is not None else claim.policies
            print(f"{claim.key}: skipped {status.label}: needs {status.needs} (run {first} first)",
                  file=sys.stderr)
            continue
        if status.candidates:
            shared, confirm = sharing_claims(results, study, claim)
            if select_checkpoint(claim, status, workers, log, shared, confirm):
                return 1
        for scenario in status.missing:
            print(f"{claim.key}: evaluating {status.label} on {scenario} (log: {log})", flush=True)
            if launch(evaluate_command(claim, status, scenario, workers), log):
                print(f"{claim.key}: evaluation {status.label} failed; see {log}", file=sys.stderr)
                return 1
    return 0
