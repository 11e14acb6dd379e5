"""A study: claims, each with arms trained over seeds (or policies evaluated), and contrasts.

The definition lives in ``conf/study/<name>.yaml``; every training arm is a Hydra config at
``conf/arm/<study>/<claim>/<arm>.yaml`` (``# @package _global_``, composed with ``+arm=...``), so an
arm is exactly what ``python -m sacnav.train +arm=<study>/<claim>/<arm> seed=k`` trains.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sacnav.config import ConfigError

CONF = Path(__file__).resolve().parents[2] / "conf"
DIRECTIONS = ("positive", "none")
METRICS = ("final", "mean", "spread", "drop")
# Evaluation claims compare controllers on the benchmark's metrics (summary.json); +1 if higher is
# better, -1 if lower is.
EVAL_METRICS = {"success_rate": 1, "collision_rate": -1, "collision_static_rate": -1,
                "collision_pedestrian_rate": -1, "collision_pedestrian_active_rate": -1, "timeout_rate": -1, "spl": 1,
                "discomfort_frequency": -1}


@dataclass(frozen=True)
class Contrast:
    """``better - worse`` on each metric; the thesis's direction is positive unless ``none``
    (a contrast the thesis makes no claim about, reported without a verdict)."""

    # Training claims: arm keys, "<claim>/<arm>". Evaluation claims: "<claim>/<controller>", this
    # claim's controller or reference; or another evaluation claim's controller on the same
    # episodes, which compares two sets of policies (Welch over seeds, not paired).
    better: str
    worse: str
    label: str
    direction: str = "positive"
    # Training claims: "final" (success at the budget), "mean" (averaged over the milestones),
    # "spread" (mean change between consecutive milestones, lower is steadier), "drop" (mean fall
    # between consecutive milestones, rises counted as 0, lower is steadier). Evaluation claims:
    # keys of EVAL_METRICS (default success_rate).
    metrics: tuple[str, ...] = ("final", "mean")


# Evaluation options of the deployment (the filter, the recovery) rather than of the world: a
# claim may change them and still read another claim's references, except that a reference
# behind the filter (dwa_astar_shield) reads shield.* too, so that one must have run under the
# same shield.* (checked below).
CONTROLLER_ONLY_KEYS = ("shield.", "recovery.", "selection.")
# Overrides that change how the controllers drive, not which episodes the test sets hold (those
# come from the world, episodes and seed): a contrast may pair two claims that differ in them.
DEPLOYMENT_KEYS = ("navigator.", "dwa.", "pure_pursuit.")
CRITIC_FILES = ("weights.pt",)  # files beside a run's actor.npz that hold its critics
# Seeds a test set or the held-out goals may use from their first on (filtered test sets skip
# seeds); the families in use lie this far apart: held-out 1,000,000, test 2,000,000, validation
# 3,000,000.
SEED_FAMILY = 1_000_000


@dataclass(frozen=True)
class Selection:
    """How an evaluation claim picks each seed's policy among its run's milestone networks
    (``checkpoints/eval_<step>.pt``, kept by ``eval.keep_weights``): ``controller`` (one of the
    claim's) drives each on ``episodes`` validation episodes of ``scenario`` from ``seed`` on, under
    the claim's overrides; the highest success wins, then the fewer collisions, then the higher SPL,
    then the later step. With ``ensemble_top`` = k >= 2 the best k (confirmed ones, with a
    confirmation) are deployed together, the median of their actions. With ``confirm_top`` > 0 the
    best that many go on to ``confirm_episodes``
    more validation episodes (the same sequence continued: episodes ``episodes`` to ``episodes +
    confirm_episodes - 1``), and the choice among them is by the same order over all their
    validation episodes pooled (50 episodes hardly tell 0.96 from 1.00). Without ``select`` a
    claim evaluates the run's ``actor.npz``, the best held-out policy-alone score, which need not
    be the best deployed."""

    controller: str = "sac_astar"
    scenario: str = "long_range"
    episodes: int = 50
    # Away from the test sets (sacnav.evaluate's 2,000,000 on) and the held-out goals (1,000,000 on).
    seed: int = 3_000_000
    confirm_top: int = 0  # 0: no confirmation; else the best this many (>= 2) are scored again
    confirm_episodes: int = 0  # the confirmation's further validation episodes (>= 1 with confirm_top)
    # 0: the best milestone alone; k >= 2: the best k by the same order deployed as one policy, the
    # median of their actions (a snapshot ensemble, sacnav.policy.PolicyEnsemble), in one actor.npz
    ensemble_top: int = 0


@dataclass(frozen=True)
class Ensemble:
    """Each seed ``k`` of an evaluation claim deployed as one policy: the median-action ensemble
    (:class:`~sacnav.policy.PolicyEnsemble`) of the policies that claim ``of`` evaluates
    for the seeds ``members[k]`` (its chosen ``actor.npz`` where it selects, else each run's). The
    groups are disjoint, so the ensembles are independent replicates (the interval across them
    assumes it); the claim's seeds are the groups' indices 0, 1, ..."""

    of: str
    members: tuple[tuple[int, ...], ...]


@dataclass
class Claim:
    key: str
    title: str
    thesis: str
    world: str
    contrasts: list[Contrast]
    kind: str = "train"  # "train" (arms x seeds) or "evaluate" (controllers on trained policies)
    budget: int = 0  # env steps per training run
    milestones: int = 4  # held-out evaluations per run, every budget / milestones steps
    arms: list[str] = field(default_factory=list)  # arm keys "<claim>/<arm>"
    # arm -> the arm whose same-seed weights.pt it starts from (its config's init_from)
    starts_from: dict[str, str] = field(default_factory=dict)
    # kind == "evaluate"
    policies: str = ""  # arm key whose seeds' policies (actor.npz) are evaluated
    controllers: list[str] = field(default_factory=list)
    references: list[str] = field(default_factory=list)  # baselines that need no policy, run once
    references_from: str = ""  # or read another evaluation claim's references (same test sets)
    scenarios: list[str] = field(default_factory=lambda: ["standard"])  # test sets, each evaluated
    overrides: list[str] = field(default_factory=list)
    # Options of the deployment only (shield.*, recovery.*): they leave the episodes and the
    # references without a filter unchanged, so references_from still holds (a filtered reference
    # needs the same shield.*). They apply to this claim's references as well.
    controller_overrides: list[str] = field(default_factory=list)
    # The file beside each seed's actor.npz holding that run's critics (weights.pt), passed as
    # selection.critic for a critic selection (selection.* in controller_overrides); "" none.
    critic: str = ""
    # The seeds this claim runs and judges (a subset of the study's; empty: all of them), for a
    # claim too costly for every seed, such as a long-budget curve.
    seeds: list[int] = field(default_factory=list)
    # Printed under the claim's heading in the report (e.g. why its budget was extended).
    note: str = ""
    # kind == "evaluate": choose each seed's checkpoint by its deployed score on validation episodes
    # (written to results/<study>/<claim>/seed<k>/: selection.csv, selection/, actor.npz).
    select: Selection | None = None
    # kind == "evaluate": each seed an ensemble of another evaluation claim's policies.
    ensemble: Ensemble | None = None
    # kind == "evaluate": deploy the checkpoint that selecting claim chose for each seed (its
    # actor.npz), e.g. the same choice under another controller, without choosing again.
    chosen_by: str = ""

    @property
    def own_arms(self) -> list[str]:
        """Arms trained by this claim (others it only reads, from another claim or study)."""
        return [a for a in self.arms if ":" not in a and a.split("/")[0] == self.key]

    @property
    def eval_every(self) -> int:
        return self.budget // self.milestones


@dataclass
class Study:
    name: str
    seeds: list[int]
    eval_episodes: int
    eval_seed: int
    order: list[str]
    claims: dict[str, Claim]
    report: str = ""  # the report's path from the repository root (conf's ``report``; docs/<name>.md)
    title: str = ""  # the report's heading (conf's ``title``)
    # The seeds of a claim that names none (conf's ``default_seeds``; all of ``seeds`` without it):
    # a study may allow more seeds than most of its claims run.
    default_seeds: list[int] = field(default_factory=list)

    @property
    def kept_weights(self) -> set[str]:
        """Arms whose runs keep ``weights.pt``: other arms start from them (``init_from``), or an
        evaluation claim reads their critics (``critic``)."""
        return ({a for c in self.claims.values() for a in c.starts_from.values()}
                | {c.policies for c in self.claims.values() if c.critic})

    def trainer(self, arm: str) -> Claim | None:
        """The training claim of this study whose runs ``arm`` (an arm key) are; None for another
        study's arm."""
        claim = self.claims.get(arm.split("/", 1)[0]) if ":" not in arm else None
        return claim if claim is not None and claim.kind == "train" else None

    def lineage(self, arm: str) -> list[str]:
        """``arm`` and the arms its runs start from (``starts_from``, each seed from the same seed's
        weights), nearest first."""
        chain = [arm]
        while (trainer := self.trainer(chain[-1])) is not None and chain[-1] in trainer.starts_from:
            start = trainer.starts_from[chain[-1]]
            if start in chain:  # a cycle: no run can start it
                raise ConfigError(f"arm {arm!r} starts from itself: {' <- '.join([*chain, start])}")
            chain.append(start)
        return chain

    def same_runs(self, a: str, b: str) -> bool:
        """Whether seed k of arm ``a`` and seed k of arm ``b`` share a run: the same arm, one
        fine-tuned from the other, or both from the same weights. Their policies then pair by
        seed (a good start makes both sides good), where independent arms compare by Welch."""
        return bool(set(self.lineage(a)) & set(self.lineage(b)))

    def arm_config(self, arm: str) -> str:
        """The ``+arm=`` value of an arm key."""
        return f"{self.name}/{arm}"


def _arm_key(claim: str, arm: str) -> str:
    """``arm`` of ``claim``, ``claim/arm`` of another claim, or ``study:claim/arm`` of another study
    (its runs are read from ``results/<study>/``, never trained here)."""
    return arm if "/" in arm else f"{claim}/{arm}"


def split_arm(arm: str, study: str) -> tuple[str, str]:
    """``(study, "claim/arm")`` of an arm key."""
    return tuple(arm.split(":", 1)) if ":" in arm else (study, arm)  # type: ignore[return-value]


def _with_template(c: dict[str, Any], templates: dict[str, Any], where: str) -> dict[str, Any]:
    """A claim's keys over its ``template:``'s (a template may name one of its own): templates hold
    what claims share (a bench's controllers, scenarios, contrasts); the more specific key wins."""
    seen: list[str] = []
    claim = where
    while "template" in c:
        name = c.pop("template")
        if name not in templates:
            raise ConfigError(f"{where}.template {name!r} is not in templates "
                              f"({', '.join(sorted(templates)) or 'none defined'})")
        if name in seen:
            raise ConfigError(f"{claim}: templates name each other in a loop ({' -> '.join([*seen, name])})")
        seen.append(name)
        c = {**templates[name], **c}
        where = f"templates.{name}"
    return c


def load_study(name: str, conf: Path = CONF) -> Study:
    """Read ``conf/study/<name>.yaml``; :class:`ConfigError` naming what is wrong."""
    from omegaconf import OmegaConf

    path = conf / "study" / f"{name}.yaml"
    if not path.exists():
        known = sorted(p.stem for p in (conf / "study").glob("*.yaml"))
        raise ConfigError(f"unknown study {name!r}; known studies: {', '.join(known) or 'none'}")
    raw: dict[str, Any] = OmegaConf.to_container(OmegaConf.load(path), resolve=True)  # type: ignore[assignment]
    templates: dict[str, Any] = raw.get("templates") or {}
    claims: dict[str, Claim] = {}
    for key, c in raw["claims"].items():
        c = _with_template(dict(c), templates, f"{path}: claims.{key}")
        evaluation = c.get("kind", "train") == "evaluate"
        valid, default = (tuple(EVAL_METRICS), ("success_rate",)) if evaluation else (METRICS, ("final", "mean"))
        contrasts = []
        for x in c.pop("contrasts", []):
            direction = x.get("direction", "positive")
            if direction not in DIRECTIONS:
                raise ConfigError(f"{path}: claims.{key} contrast direction {direction!r}; expected one of "
                                  f"{DIRECTIONS}")
            metrics = tuple(x.get("metrics", default))
            bad = [m for m in metrics if m not in valid]
            if bad:
                raise ConfigError(f"{path}: claims.{key} contrast metrics {bad}; expected some of {valid}")
            contrasts.append(Contrast(_arm_key(key, x["better"]), _arm_key(key, x["worse"]), x["label"], direction,
                                      metrics))
        if c.get("ensemble") is not None:
            e = c["ensemble"]
            try:
                c["ensemble"] = Ensemble(str(e["of"]), tuple(tuple(int(m) for m in g) for g in e["members"]))
            except (KeyError, TypeError, ValueError) as err:
                raise ConfigError(f"{path}: claims.{key}.ensemble must be {{of: <evaluation claim>, members: "
                                  f"[[seeds], ...]}}, got {e!r} ({err})") from err
        arms = [_arm_key(key, a) for a in c.pop("arms", [])]
        starts = {_arm_key(key, a): _arm_key(key, b) for a, b in c.pop("starts_from", {}).items()}
        if c.get("select") is not None:
            try:
                c["select"] = Selection(**c["select"])
            except TypeError as err:
                raise ConfigError(f"{path}: claims.{key}.select: {err}; expected keys of "
                                  f"{', '.join(Selection.__dataclass_fields__)}") from err
        try:
            claims[key] = Claim(key=key, contrasts=contrasts, arms=arms, starts_from=starts, **c)
        except TypeError as err:
            raise ConfigError(f"{path}: claims.{key}: {err}") from err
    seeds = [int(s) for s in raw["seeds"]]
    default_seeds = [int(s) for s in raw.get("default_seeds", seeds)]
    if not default_seeds or any(s not in seeds for s in default_seeds):
        raise ConfigError(f"{path}: default_seeds {default_seeds} must be a non-empty subset of the study's "
                          f"seeds {seeds}")
    study = Study(raw["name"], seeds, int(raw["eval"]["episodes"]), int(raw["eval"]["seed"]),
                  list(raw.get("order", claims)), claims, str(raw.get("report", f"docs/{raw['name']}.md")),
                  str(raw.get("title", f"Reproduction: the study `{raw['name']}`")), default_seeds)
    for c in claims.values():
        bad = [x for x in c.seeds if x not in study.seeds]
        if bad:
            raise ConfigError(f"{path}: claims.{c.key}.seeds {bad} are not among the study's seeds {study.seeds}")
        c.seeds = [int(x) for x in c.seeds] or list(study.default_seeds)
    _check(study, conf, path)
    return study


def _check(study: Study, conf: Path, path: Path) -> None:
    every_arm = {a for c in study.claims.values() for a in c.own_arms}
    for c in study.claims.values():
        if c.kind not in ("train", "evaluate"):
            raise ConfigError(f"{path}: claims.{c.key}.kind {c.kind!r}; expected train or evaluate")
        if c.kind == "train":
            if c.budget < 1 or c.milestones < 1 or c.budget % c.milestones:
                raise ConfigError(f"{path}: claims.{c.key}: budget {c.budget} must be a positive multiple of "
                                  f"milestones {c.milestones}")
            for arm in c.arms:
                owner, key = split_arm(arm, study.name)
                if owner == study.name and arm not in every_arm:
                    raise ConfigError(f"{path}: claims.{c.key} arm {arm!r} is trained by no claim")
                if not (conf / "arm" / owner / f"{key}.yaml").exists():
                    raise ConfigError(f"{path}: arm {arm!r} has no config at conf/arm/{owner}/{key}.yaml")
            names = {x for k in c.contrasts for x in (k.better, k.worse)}
        else:
            owner, key = split_arm(c.policies, study.name)
            trained_here = owner != study.name or c.policies in every_arm
            if not trained_here or not (conf / "arm" / owner / f"{key}.yaml").exists():
                raise ConfigError(f"{path}: claims.{c.key}.policies {c.policies!r} is trained by no claim")
            names = set()  # this claim's controllers and references the contrasts name
            for k in c.contrasts:
                pair = [x.split("/", 1) for x in (k.better, k.worse)]
                own = [name for owner_claim, name in pair if owner_claim == c.key]
                names |= set(own)
                if len(own) == 2:
                    continue
                for owner_claim, name in pair:
                    if owner_claim != c.key:
                        _check_policy_side(study, c, owner_claim, name, path)
                if not own or own[0] not in c.controllers:
                    # A reference runs no policy, and a contrast of two other claims belongs to neither.
                    raise ConfigError(f"{path}: claims.{c.key} contrast {k.label!r} ({k.better} - {k.worse}) must set "
                                      f"one of this claim's controllers {c.controllers} against another claim's "
                                      f"policies")
            refs = list(c.references)
            if c.critic and c.critic not in CRITIC_FILES:
                raise ConfigError(f"{path}: claims.{c.key}.critic {c.critic!r}; expected one of {CRITIC_FILES} "
                                  f"(the run's file holding its critics) or none")
            selecting = any(o.startswith("selection.candidates=") for o in c.controller_overrides)
            if selecting != bool(c.critic):
                raise ConfigError(f"{path}: claims.{c.key}: a critic selection (selection.candidates in "
                                  f"controller_overrides) and critic: weights.pt go together; got critic "
                                  f"{c.critic!r}")
            bad = [o for o in c.controller_overrides if not o.startswith(CONTROLLER_ONLY_KEYS)]
            if bad:
                raise ConfigError(f"{path}: claims.{c.key}.controller_overrides {bad} must set only "
                                  f"{', '.join(k + '*' for k in CONTROLLER_ONLY_KEYS)} (options the "
                                  f"references do not read)")
            if c.references_from:
                other = study.claims.get(c.references_from)
                if other is None or other.kind != "evaluate" or other.scenarios != c.scenarios:
                    raise ConfigError(f"{path}: claims.{c.key}.references_from {c.references_from!r} must be an "
                                      f"evaluation claim with the same scenarios")
                if other.overrides != c.overrides:
                    # The references ran under the other claim's overrides (world, people, navigator):
                    # read beside different ones they would not be the same episodes or controllers.
                    raise ConfigError(f"{path}: claims.{c.key}.overrides {c.overrides} differ from those of "
                                      f"references_from {c.references_from!r} ({other.overrides}); the references "
                                      f"must have run under the same overrides")
                shield = sorted(o for o in c.controller_overrides if o.startswith("shield."))
                behind = [r for r in other.references if r.endswith("_shield")]
                if behind and shield != sorted(o for o in other.controller_overrides if o.startswith("shield.")):
                    # Those references ran behind the other claim's filter: read beside another
                    # filter they would not be the same controllers.
                    raise ConfigError(f"{path}: claims.{c.key} reads {behind} from references_from "
                                      f"{c.references_from!r}, which ran behind a filter set otherwise "
                                      f"({shield} here); give it references of its own")
                refs += other.references
            if not names <= set(c.controllers) | set(refs):
                raise ConfigError(f"{path}: claims.{c.key} contrasts name controllers outside "
                                  f"{c.controllers + refs}")
            from sacnav.navigation.scenarios import SCENARIOS

            bad = [x for x in c.scenarios if x not in SCENARIOS]
            if bad or not c.scenarios:
                raise ConfigError(f"{path}: claims.{c.key}.scenarios {c.scenarios}; expected some of {SCENARIOS}")
            if c.select is not None:
                _check_selection(study, c, path)
            if c.ensemble is not None:
                _check_ensemble(study, c, path)
            if c.chosen_by:
                _check_chosen_by(study, c, path)
            continue
        if not names <= set(c.arms):
            raise ConfigError(f"{path}: claims.{c.key} contrasts name arms outside {c.arms}: "
                              f"{sorted(names - set(c.arms))}")
    unknown = set(study.order) - set(study.claims)
    if unknown:
        raise ConfigError(f"{path}: order names unknown claims {sorted(unknown)}")
    # A claim left out of order would be neither run by default nor reported.
    left_out = [k for k in study.claims if k not in study.order]
    if left_out:
        raise ConfigError(f"{path}: order leaves out claims {left_out}; list each claim there (it sets what "
                          f"a study run without --claims does first and the report's order)")


def _check_selection(study: Study, c: Claim, path: Path) -> None:
    """A selection's controller and test set exist, its runs keep their milestone networks (trained
    by this study), and its validation episodes are none of the test sets' or held-out goals'."""
    from sacnav.navigation.evaluation import EvaluateConfig
    from sacnav.navigation.scenarios import SCENARIOS

    s, where = c.select, f"{path}: claims.{c.key}.select"
    assert s is not None
    if s.controller not in c.controllers:
        raise ConfigError(f"{where}.controller {s.controller!r}; expected one of the claim's controllers "
                          f"{c.controllers}")
    if s.scenario not in SCENARIOS:
        raise ConfigError(f"{where}.scenario {s.scenario!r}; expected one of {SCENARIOS}")
    if s.episodes < 1:
        raise ConfigError(f"{where}.episodes must be >= 1, got {s.episodes!r}")
    if s.confirm_top == 0 and s.confirm_episodes != 0:
        raise ConfigError(f"{where}.confirm_episodes={s.confirm_episodes!r} with confirm_top=0; set confirm_top "
                          f"(>= 2 milestones scored again) or leave confirm_episodes at 0")
    if s.confirm_top != 0 and not (s.confirm_top >= 2 and s.confirm_episodes >= 1):
        raise ConfigError(f"{where}: confirm_top must be 0 (no confirmation) or >= 2 with confirm_episodes >= 1, "
                          f"got confirm_top={s.confirm_top!r}, confirm_episodes={s.confirm_episodes!r}")
    if s.ensemble_top != 0:
        trainer = study.trainer(c.policies)
        most = min(s.confirm_top or trainer.milestones, trainer.milestones) if trainer is not None else 0
        if not 2 <= s.ensemble_top <= most:
            raise ConfigError(f"{where}.ensemble_top must be 0 (the best alone) or 2 to {most} (the milestones "
                              f"{'confirmed' if s.confirm_top else 'kept'}), got {s.ensemble_top!r}")
        if c.critic:
            raise ConfigError(f"{where}.ensemble_top={s.ensemble_top}: an ensemble has no critics of its own; "
                              f"drop critic: {c.critic}")
    owner, _ = split_arm(c.policies, study.name)
    if owner != study.name:
        raise ConfigError(f"{where}: policies {c.policies!r} are trained by study {owner!r}; a selection reads "
                          f"the milestone networks of runs this study trains")
    values = {o.split("=", 1)[0]: o.split("=", 1)[1] for o in c.overrides if "=" in o}
    try:
        test = (int(values.get("seed", EvaluateConfig.seed)), int(values.get("episodes", EvaluateConfig.episodes)))
    except ValueError as err:
        raise ConfigError(f"{path}: claims.{c.key}.overrides: seed and episodes must be integers ({err})") from err
    for name, (first, count) in {"the test sets": test, "the held-out goals": (study.eval_seed,
                                                                               study.eval_episodes)}.items():
        # A filtered test set (same_room, long_range) skips seeds, so it reaches past first + count:
        # every family of seeds is given SEED_FAMILY of them.
        last = first + max(count, SEED_FAMILY) - 1
        n = s.episodes + s.confirm_episodes
        if s.seed <= last and first < s.seed + n:
            raise ConfigError(f"{where}: validation seeds {s.seed}..{s.seed + n - 1} overlap "
                              f"{name}' seeds ({first}..{last}); choose a seed outside them")


def _check_chosen_by(study: Study, c: Claim, path: Path) -> None:
    """A claim deploying another's choices: that claim selects among the same runs, for every
    seed this one evaluates, and this one neither selects nor ensembles itself."""
    where = f"{path}: claims.{c.key}.chosen_by"
    other = study.claims.get(c.chosen_by)
    if other is None or other.kind != "evaluate" or other.select is None:
        raise ConfigError(f"{where} {c.chosen_by!r} must be an evaluation claim with select:")
    if other.policies != c.policies:
        raise ConfigError(f"{where} {c.chosen_by!r} chooses among {other.policies!r}, the claim's policies are "
                          f"{c.policies!r}; name the same arm")
    if c.select is not None or c.ensemble is not None or c.critic:
        raise ConfigError(f"{where}: the claim deploys what {c.chosen_by!r} chose; select, ensemble and critic "
                          f"do not apply")
    missing = sorted(set(c.seeds) - set(other.seeds))
    if missing:
        raise ConfigError(f"{where}: seeds {missing} are not chosen by {c.chosen_by!r} (its seeds: {other.seeds})")


def _check_ensemble(study: Study, c: Claim, path: Path) -> None:
    """An ensemble claim's groups: disjoint, of two or more seeds that the claim ``of`` (an
    evaluation claim of the same policies) evaluates; its own seeds are the groups' indices."""
    e, where = c.ensemble, f"{path}: claims.{c.key}.ensemble"
    assert e is not None
    other = study.claims.get(e.of)
    if other is None or other.kind != "evaluate" or other.ensemble is not None:
        raise ConfigError(f"{where}.of {e.of!r} must be an evaluation claim of single policies")
    if other.policies != c.policies:
        raise ConfigError(f"{where}.of {e.of!r} evaluates {other.policies!r}, the claim's policies are "
                          f"{c.policies!r}; name the same arm")
    if c.select is not None or c.critic:
        raise ConfigError(f"{where}: an ensemble takes the members {e.of!r} chose; select and critic do not apply")
    if not e.members or any(len(g) < 2 for g in e.members):
        raise ConfigError(f"{where}.members {[list(g) for g in e.members]}: each group needs 2 or more seeds")
    flat = [m for g in e.members for m in g]
    if len(set(flat)) != len(flat):
        raise ConfigError(f"{where}.members {[list(g) for g in e.members]} share seeds; the groups must be "
                          f"disjoint (independent ensembles)")
    missing = sorted(set(flat) - set(other.seeds))
    if missing:
        raise ConfigError(f"{where}.members name seeds {missing} that {e.of!r} does not evaluate "
                          f"(its seeds: {other.seeds})")
    if c.seeds != list(range(len(e.members))):
        raise ConfigError(f"{where}: the claim's seeds {c.seeds} must be the groups' indices "
                          f"{list(range(len(e.members)))} (set seeds: to them)")


def _check_policy_side(study: Study, c: Claim, other_key: str, controller: str, path: Path) -> None:
    """A contrast side ``<other claim>/<controller>``: that claim's policies under the same
    controller, on the same episodes (same scenarios, and overrides alike but for navigator and
    controller settings), so that two levers' policies, or two deployments of the same policies,
    can be compared where they are deployed."""
    other = study.claims.get(other_key)
    if other is None or other.kind != "evaluate":
        raise ConfigError(f"{path}: claims.{c.key} contrast names {other_key}/{controller}, but {other_key!r} is "
                          f"not an evaluation claim")
    if controller not in other.controllers:
        raise ConfigError(f"{path}: claims.{c.key} contrast names {other_key}/{controller}; {other_key!r} "
                          f"evaluates its policies with {other.controllers} only")
    if other.scenarios != c.scenarios or _episode_overrides(other.overrides) != _episode_overrides(c.overrides):
        raise ConfigError(f"{path}: claims.{c.key} contrast names {other_key}/{controller}, whose claim ran other "
                          f"episodes (scenarios {other.scenarios}, overrides {other.overrides}; here "
                          f"{c.scenarios}, {c.overrides})")
    if (c.ensemble is not None or other.ensemble is not None) and min(len(c.seeds), len(other.seeds)) == 1:
        # A one-seed side pairs with the same seed of the other (report.one_seed); an ensemble's seed k
        # is a group of runs, so the pair would mean nothing.
        raise ConfigError(f"{path}: claims.{c.key} contrast names {other_key}/{controller}: an ensemble claim and a "
                          f"claim of one seed do not pair; give the one-seed side more seeds, or contrast the "
                          f"ensemble with its references only")


def _episode_overrides(overrides: list[str]) -> list[str]:
    """The overrides that decide a test set's episodes (all but :data:`DEPLOYMENT_KEYS`)."""
    return [o for o in overrides if not o.startswith(DEPLOYMENT_KEYS)]


def parse_selection(text: str | None, valid: list[Any], what: str) -> list[Any]:
    """``"3,4"`` or ``"0-2"`` (or None: all) as a subset of ``valid``, in ``valid``'s order."""
    if text is None:
        return list(valid)
    chosen: set[str] = set()
    for part in text.split(","):
        part = part.strip()
        if "-" in part:
            lo, hi = part.split("-", 1)
            try:
                chosen |= {str(i) for i in range(int(lo), int(hi) + 1)}
            except ValueError as err:
                raise ConfigError(f"bad {what} range {part!r}; expected e.g. 0-2") from err
        elif part:
            chosen.add(part)
    by_name = {str(v).removeprefix("claim"): v for v in valid} | {str(v): v for v in valid}
    bad = sorted(c for c in chosen if c not in by_name)
    if bad:
        raise ConfigError(f"unknown {what} {', '.join(bad)}; valid: {', '.join(str(v) for v in valid)}")
    picked = {by_name[c] for c in chosen}
    return [v for v in valid if v in picked]
