"""The study runner: verdicts on synthetic numbers, the skip-completed logic, every arm's config,
a report from fixture results, and a miniature study end to end through the joblib launcher."""

from __future__ import annotations

import csv
import dataclasses
import json
import re
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from sacnav.config import ConfigError
from sacnav.study.__main__ import main as study_main
from sacnav.study.report import collect, write_report
from sacnav.study.runs import clean_partial, estimated_run_seconds, makespan, run_dir, run_status, sweeps
from sacnav.study.spec import CONF, load_study, parse_selection, split_arm
from sacnav.study.stats import (
    StudyError,
    paired_difference,
    seeded_values,
    verdict,
    welch_difference,
)
from sacnav.study.verify import episodes_to_check, row_differences

# ---------------------------------------------------------------------- verdicts


def test_welch_difference_matches_scipy():
    from scipy import stats

    a, b = [0.8, 0.7, 0.9, 0.75, 0.85], [0.5, 0.6, 0.4, 0.55, 0.3]
    d = welch_difference(a, b)
    res = stats.ttest_ind(a, b, equal_var=False)
    ci = res.confidence_interval(0.95)
    assert d.value == pytest.approx(np.mean(a) - np.mean(b))
    assert (d.low, d.high) == pytest.approx((ci.low, ci.high))


def test_verdict_holds_contradicted_inconclusive():
    better, worse = [0.8, 0.7, 0.9, 0.75, 0.85], [0.5, 0.6, 0.4, 0.55, 0.3]
    assert verdict(welch_difference(better, worse)) == "holds"
    assert verdict(welch_difference(worse, better)) == "contradicted"
    assert verdict(welch_difference([0.5, 0.9, 0.1, 0.6, 0.4], [0.4, 0.8, 0.2, 0.7, 0.3])) == "inconclusive"
    assert verdict(welch_difference(better, worse), "none") == "no claim"


def test_verdict_ties():
    # Equal constant arms: a zero-width interval at 0 is a tie, not a finding.
    tie = welch_difference([0.5] * 5, [0.5] * 5)
    assert (tie.value, tie.low, tie.high) == (0.0, 0.0, 0.0)
    assert verdict(tie) == "inconclusive"
    # Constant but different arms: the interval is a point away from 0.
    assert verdict(welch_difference([0.6] * 5, [0.5] * 5)) == "holds"


def test_paired_difference_is_one_sample_t():
    from scipy import stats

    x = [0.4, 0.5, 0.45, 0.6, 0.3]
    d = paired_difference(x)
    ci = stats.ttest_1samp(x, 0.0).confidence_interval(0.95)
    assert (d.low, d.high) == pytest.approx((ci.low, ci.high))
    assert verdict(d) == "holds"


def test_spread_counts_every_change_and_drop_only_the_falls():
    from sacnav.study.stats import RunCurve

    steps = np.arange(1, 5) * 100
    curve = RunCurve(steps, np.array([0.1, 0.5, 0.3, 0.6]), np.zeros(4), np.zeros(4), steps, steps, steps)
    assert curve.spread == pytest.approx((0.4 + 0.2 + 0.3) / 3)
    assert curve.drop == pytest.approx(0.2 / 3)
    flat = RunCurve(steps, np.full(4, 0.05), np.zeros(4), np.zeros(4), steps, steps, steps)
    rising = RunCurve(steps, np.array([0.1, 0.3, 0.5, 0.7]), np.zeros(4), np.zeros(4), steps, steps, steps)
    assert flat.spread == 0.0 and rising.spread == pytest.approx(0.2)
    assert flat.drop == rising.drop == 0.0


def test_speed_up_to_the_worse_arms_final_success_at_milestone_resolution():
    from sacnav.study.stats import RunCurve, reach, speed_up

    steps = np.arange(1, 5) * 100

    def curve(success, episodes_per_step=0.1, hz=5.0):
        return RunCurve(steps, np.asarray(success, float), np.zeros(4), np.zeros(4), steps,
                        steps * episodes_per_step, steps / hz)

    # worse: mean final 0.4, first reached at its last milestone (400 steps, 40 episodes, 80 s)
    worse = [curve([0.0, 0.1, 0.2, 0.3]), curve([0.1, 0.2, 0.3, 0.5])]
    # better: mean 0.45 at its second milestone (200 steps), with episodes twice as long
    better = [curve([0.1, 0.4, 0.6, 0.7], 0.05), curve([0.1, 0.5, 0.7, 0.8], 0.05)]
    s = speed_up(better, worse)
    assert s.level == pytest.approx(0.4) and s.bound == "="
    assert s.ratios == pytest.approx({"steps": 2.0, "episodes": 4.0, "seconds": 2.0})
    # Reached by the first milestone: perhaps sooner, so the ratio is a lower bound.
    fast = [curve([0.5, 0.6, 0.7, 0.8])]
    s = speed_up(fast, worse)
    assert s.bound == ">=" and s.ratios["steps"] == pytest.approx(4.0) and s.better.at_first
    # Never there: slower than the worse arm, the ratio against its whole budget an upper bound.
    slow = [curve([0.0, 0.1, 0.1, 0.2])]
    s = speed_up(slow, worse)
    assert s.better is None and s.bound == "<=" and s.ratios["steps"] == pytest.approx(1.0)
    # The worse arm there by its first milestone and the better one later: an upper bound.
    s = speed_up(better, [curve([0.3, 0.3, 0.3, 0.3])])
    assert s.bound == "<=" and s.ratios["steps"] == pytest.approx(0.5)
    # Both there by the first milestone: no ratio at all.
    assert speed_up(fast, [curve([0.3, 0.3, 0.3, 0.3])]).bound is None
    assert reach(worse, 0.9) is None
    with pytest.raises(StudyError, match="at least one run"):
        reach([], 0.5)


def test_missing_seed_is_refused_with_a_clear_message():
    with pytest.raises(StudyError, match=r"arm claim1/a: seed\(s\) 3 missing \(have 0, 1, 2, 4\)"):
        seeded_values("claim1/a", {0: 0.1, 1: 0.2, 2: 0.3, 4: 0.5}, [0, 1, 2, 3, 4])
    with pytest.raises(StudyError, match="at least 2 seeds"):
        welch_difference([0.5], [0.4, 0.3])


# ---------------------------------------------------------------------- the study definition


def test_thesis_study_loads_with_every_claim():
    study = load_study("thesis")
    assert set(study.claims) == {"claim1", "claim2", "claim3", "claim4", "claim5", "claim1_extended"}
    assert study.seeds == [0, 1, 2, 3, 4]
    assert study.claims["claim3"].budget == 80_000 and study.claims["claim4"].budget == 56_000
    assert study.claims["claim1"].budget == study.claims["claim2"].budget == 60_000
    # Claim 1 extended once, every arm together (its arms had neither separated nor plateaued).
    extended = study.claims["claim1_extended"]
    assert extended.budget == 4 * 60_000 and [a.split("/")[1] for a in extended.arms] == [
        a.split("/")[1] for a in study.claims["claim1"].arms]
    assert all(c.milestones >= 4 for c in study.claims.values() if c.kind == "train")
    # claim 4 starts from claim 3's 5 Hz weights; claim 5 evaluates them: both kept.
    assert study.kept_weights == {"claim3/action_freq_5hz"}


def test_each_study_writes_its_own_report(tmp_path, monkeypatch):
    """Without --report a study writes the report its config names, so running the navigator study
    never overwrites the thesis's docs/reproduction.md."""
    assert load_study("thesis").report == "docs/reproduction.md"
    assert load_study("navigator").report == "docs/navigator.md"
    assert load_study("smoke").report == "docs/smoke.md"  # the default: docs/<name>.md
    monkeypatch.chdir(tmp_path)
    assert study_main(["navigator", "--report-only", "--results", str(tmp_path / "results")]) == 0
    assert [p.name for p in (tmp_path / "docs").iterdir()] == ["navigator.md"]
    text = (tmp_path / "docs" / "navigator.md").read_text()
    assert text.startswith(f"# {load_study('navigator').title}\n") and "**pending**" in text


def test_unknown_study_and_bad_selection():
    with pytest.raises(ConfigError, match=r"unknown study 'nope'; known studies: .*thesis"):
        load_study("nope")
    assert parse_selection("3,4", ["claim3", "claim4", "claim5"], "claims") == ["claim3", "claim4"]
    assert parse_selection("0-2", [0, 1, 2, 3, 4], "seeds") == [0, 1, 2]
    with pytest.raises(ConfigError, match="unknown seeds 7"):
        parse_selection("7", [0, 1, 2], "seeds")


def _navigator_conf(tmp_path: Path) -> tuple[Path, str]:
    """A conf/ under ``tmp_path`` with the arms and an empty study/ folder, and the navigator
    study's text, for tests that write a changed copy of it."""
    import shutil

    conf = tmp_path / "conf"
    shutil.copytree(CONF / "arm", conf / "arm")
    (conf / "study").mkdir()
    return conf, (CONF / "study" / "navigator.yaml").read_text()


def _refused(conf: Path, text: str, old: str, new: str, match: str) -> None:
    """The navigator study with ``old`` (once in ``text``) replaced by ``new`` fails to load,
    with a :class:`ConfigError` matching ``match``."""
    assert text.count(old) == 1, old
    (conf / "study" / "navigator.yaml").write_text(text.replace(old, new))
    with pytest.raises(ConfigError, match=match):
        load_study("navigator", conf=conf)


def test_references_from_a_claim_with_other_overrides_is_refused(tmp_path):
    """A bench that reads another's references must share its overrides: dwa_astar with 4 m
    via-points is not the reference of a bench run with navigator.via_spacing=1.0."""
    conf, text = _navigator_conf(tmp_path)
    assert load_study("navigator").claims["bench_goal_4m_via1m"].references_from == "bench_thesis_via1m"
    (conf / "study" / "navigator.yaml").write_text(text)
    load_study("navigator", conf=conf)  # the shipped study passes
    _refused(conf, text, "policies: goal_4m/nav_goal_4m\n    references_from: bench_thesis_via1m",
             "policies: goal_4m/nav_goal_4m\n    references_from: bench_thesis",
             r"claims.bench_goal_4m_via1m.overrides .*via_spacing=1.0.* differ from those of references_from "
             r"'bench_thesis'")


def test_references_behind_another_filter_are_refused(tmp_path):
    """dwa_astar_shield run behind a filter with a 0.45 m berth is not the reference of a hybrid
    without one: reading it through references_from is refused, naming the claim."""
    conf, text = _navigator_conf(tmp_path)
    old = ("policies: thesis:claim4/transfer_from_5hz\n    references_from: \"\"\n"
           "    references: [dwa_astar, dwa_astar_shield]\n    overrides: [env=restaurant, episodes=400")
    # bench_restaurant_thesis_hybrid_400, with references of its own
    _refused(conf, text, old, old.replace('references_from: ""', "references_from: bench_restaurant_thesis_berth_400")
             .replace("[dwa_astar, dwa_astar_shield]", "[]"),
             r"claims.bench_restaurant_thesis_hybrid_400 reads \['dwa_astar_shield'\] from references_from "
             r"'bench_restaurant_thesis_berth_400'")


def test_claim_template_fills_keys_the_claim_leaves_out(tmp_path):
    """A bench claim takes its template's keys, its own win, and an unknown template is named."""
    bench = load_study("navigator").claims["bench_thesis_via05"]
    assert bench.kind == "evaluate" and bench.controllers == ["sac", "sac_astar"]
    assert bench.scenarios == ["long_range", "standard", "same_room"]
    assert [c.label for c in bench.contrasts] == ["sac_astar - dwa_astar"]
    assert bench.overrides[-1] == "navigator.reach_radius=0.25"  # its own key, not the template's
    restaurant = load_study("navigator").claims["bench_restaurant_social_sf"]
    assert restaurant.scenarios == ["standard"]
    assert "collision_pedestrian_rate" in restaurant.contrasts[0].metrics

    conf, text = _navigator_conf(tmp_path)
    own = text.replace("  bench_thesis_hybrid_via05:\n    template: two_rooms_hybrid_bench\n",
                       "  bench_thesis_hybrid_via05:\n    template: two_rooms_hybrid_bench\n"
                       "    controllers: [sac_astar, sac_astar_shield]\n")
    assert own != text
    (conf / "study" / "navigator.yaml").write_text(own)
    hybrid = load_study("navigator", conf=conf).claims["bench_thesis_hybrid_via05"]
    assert hybrid.controllers == ["sac_astar", "sac_astar_shield"]
    assert hybrid.controller_overrides[0] == "shield.predict_moving=true"  # two templates down
    (conf / "study" / "navigator.yaml").write_text(text.replace("    template: two_rooms_bench\n",
                                                                "    template: two_room_bench\n", 1))
    names = ", ".join(sorted(OmegaConf.load(CONF / "study" / "navigator.yaml").templates))
    assert "two_rooms_bench, " in names
    with pytest.raises(ConfigError, match=rf"template 'two_room_bench' is not in templates \({re.escape(names)}\)"):
        load_study("navigator", conf=conf)
    # The social-force hybrid bench takes the hybrid bench's controller and options, its own people.
    hybrid_sf = load_study("navigator").claims["bench_restaurant_thesis_hybrid_sf_via05"]
    assert hybrid_sf.controllers == ["sac_astar_shield"]
    assert "shield.predict_moving=true" in hybrid_sf.controller_overrides
    assert "env.pedestrians.model=social_force" in hybrid_sf.overrides and hybrid_sf.seeds == [0, 1, 2, 3, 4]
    assert hybrid_sf.references_from == "bench_restaurant_thesis_sf_via05"
    # A template may name another: the 0.5 m bench takes the two_rooms bench's keys and adds its own.
    via05 = load_study("navigator").claims["bench_smooth_via05"]
    assert via05.controllers == ["sac", "sac_astar"] and via05.references_from == "bench_thesis_via05"
    # A lever's bench (two_rooms_lever_bench_via05) also reads the thesis policies' rows there.
    assert [c.worse for c in via05.contrasts] == ["bench_smooth_via05/dwa_astar", "bench_thesis_via05/sac_astar",
                                                  "bench_thesis_via05/sac"]
    assert "navigator.via_spacing=0.5" in via05.overrides and via05.seeds == [0, 1, 2]
    looped = text.replace("  two_rooms_bench:\n", "  two_rooms_bench:\n    template: two_rooms_bench_via05\n", 1)
    assert looped != text
    (conf / "study" / "navigator.yaml").write_text(looped)
    with pytest.raises(ConfigError, match=r"claims.bench_thesis: templates name each other in a loop "
                                          r"\(two_rooms_bench -> two_rooms_bench_via05 -> two_rooms_bench\)"):
        load_study("navigator", conf=conf)


THESIS_ARMS = [a for c in load_study("thesis").claims.values() for a in c.own_arms]
NAVIGATOR_ARMS = [a for c in load_study("navigator").claims.values() for a in c.own_arms]
SWEEP_WEIGHTS = "${hydra:sweep.dir}/thesis/claim3/action_freq_5hz/seed${seed}/weights.pt"
# Navigator arm -> the arm (study:claim/arm) whose same-seed weights it starts from.
NAVIGATOR_STARTS = {a: b for c in load_study("navigator").claims.values() for a, b in c.starts_from.items()}


def _compose(*overrides: str):
    """The composed Hydra config and its unresolved ``init_from`` (set to None: Hydra resolves
    ``hydra:sweep.dir`` only at run time)."""
    from hydra import compose, initialize_config_dir

    from sacnav.conf_store import register_configs

    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=list(overrides))
    init = OmegaConf.to_container(cfg, resolve=False)["init_from"]
    cfg.init_from = None
    return cfg, init


@pytest.mark.parametrize("arm", THESIS_ARMS)
def test_every_thesis_arm_composes_into_a_valid_config(arm):
    from sacnav.training import run_config_from_hydra

    cfg, init = _compose(f"+arm=thesis/{arm}", "seed=3")
    assert init == (SWEEP_WEIGHTS if arm == "claim4/transfer_from_5hz" else None)
    config = run_config_from_hydra(cfg)
    assert config.train.seed == 3
    expected = {"claim1": "empty", "claim1_extended": "empty", "claim2": "empty", "claim3": "two_rooms",
                "claim4": "restaurant"}
    assert config.env.world == expected[arm.split("/")[0]]
    if arm == "claim3/action_freq_20hz_matched_horizon":
        assert config.env.control_hz == 20 and config.env.task.max_episode_steps == 3200
        assert config.agent.gamma == pytest.approx(0.995**0.25)
    if arm == "claim2/setup2_coupled_only":
        # One factor changed from setup 2: the action coupling.
        assert config.env.action.mode == "coupled"
        assert config.env.observation.encoders == "wheel_speed" and config.env.reward.mode == "eq4_7"


@pytest.mark.parametrize("arm", NAVIGATOR_ARMS)
def test_every_navigator_arm_composes_into_its_preset(arm):
    from sacnav.training import run_config_from_hydra

    cfg, init = _compose(f"+arm=navigator/{arm}", "seed=2")
    preset, _ = _compose(f"+experiment={arm.split('/')[1]}", "seed=2")
    # The restaurant levers start from two_rooms weights (the thesis's, or for restaurant_headroom
    # the headroom lever's, trained with the same action box), as the thesis's claim 4 does; the
    # smooth_finetune levers from the smooth lever's, smooth_select_finetune from smooth_select's.
    fine_tune = arm.startswith(("restaurant", "smooth_finetune", "smooth_select_finetune"))
    assert fine_tune == (arm in NAVIGATOR_STARTS)
    if arm in NAVIGATOR_STARTS:
        study, source = split_arm(NAVIGATOR_STARTS[arm], "navigator")
        assert init == f"${{hydra:sweep.dir}}/{study}/{source}/seed${{seed}}/weights.pt"
    else:
        assert init is None
    assert NAVIGATOR_STARTS.get("restaurant_social/nav_restaurant_social") == "thesis:claim3/action_freq_5hz"
    config = run_config_from_hydra(cfg)
    # The study's arm is the documented preset, nothing added.
    assert config == run_config_from_hydra(preset)
    assert config.env.world == ("restaurant" if arm.startswith("restaurant") else "two_rooms")
    if arm.startswith("restaurant"):
        expected = "social_force" if arm.startswith("restaurant_social") else "random_walk"
        assert config.env.pedestrians.model == expected
    # One factor changed from the thesis's arm (two_rooms or the restaurant transfer): the action
    # box, the motion entries or the reward.
    one_factor = {"headroom": ("action", lambda e: e.action.headroom == 1.5),
                  "motion": ("observation", lambda e: e.observation.motion),
                  "smooth": ("reward", lambda e: e.reward.mode == "eq4_8_smooth"),
                  "turn": ("reward", lambda e: e.reward.turn_weight > 0)}
    lever = arm.split("/")[0].removeprefix("restaurant_")
    if lever in one_factor:
        base = "claim4/transfer_from_5hz" if arm.startswith("restaurant") else "claim3/action_freq_5hz"
        thesis = run_config_from_hydra(_compose(f"+arm=thesis/{base}", "seed=2")[0])
        group, changed = one_factor[lever]
        assert changed(config.env) and not changed(thesis.env)
        assert dataclasses.replace(config.env, **{group: getattr(thesis.env, group)}) == thesis.env
        assert config.agent == thesis.agent and config.train.total_steps == thesis.train.total_steps
    if arm == "restaurant_goal_4m/nav_restaurant_goal_4m":
        # One factor changed from the thesis's transfer: the training goals.
        thesis, _ = _compose("+arm=thesis/claim4/transfer_from_5hz", "seed=2")
        transfer = run_config_from_hydra(thesis)
        assert config.env.task.goal_distance == (1.0, 4.0) and transfer.env.task.goal_distance == (1.0, np.inf)
        assert dataclasses.replace(config.env, task=transfer.env.task) == transfer.env
        assert config.agent == transfer.agent and config.train.total_steps == transfer.train.total_steps


# ---------------------------------------------------------------------- skip-completed logic


def _write_csv(path: Path, rows: list[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _fake_run(path: Path, budget: int, milestones: int, success: list[float], control_hz: float = 5.0,
              actor: bool = True) -> None:
    every = budget // milestones
    steps = [every * (i + 1) + (37 if i + 1 < milestones else 0) for i in range(milestones)]
    _write_csv(path / "eval.csv", [{"step": s, "episodes": 100, "return": 0.0, "return_std": 0.0, "length": 100.0,
                                    "success_rate": v, "collision_rate": (1 - v) / 2, "timeout_rate": (1 - v) / 2}
                                   for s, v in zip(steps, success, strict=True)])
    _write_csv(path / "train.csv", [{"step": s, "episode": i + 1} for i, s in enumerate(range(400, budget + 1, 400))])
    (path / ".hydra").mkdir(parents=True, exist_ok=True)
    (path / ".hydra" / "config.yaml").write_text(f"env:\n  control_hz: {control_hz}\n")
    if actor:
        (path / "actor.npz").write_bytes(b"x")


def test_complete_partial_and_missing_runs(tmp_path):
    study = load_study("thesis")
    claim = study.claims["claim3"]
    arm = "claim3/action_freq_5hz"
    _fake_run(run_dir(tmp_path, study, arm, 0), claim.budget, 4, [0.1, 0.2, 0.3, 0.4])
    _fake_run(run_dir(tmp_path, study, arm, 1), claim.budget, 4, [0.1, 0.2, 0.3, 0.4], actor=False)
    partial = run_dir(tmp_path, study, arm, 2)
    _fake_run(partial, claim.budget, 4, [0.1, 0.2, 0.3, 0.4])
    rows = list(csv.DictReader((partial / "eval.csv").open()))[:2]
    _write_csv(partial / "eval.csv", rows)  # killed after its second evaluation
    states = {s: run_status(tmp_path, study, claim, arm, s).state for s in range(4)}
    assert states == {0: "complete", 1: "partial", 2: "partial", 3: "missing"}
    statuses = [run_status(tmp_path, study, claim, a, s) for a in claim.own_arms for s in study.seeds]
    groups = sweeps(statuses)
    # Complete runs are never relaunched; the others group into as few arm x seed products as fit.
    assert (["claim3/action_freq_5hz"], [1, 2, 3, 4]) in groups
    assert (["claim3/action_freq_20hz", "claim3/action_freq_20hz_matched_horizon"], [0, 1, 2, 3, 4]) in groups
    assert sum(len(a) * len(s) for a, s in groups) == 14
    # A partial run without a checkpoint is redone from nothing; with one it is continued.
    (partial / "checkpoints").mkdir()
    (partial / "checkpoints" / "last.pt").write_bytes(b"x")
    clean_partial(run_status(tmp_path, study, claim, arm, 2))
    assert (partial / "eval.csv").exists()
    no_ckpt = run_status(tmp_path, study, claim, arm, 1)
    clean_partial(no_ckpt)
    assert not no_ckpt.path.exists()


def test_dry_run_lists_only_unfinished_runs(tmp_path, capsys):
    study = load_study("thesis")
    claim = study.claims["claim3"]
    for seed in study.seeds:
        _fake_run(run_dir(tmp_path, study, "claim3/action_freq_5hz", seed), claim.budget, 4, [0.1, 0.2, 0.3, 0.4])
    assert study_main(["thesis", "--claims", "3", "--results", str(tmp_path), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "claim3: 5 of 15 runs complete; to run: 10 x 80000 steps" in out
    assert "action_freq_5hz/seed" not in out and "claim3/action_freq_20hz/seed4 (missing)" in out


def test_estimates_use_the_claims_runs_then_the_studys_and_wall_time_is_a_makespan(tmp_path, capsys):
    study = load_study("thesis")
    claim1, claim3 = study.claims["claim1"], study.claims["claim3"]

    def timed(arm: str, seed: int, budget: int, wall_s: float) -> None:
        path = run_dir(tmp_path, study, arm, seed)
        _fake_run(path, budget, 4, [0.1, 0.2, 0.3, 0.4])
        (path / "run_info.json").write_text(json.dumps({"steps": budget, "wall_s": wall_s}))

    for seed, wall in enumerate([800.0, 1600.0, 2400.0]):  # 0.01, 0.02, 0.03 s per step: median 0.02
        timed("claim3/action_freq_5hz", seed, claim3.budget, wall * claim3.budget / 80_000)
    # claim 1 has no runs of its own yet: the study's median rate, 0.02 s per step
    statuses = [run_status(tmp_path, study, claim1, a, s) for a in claim1.own_arms for s in study.seeds]
    assert estimated_run_seconds(tmp_path, study, claim1, statuses) == pytest.approx([0.02 * claim1.budget] * 10)
    timed("claim1/setup1_angle_decoupled", 0, claim1.budget, 0.05 * claim1.budget)  # its own rate wins
    statuses = [run_status(tmp_path, study, claim1, a, s) for a in claim1.own_arms for s in study.seeds]
    assert estimated_run_seconds(tmp_path, study, claim1, statuses) == pytest.approx([0.05 * claim1.budget] * 9)
    # 9 equal runs on 2 slots take 5 run-lengths; one run takes its own length however many jobs
    assert makespan([3.0] * 9, 2) == 15.0 and makespan([7.0], 2) == 7.0 and makespan([4, 3, 3, 2], 2) == 6.0
    assert makespan([], 2) == 0.0
    assert study_main(["thesis", "--claims", "1", "--results", str(tmp_path), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert f"about {0.05 * claim1.budget * 9 / 3600:.1f} h of compute, {0.05 * claim1.budget * 5 / 3600:.1f} h " \
           "of wall time with 2 job(s)" in out


def test_evaluation_times_are_estimated_from_the_studys_recorded_ones(tmp_path, capsys):
    """An evaluation's time is the median recorded seconds per episode of its controller, world and
    test set, times its episodes; one with no recorded time is named, not guessed. ``--verify
    --dry-run`` prices the chosen episodes' committed steps at the recorded seconds per step."""
    base = tmp_path / "thesis" / "claim5"
    for seed, sac_s in ((0, 100.0), (1, 200.0)):  # sac: 1.0 and 2.0 s per episode, sac_astar 3.0
        folder = base / f"seed{seed}"
        folder.mkdir(parents=True)
        entries = [{"controller": name, "world": "two_rooms", "scenario": "long_range", "episodes": 100,
                    "compute": {"seconds": t, "steps": steps}}
                   for name, t, steps in (("sac", sac_s, 10_000), ("sac_astar", 300.0, 10_000))]
        (folder / "summary.json").write_text(json.dumps(entries))
        outcome = "timeout" if seed == 0 else "success"
        _write_csv(folder / "episodes.csv", [
            {"controller": "sac", "world": "two_rooms", "scenario": "long_range", "episode": 0, "outcome": outcome,
             "steps": 5000},
            {"controller": "sac_astar", "world": "two_rooms", "scenario": "long_range", "episode": 0,
             "outcome": "success", "steps": 4000},
            {"controller": "sac", "world": "two_rooms", "scenario": "long_range", "episode": 1, "outcome": "success",
             "steps": 30}])
    assert study_main(["thesis", "--claims", "5", "--results", str(tmp_path), "--dry-run"]) == 0
    out = capsys.readouterr().out
    # Seeds 2-4 (blocked: no policy yet) at (1.5 + 3.0) s x 100 episodes each; the references untimed.
    assert ("claim5: 4 evaluation(s) to run: claim5/seed2 (blocked), claim5/seed3 (blocked), claim5/seed4 "
            "(blocked), claim5/references (missing); about 22 min of compute (not counted: dwa_astar on two_rooms "
            "long_range, pure_pursuit_astar on two_rooms long_range, no recorded time)") in out
    assert "about 22 min of compute, 11 min of wall time with 2 job(s) side by side, plus evaluations not " \
           "estimated" in out
    # Seed 0's episode 0 (sac timed out): 5,000 sac steps at 0.015 s and 4,000 sac_astar steps at 0.03 s.
    assert study_main(["thesis", "--claims", "5", "--results", str(tmp_path), "--verify", "0", "--dry-run"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "claim5/seed0 long_range: 1 episode(s), 9,000 controller steps to re-run (no commit " \
                       "recorded; about 3 min)"
    assert lines[1].startswith("claim5/seed1 long_range: 0 episode(s), 0 controller steps")
    assert lines[-1].endswith("; about 3 min of compute")
    # Nothing timed: said so, not "about 0 min".
    for seed in (0, 1):
        (base / f"seed{seed}" / "summary.json").write_text(json.dumps([
            {"controller": name, "world": "two_rooms", "scenario": "long_range", "episodes": 100}
            for name in ("sac", "sac_astar")]))
    assert study_main(["thesis", "--claims", "5", "--results", str(tmp_path), "--verify", "0", "--dry-run"]) == 0
    assert capsys.readouterr().out.splitlines()[-1].endswith("; time not estimated (none of them has a recorded "
                                                             "time)")
    assert study_main(["thesis", "--claims", "5", "--results", str(tmp_path), "--dry-run"]) == 0
    assert "(blocked), claim5/references (missing); time not estimated (no recorded time for dwa_astar on " \
           "two_rooms long_range, pure_pursuit_astar on two_rooms long_range, sac on two_rooms long_range, " \
           "sac_astar on two_rooms long_range)" in capsys.readouterr().out


def test_a_claim_with_its_own_seeds_runs_and_judges_only_those(tmp_path, capsys):
    """The 500k-step curve runs seed 0 only: the dry run lists that run, the report waits for no other."""
    study = load_study("navigator")
    claim = study.claims["budget_500k"]
    assert claim.seeds == [0] and study.claims["smooth"].seeds == [0, 1, 2]
    assert study.seeds == list(range(15)) and study.default_seeds == [0, 1, 2, 3, 4]
    assert study.claims["bench_thesis_via05"].seeds == [0, 1, 2, 3, 4]  # a claim naming none: the default
    assert study.claims["smooth_average"].seeds == [0, 1, 2, 3, 4, 5, 6]  # one naming more than the default
    assert study_main(["navigator", "--claims", "budget_500k", "--results", str(tmp_path), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "budget_500k: 0 of 1 runs complete; to run: 1 x 500000 steps" in out
    assert "budget_500k/nav_smooth/seed0 (missing)" in out and "seed1" not in out
    _fake_run(run_dir(tmp_path, study, "budget_500k/nav_smooth", 0), claim.budget, claim.milestones,
              list(np.linspace(0.3, 0.8, claim.milestones)))
    result = collect(tmp_path, study)["budget_500k"]
    assert not result.pending and list(result.curves["budget_500k/nav_smooth"]) == [0]
    # A curve with no contrast waits for nothing once its run is in; the claims still missing runs do.
    text = write_report(tmp_path, study, tmp_path / "navigator.md").read_text()
    pending = next(line for line in text.splitlines() if line.startswith("Pending, no verdict yet: "))
    complete = next(line for line in text.splitlines() if line.startswith("Complete, no contrast of their own"))
    assert "`budget_500k`" in complete and "`budget_500k`" not in pending and "`smooth_select`" in pending

    conf, text = _navigator_conf(tmp_path)
    arms = "\n    arms: [nav_smooth]"
    edited = text.replace("    seeds: [0]" + arms, "    seeds: [0, 19]" + arms)
    assert edited != text
    (conf / "study" / "navigator.yaml").write_text(edited)
    with pytest.raises(ConfigError, match=r"claims.budget_500k.seeds \[19\] are not among the study's seeds "
                                          r"\[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14\]"):
        load_study("navigator", conf=conf)
    bad_default = text.replace("default_seeds: [0, 1, 2, 3, 4]", "default_seeds: [0, 21]")
    (conf / "study" / "navigator.yaml").write_text(bad_default)
    with pytest.raises(ConfigError, match=r"default_seeds \[0, 21\] must be a non-empty subset of the study's seeds"):
        load_study("navigator", conf=conf)


def test_bad_command_line_exits_2(capsys):
    with pytest.raises(SystemExit) as exit_info:
        study_main(["thesis", "--claims", "9", "--dry-run"])
    assert exit_info.value.code == 2
    assert capsys.readouterr().err.strip() == ("sacnav.study: error: unknown claims 9; valid: claim3, claim4, claim5, "
                                               "claim1, claim2, claim1_extended")
    with pytest.raises(SystemExit) as exit_info:
        study_main(["thesis", "--verify", "-1"])
    assert exit_info.value.code == 2
    assert "--verify takes the number of first episodes to re-run (>= 0), got -1" in capsys.readouterr().err


def test_verify_compares_outcome_and_steps_exactly_and_numbers_to_1e6():
    old = {"controller": "sac_astar", "episode": "3", "outcome": "timeout", "steps": "800", "time": "160.0",
           "path_length": "28.23334478854295", "min_pedestrian_distance": "inf", "spl": "0.0"}
    assert row_differences(old, dict(old)) == []
    near = dict(old, path_length="28.233344788543", spl="1e-12")  # within 1e-6 relative (spl: absolute 1e-9)
    assert row_differences(old, near) == []
    new = dict(old, outcome="success", steps="270", path_length="10.04", min_pedestrian_distance="1.5")
    assert row_differences(old, new) == ["outcome timeout -> success", "steps 800 -> 270",
                                         "path_length 28.23334478854295 -> 10.04", "min_pedestrian_distance inf -> 1.5"]
    assert row_differences(old, {k: v for k, v in old.items() if k != "spl"}) == []  # an older file's columns
    rows = {("sac", k): {"outcome": "success"} for k in range(6)} | {("dwa_astar", 4): {"outcome": "collision_static"}}
    assert episodes_to_check(rows, 2) == [0, 1, 4]
    assert episodes_to_check(rows, 0) == [4]


# ---------------------------------------------------------------------- the report


def test_report_from_fixture_results(tmp_path):
    study = load_study("thesis")
    rng = np.random.default_rng(0)
    b1 = study.claims["claim1"].budget
    for seed in study.seeds:
        # sin/cos clearly ahead of the angle; the claim 3 arms indistinguishable.
        _fake_run(run_dir(tmp_path, study, "claim1/setup2_sincos_decoupled", seed), b1, 4,
                  list(np.clip(np.array([0.3, 0.5, 0.7, 0.8]) + rng.normal(0, 0.03, 4), 0, 1)), 20.0)
        _fake_run(run_dir(tmp_path, study, "claim1/setup1_angle_decoupled", seed), b1, 4,
                  list(np.clip(np.array([0.0, 0.1, 0.05, 0.2]) + rng.normal(0, 0.03, 4), 0, 1)), 20.0)
    b3 = study.claims["claim3"].budget
    for seed in study.seeds:
        for arm in ("claim3/action_freq_5hz", "claim3/action_freq_20hz"):
            _fake_run(run_dir(tmp_path, study, arm, seed), b3, 4, list(rng.uniform(0.2, 0.6, 4)))
    # Claim 5: SAC + A* ahead of SAC alone for every policy.
    for seed in study.seeds:
        out = tmp_path / "thesis" / "claim5" / f"seed{seed}"
        out.mkdir(parents=True)
        wins = {"sac": 5 + seed, "sac_astar": 50 + 2 * seed}  # successes out of 100
        est = {"n": 100, "low": 0.0, "high": 1.0}
        (out / "summary.json").write_text(json.dumps([
            {"controller": k, "world": "two_rooms", "scenario": "long_range",
             "metrics": {"success_rate": {**est, "value": v / 100}}} for k, v in wins.items()]))
        # sac's successes are a subset of sac_astar's: all discordant episodes favour sac_astar.
        _write_csv(out / "episodes.csv", [{"controller": k, "scenario": "long_range", "episode": i,
                                           "outcome": "success" if i < v else "timeout"}
                                          for k, v in wins.items() for i in range(100)])
    results = collect(tmp_path, study)
    rows1 = {r.metric: r for r in results["claim1"].rows}
    assert rows1["final"].verdict == rows1["mean"].verdict == "holds"
    assert rows1["final"].diff.value == pytest.approx(
        np.mean([results["claim1"].curves["claim1/setup2_sincos_decoupled"][s].final for s in study.seeds])
        - np.mean([results["claim1"].curves["claim1/setup1_angle_decoupled"][s].final for s in study.seeds]))
    # The evaluation at step 15,037 counts for the 15,000 milestone.
    assert list(results["claim1"].curves["claim1/setup1_angle_decoupled"][0].milestones) == [15000, 30000, 45000,
                                                                                              60000]
    rows3 = [r for r in results["claim3"].rows if r.contrast.worse == "claim3/action_freq_20hz"
             and r.contrast.better == "claim3/action_freq_5hz"]
    assert {r.verdict for r in rows3} <= {"inconclusive", "holds", "contradicted"}
    pending = [r for r in results["claim3"].rows if "matched_horizon" in r.contrast.better + r.contrast.worse]
    assert pending and all(r.verdict == "pending" and "seed(s) 0, 1, 2, 3, 4 missing" in r.note for r in pending)
    assert [r.verdict for r in results["claim5"].rows] == ["holds"]
    assert results["claim5"].rows[0].diff.value == pytest.approx(np.mean([0.45 + 0.01 * s for s in study.seeds]))
    assert "seed 0: 45:0 discordant, p = 5.7e-14" in results["claim5"].rows[0].note
    assert results["claim4"].rows[0].verdict == "pending"

    report = write_report(tmp_path, study, tmp_path / "docs" / "reproduction.md")
    text = report.read_text()
    assert "| claim1: sin/cos removes the 0 / 2 pi instability | sin/cos - angle | 60,000 steps |" in text
    assert "**holds**" in text and "**pending**" in text
    assert "| claim5: " in text and "| long_range | +0.47 [" in text  # the evaluation summary's row
    assert "Pending, no verdict yet: `claim4`, `claim2`, `claim1_extended`" in text
    # A claim's note is printed under its heading (why claim 1's budget was extended).
    assert "## claim1_extended: " in text and study.claims["claim1_extended"].note in text
    assert (tmp_path / "docs" / "reproduction" / "claim1.png").stat().st_size > 10_000
    assert "![claim1](reproduction/claim1.png)" in text
    # sin/cos was at the angle's final success by its first milestone, the angle only at its last.
    assert "| sin/cos - angle | 0.2" in text and ">= 4.0x steps" in text


# ---------------------------------------------------------------------- end to end


def _summary(controller: str, scenario: str, commit: str = "", **rates: float) -> dict:
    return {"controller": controller, "world": "restaurant", "scenario": scenario,
            "metrics": {k: {"value": v, "low": max(v - 0.05, 0.0), "high": min(v + 0.05, 1.0), "n": 100}
                        for k, v in rates.items()}, "code": {"commit": commit, "dirty": False}}


def test_evaluation_contrasts_read_collisions_as_lower_is_better(tmp_path):
    """A controller with fewer pedestrian collisions than the reference 'holds' on that metric while
    its success is inconclusive; the table shows every controller with the pedestrian columns."""
    study = load_study("navigator")
    claim = study.claims["bench_restaurant_thesis"]
    base = tmp_path / "navigator" / claim.key
    (base / "references").mkdir(parents=True)
    (base / "references" / "summary.json").write_text(json.dumps([
        _summary("dwa_astar", "standard", "a" * 40, success_rate=0.70, collision_rate=0.25,
                 collision_pedestrian_rate=0.20, min_pedestrian_distance=0.4),
        _summary("pure_pursuit_astar", "standard", "a" * 40, success_rate=0.6, collision_rate=0.3,
                 collision_pedestrian_rate=0.3, min_pedestrian_distance=0.3)]))
    for seed, (success, ped) in enumerate([(0.75, 0.10), (0.62, 0.08), (0.71, 0.12)]):
        (base / f"seed{seed}").mkdir()
        (base / f"seed{seed}" / "summary.json").write_text(json.dumps([
            _summary("sac", "standard", "bc"[seed // 2] * 40, success_rate=0.5, collision_rate=0.4,
                     collision_pedestrian_rate=0.3, min_pedestrian_distance=0.2),
            _summary("sac_astar", "standard", "bc"[seed // 2] * 40, success_rate=success, collision_rate=ped + 0.05,
                     collision_pedestrian_rate=ped, min_pedestrian_distance=0.5)]))
    result = collect(tmp_path, study)[claim.key]
    rows = {r.metric: r for r in result.rows}
    assert set(rows) == {"success_rate", "collision_pedestrian_rate", "collision_rate"}
    assert rows["success_rate"].verdict == "inconclusive"
    assert rows["collision_pedestrian_rate"].diff.value == pytest.approx(0.10 - 0.20)  # shown as measured
    assert rows["collision_pedestrian_rate"].verdict == rows["collision_rate"].verdict == "holds"
    text = write_report(tmp_path, study, tmp_path / "navigator.md").read_text()
    assert "| policy | scenario | controller | success | collision | timeout | SPL | pedestrian collision |" in text
    assert "| thesis:claim4/transfer_from_5hz seed 1 | standard | sac_astar | 0.62 [0.57, 0.67] |" in text
    assert "| reference | standard | dwa_astar | 0.70 [0.65, 0.75] |" in text
    assert ("| claim | contrast | test set | success | pedestrian collisions | collisions |\n"
            "|---|---|---|---|---|---|\n"
            "| bench_restaurant_thesis: the thesis's restaurant policy among random-walk people | "
            "sac_astar - dwa_astar | standard | -0.01 [") in text
    assert "**inconclusive** | -0.10 [" in text
    assert "Pending, no verdict yet: `planner_in_loop`, " in text
    # Which code wrote each folder, so a stale one can be found (--verify).
    assert ("Evaluated by the code at commits aaaaaaa (references); bbbbbbb (seed0, seed1); ccccccc (seed2). "
            "`python -m sacnav.study navigator --claims bench_restaurant_thesis --verify`") in text


def test_a_contrast_between_two_claims_policies_is_welch_over_their_seeds(tmp_path):
    """The smooth policies against the thesis's in the same hybrid: each side read from its own
    claim's folders, its own seeds (3 against 5), Welch rather than paired; a missing seed of the
    other claim leaves the row pending, naming it."""
    study = load_study("navigator")
    claim = study.claims["bench_smooth_hybrid_via05"]
    contrast = next(c for c in claim.contrasts if c.worse == "bench_thesis_hybrid_via05/sac_astar_shield")
    assert contrast.better == "bench_smooth_hybrid_via05/sac_astar_shield"
    spl = {"bench_smooth_hybrid_via05": [0.92, 0.93, 0.90], "bench_thesis_hybrid_via05": [0.86, 0.88, 0.87, 0.87, 0.87]}
    for key, values in spl.items():
        for seed, v in enumerate(values):
            path = tmp_path / "navigator" / key / f"seed{seed}"
            path.mkdir(parents=True)
            path.joinpath("summary.json").write_text(json.dumps(
                [_summary("sac_astar_shield", s, "d" * 40, success_rate=0.97, collision_rate=0.0, spl=v)
                 for s in claim.scenarios]))
    rows = [r for r in collect(tmp_path, study)[claim.key].rows
            if r.contrast == contrast and r.scenario == "long_range"]
    by_metric = {r.metric: r for r in rows}
    expected = welch_difference(spl["bench_smooth_hybrid_via05"], spl["bench_thesis_hybrid_via05"])
    assert by_metric["spl"].diff.value == pytest.approx(expected.value)
    assert (by_metric["spl"].diff.low, by_metric["spl"].diff.high) == pytest.approx((expected.low, expected.high))
    assert by_metric["spl"].diff.method == expected.method != paired_difference([0.1, 0.2]).method
    assert by_metric["spl"].verdict == "holds" and by_metric["spl"].note == "3 against 5 policies"
    (tmp_path / "navigator" / "bench_thesis_hybrid_via05" / "seed4" / "summary.json").unlink()
    rows = [r for r in collect(tmp_path, study)[claim.key].rows if r.contrast == contrast]
    assert {r.verdict for r in rows} == {"pending"}
    assert "bench_thesis_hybrid_via05/sac_astar_shield (long_range, spl): seed(s) 4 missing" in rows[2].note


def _write_success(tmp_path, key: str, values: dict[int, float], scenarios) -> None:
    """summary.json and episodes.csv of ``key``'s seeds: sac_astar succeeding on the first
    ``round(100 * v)`` of 100 episodes."""
    for seed, v in values.items():
        path = tmp_path / "navigator" / key / f"seed{seed}"
        path.mkdir(parents=True)
        path.joinpath("summary.json").write_text(json.dumps(
            [_summary("sac_astar", s, "d" * 40, success_rate=v, collision_rate=0.0, spl=0.9) for s in scenarios]))
        with open(path / "episodes.csv", "w", newline="") as f:
            rows = csv.DictWriter(f, ["controller", "scenario", "episode", "outcome", "spl"])
            rows.writeheader()
            rows.writerows({"controller": "sac_astar", "scenario": s, "episode": k,
                            "outcome": "success" if k < round(100 * v) else "timeout",
                            "spl": 0.9 if k < round(100 * v) else 0.0}
                           for s in scenarios for k in range(100))


def test_a_contrast_of_two_options_on_the_same_policies_pairs_their_seeds(tmp_path):
    """The smooth policies with their critics choosing against the same policies with the mean
    always: the same policies on the same episodes, so the differences pair by seed (Student's t),
    and each seed's success gets McNemar on its episodes."""
    study = load_study("navigator")
    claim = study.claims["bench_smooth_via05_critic"]
    contrast = next(c for c in claim.contrasts if c.worse == "bench_smooth_via05/sac_astar")
    success = {"bench_smooth_via05_critic": [0.95, 0.97, 0.97], "bench_smooth_via05": [0.93, 0.95, 0.96]}
    for key, values in success.items():
        _write_success(tmp_path, key, dict(enumerate(values)), claim.scenarios)
    row = next(r for r in collect(tmp_path, study)[claim.key].rows
               if r.contrast == contrast and r.scenario == "long_range" and r.metric == "success_rate")
    expected = paired_difference([0.02, 0.02, 0.01])
    assert row.diff.method == "paired t" and row.diff.value == pytest.approx(expected.value)
    assert (row.diff.low, row.diff.high) == pytest.approx((expected.low, expected.high))
    assert row.verdict == "holds"
    assert row.note.startswith("paired over the same 3 policies; seed 0: 2:0 discordant, p = 0.5; ")


def test_runs_from_the_same_seeds_weights_are_the_same_runs():
    """A fine-tune shares seed k's run with the arm it starts from, and with every other fine-tune
    of that arm; levers trained from scratch share nothing."""
    study = load_study("navigator")
    assert study.lineage("smooth_finetune/nav_smooth_finetune") == ["smooth_finetune/nav_smooth_finetune",
                                                                    "smooth/nav_smooth"]
    assert study.same_runs("smooth_finetune/nav_smooth_finetune", "smooth/nav_smooth")
    assert study.same_runs("smooth_finetune_tight/nav_smooth_finetune_tight",
                           "smooth_finetune_tight/nav_smooth_finetune_low_lr")
    assert study.same_runs("restaurant_social/nav_restaurant_social", "thesis:claim3/action_freq_5hz")
    assert not study.same_runs("smooth/nav_smooth", "thesis:claim3/action_freq_5hz")
    assert not study.same_runs("smooth_tight/nav_smooth_tight", "smooth_select/nav_smooth")


def test_two_fine_tunes_of_one_start_pair_their_held_out_scores_by_seed(tmp_path):
    """The narrow-door and fixed-door fine-tunes of seed k both start from seed k's smooth weights:
    their held-out scores pair by seed (Student's t on the differences), not Welch."""
    study = load_study("navigator")
    claim = study.claims["smooth_finetune"]
    narrow, fixed = "smooth_finetune/nav_smooth_finetune_narrow_door", "smooth_finetune/nav_smooth_finetune"
    finals = {narrow: [0.61, 0.64, 0.69], fixed: [0.53, 0.58, 0.72]}
    for arm, values in finals.items():
        for seed, v in enumerate(values):
            _fake_run(run_dir(tmp_path, study, arm, seed), claim.budget, claim.milestones, [0.3, 0.4, 0.5, v])
    row = next(r for r in collect(tmp_path, study)[claim.key].rows if r.metric == "final")
    expected = paired_difference([a - b for a, b in zip(finals[narrow], finals[fixed], strict=True)])
    assert row.diff.method == "paired t" != welch_difference(finals[narrow], finals[fixed]).method
    assert (row.diff.value, row.diff.low, row.diff.high) == pytest.approx((expected.value, expected.low, expected.high))
    assert row.note == "paired over 3 seeds, each arm's run of a seed from the same weights"


def test_a_fine_tune_against_its_start_pairs_by_seed(tmp_path):
    """The fine-tuned smooth policies against the smooth policies they started from: seed k's
    fine-tune starts from seed k's weights, so the seeds pair (a good start makes both good)."""
    study = load_study("navigator")
    claim = study.claims["bench_smooth_finetune_via05_bounded"]
    contrast = next(c for c in claim.contrasts if c.worse == "bench_smooth_via05_bounded/sac_astar")
    tuned, start = {0: 0.70, 1: 0.92, 2: 0.95}, {0: 0.96, 1: 0.92, 2: 0.97}
    _write_success(tmp_path, claim.key, tuned, claim.scenarios)
    _write_success(tmp_path, "bench_smooth_via05_bounded", start, claim.scenarios)
    row = next(r for r in collect(tmp_path, study)[claim.key].rows
               if r.contrast == contrast and r.scenario == "long_range" and r.metric == "success_rate")
    expected = paired_difference([tuned[s] - start[s] for s in range(3)])
    assert row.diff.method == "paired t"
    assert (row.diff.value, row.diff.low, row.diff.high) == pytest.approx((expected.value, expected.low, expected.high))
    assert row.note.startswith("paired over 3 seeds, each side's run of a seed from the same weights; "
                               "seed 0: 0:26 discordant")


def test_a_bench_of_fewer_seeds_of_the_same_runs_pairs_over_those_seeds(tmp_path):
    """The smooth policies chosen on one navigator (seeds 0-8) against the same runs chosen on
    another (seeds 0-2): paired over the three seeds both have, not Welch over 9 against 3."""
    study = load_study("navigator")
    claim = study.claims["bench_smooth_select_via05_mapped"]
    contrast = next(c for c in claim.contrasts if c.worse == "bench_smooth_select_via05_bounded/sac_astar")
    assert set(study.claims["bench_smooth_select_via05_bounded"].seeds) < set(claim.seeds)
    mapped = {s: 0.90 + 0.01 * s for s in claim.seeds}
    bounded_seeds = study.claims["bench_smooth_select_via05_bounded"].seeds
    bounded = {s: mapped[s] - (0.02 if s % 2 else 0.04) for s in bounded_seeds}
    _write_success(tmp_path, claim.key, mapped, claim.scenarios)
    _write_success(tmp_path, "bench_smooth_select_via05_bounded", bounded, claim.scenarios)
    row = next(r for r in collect(tmp_path, study)[claim.key].rows
               if r.contrast == contrast and r.scenario == "long_range" and r.metric == "success_rate")
    expected = paired_difference([mapped[s] - bounded[s] for s in sorted(bounded)])
    assert row.diff.method == "paired t" and row.diff.n_better == 3
    assert (row.diff.value, row.diff.low, row.diff.high) == pytest.approx((expected.value, expected.low, expected.high))
    assert row.note.startswith("paired over the same 3 runs; seed 0: 4:0 discordant")


def test_a_contrast_with_another_claims_policies_must_share_its_episodes(tmp_path):
    """Another claim's controller is only comparable on the same episodes: a claim with other
    overrides, or a controller it does not run, is refused by name."""
    conf, text = _navigator_conf(tmp_path)
    old = "worse: bench_thesis_hybrid_via05/sac_astar_shield"
    for other, message in [("bench_restaurant_thesis_hybrid_via05/sac_astar_shield",
                            r"names bench_restaurant_thesis_hybrid_via05/sac_astar_shield, whose claim ran other "
                            r"episodes \(scenarios \['standard'\]"),
                           ("bench_thesis_hybrid_via05/sac_astar", r"names bench_thesis_hybrid_via05/sac_astar; "
                            r"'bench_thesis_hybrid_via05' evaluates its policies with \['sac_astar_shield'\] only"),
                           ("smooth/nav_smooth", r"names smooth/nav_smooth, but 'smooth' is not an evaluation claim")]:
        _refused(conf, text, old, f"worse: {other}", r"claims.bench_smooth_hybrid_via05 contrast " + message)
    # A reference runs no policy, so it is not set against another claim's policies.
    _refused(conf, text, "{better: sac_astar_shield, worse: bench_thesis_hybrid_via05/sac_astar_shield",
             "{better: dwa_astar, worse: bench_thesis_hybrid_via05/sac_astar_shield",
             r"contrast 'lever - thesis policies in the hybrid' \(bench_smooth_hybrid_via05/dwa_astar - "
             r"bench_thesis_hybrid_via05/sac_astar_shield\) must set one of this claim's controllers "
             r"\['sac_astar_shield'\] against another claim's policies")
    # Nor is a contrast of two other claims' policies this claim's.
    _refused(conf, text, "{better: sac_astar_shield, worse: bench_thesis_hybrid_via05/sac_astar_shield",
             "{better: bench_thesis_hybrid_via05/sac_astar_shield, worse: bench_thesis_hybrid_via05/sac_astar_shield",
             r"\(bench_thesis_hybrid_via05/sac_astar_shield - bench_thesis_hybrid_via05/sac_astar_shield\) must set")


def test_a_contrast_may_pair_two_navigators_on_the_same_episodes(tmp_path):
    """Navigator settings decide how the controllers drive, not the episodes: the bounded
    navigator's bench may be set against the thesis navigator's, but one that changes the
    episodes (their number) may not."""
    study = load_study("navigator")
    claim = study.claims["bench_smooth_via05_bounded"]
    assert claim.overrides != study.claims["bench_smooth_via05"].overrides
    assert any(x.worse == "bench_smooth_via05/sac_astar" for x in claim.contrasts)
    conf, text = _navigator_conf(tmp_path)
    old = ('    overrides: [env=two_rooms, episodes=100, navigator.via_spacing=0.5, navigator.reach_radius=0.25,\n'
           '                "navigator.bounds=[0,0,12,6]", navigator.relaxed_margin=0.0]')
    _refused(conf, text, old, old.replace("episodes=100", "episodes=50"),
             r"claims.bench_smooth_via05_critic_bounded contrast names bench_smooth_via05_critic/sac_astar, "
             r"whose claim ran other episodes")


def test_miniature_study_end_to_end(tmp_path, capsys):
    """The smoke study through the joblib launcher: train 2 arms x 2 seeds, continue from another
    arm's weights, evaluate each seed's policy, write the report; a second call runs nothing;
    ``--verify`` finds the committed rows reproduced, and names a row that was edited."""
    results, report = tmp_path / "results", tmp_path / "report.md"
    args = ["smoke", "--results", str(results), "--report", str(report), "--jobs", "2"]
    assert study_main(args) == 0
    study = load_study("smoke")
    for arm in ("claim1/coupled", "claim1/decoupled", "claim2/from_coupled"):
        for seed in study.seeds:
            path = run_dir(results, study, arm, seed)
            assert run_status(results, study, study.claims[arm.split("/")[0]], arm, seed).state == "complete"
            info = json.loads((path / "run_info.json").read_text())
            assert info["steps"] == 400 and info["wall_s"] > 0 and info["segments"][0]["machine"]["cpu"]
            assert (path / ".hydra" / "config.yaml").exists()
            # Only the arm that another claim starts from keeps its networks.
            assert (path / "weights.pt").exists() == (arm == "claim1/coupled")
    for seed in study.seeds:
        assert (results / "smoke" / "claim3" / f"seed{seed}" / "summary.json").exists()
        # claim4 chose among the run's two milestone networks by 2 validation episodes each.
        run = run_dir(results, study, "claim1/coupled", seed)
        steps = sorted(int(r["step"]) for r in csv.DictReader((run / "eval.csv").open()))
        assert sorted(p.name for p in (run / "checkpoints").glob("eval_*.pt")) == sorted(f"eval_{k}.pt" for k in steps)
        chosen = results / "smoke" / "claim4" / f"seed{seed}"
        rows = list(csv.DictReader((chosen / "selection.csv").open()))
        assert [int(r["step"]) for r in rows] == steps and sum(int(r["chosen"]) for r in rows) == 1
        for k in steps:
            played = list(csv.DictReader((chosen / "selection" / f"step{k}" / "episodes.csv").open()))
            assert [(r["controller"], int(r["seed"])) for r in played] == [("sac_astar", 3_000_000),
                                                                            ("sac_astar", 3_000_001)]
        step = next(int(r["step"]) for r in rows if r["chosen"] == "1")
        from sacnav.robot.exported import NumpyPolicy
        from sacnav.training.checkpoint import load_checkpoint

        actor = NumpyPolicy.load(chosen / "actor.npz")
        state = load_checkpoint(run / "checkpoints" / f"eval_{step}.pt")["agent"]["model"]
        first = next(v for k, v in state.items() if k.startswith("actor") and k.endswith("weight"))
        assert np.allclose(actor.trunk[0][0], first.numpy())
        assert (chosen / "summary.json").exists()
    text = report.read_text()
    assert "Checkpoint selection: each milestone's `sac_astar` on 2 validation episodes of standard" in text
    assert "claim1: coupled against decoupled, in miniature" in text and "pending" not in text
    mtimes = {p: p.stat().st_mtime_ns for p in results.rglob("eval.csv")}
    assert study_main(args) == 0
    assert {p: p.stat().st_mtime_ns for p in results.rglob("eval.csv")} == mtimes

    capsys.readouterr()
    verify = ["smoke", "--results", str(results), "--claims", "claim3", "--verify", "2"]
    # --dry-run with --verify: what it would re-run, and the steps the committed rows took, nothing run.
    assert study_main([*verify, "--dry-run"]) == 0
    plan = capsys.readouterr().out.splitlines()
    for seed in (0, 1):
        rows = list(csv.DictReader((results / "smoke" / "claim3" / f"seed{seed}" / "episodes.csv").open()))
        chosen = {r["episode"] for r in rows if r["outcome"] != "success" or int(r["episode"]) < 2}
        steps = sum(int(r["steps"]) for r in rows if r["episode"] in chosen)
        assert plan[seed].startswith(f"claim3/seed{seed} standard: {len(chosen)} episode(s), {steps:,} controller "
                                     "steps to re-run (recorded at ")
    assert plan[-1].startswith("total: ") and " over 2 evaluation(s) and scenario(s)" in plan[-1]
    assert not (results / "smoke" / "verify.log").exists()
    assert study_main(verify) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines] == ["claim3/seed0 standard", "claim3/seed1 standard"]
    assert all(line.endswith("every row reproduces") for line in lines)
    path = results / "smoke" / "claim3" / "seed1" / "episodes.csv"
    rows = list(csv.DictReader(path.open()))
    edited = next(r for r in rows if r["controller"] == "sac_astar" and r["episode"] == "0")
    edited["path_length"] = str(float(edited["path_length"]) + 0.01)
    _write_csv(path, rows)
    assert study_main(verify) == 1
    out = capsys.readouterr().out
    assert "claim3/seed0 standard: 2 episode(s) re-run" in out and "claim3/seed1 standard: 2 episode(s) re-run" in out
    assert f"episode 0, sac_astar: path_length {edited['path_length']} -> " in out
    assert out.count("row(s) differ") == 1
    # Episodes that all succeeded and no first ones: nothing to re-run, said so, not a failure.
    for seed in (0, 1):
        path = results / "smoke" / "claim3" / f"seed{seed}" / "episodes.csv"
        _write_csv(path, [dict(r, outcome="success") for r in csv.DictReader(path.open())])
    assert study_main([*verify[:-1], "0"]) == 0
    assert capsys.readouterr().out.count("every episode succeeded, none chosen (--verify N re-runs the first N)") == 2


def test_submitit_local_launcher_runs_the_same_jobs(tmp_path):
    """The cluster launcher's local mode (the same engine as submitit_slurm) trains a study's runs
    into the same layout, recorded by the same callback."""
    results = tmp_path / "results"
    args = ["smoke", "--claims", "1", "--seeds", "0", "--launcher", "submitit_local", "--results", str(results),
            "--report", str(tmp_path / "report.md")]
    assert study_main(args) == 0
    study = load_study("smoke")
    for arm in ("claim1/coupled", "claim1/decoupled"):
        assert run_status(results, study, study.claims["claim1"], arm, 0).state == "complete"


def test_a_critic_selection_bench_passes_each_runs_critics(tmp_path):
    """A bench with selection.candidates reads each seed's critics from the weights.pt beside its
    actor.npz (selection.critic in the command, blocked until the file is there, the arm's runs
    keeping it); the option and critic: go together, and only weights.pt holds critics."""
    from sacnav.study.evaluation import evaluate_command, evaluation_status

    study = load_study("navigator")
    claim = study.claims["bench_smooth_via05_critic"]
    assert claim.critic == "weights.pt" and "selection.candidates=16" in claim.controller_overrides
    assert "smooth/nav_smooth" in study.kept_weights
    results = tmp_path / "results"
    run = results / "navigator" / "smooth" / "nav_smooth" / "seed0"
    run.mkdir(parents=True)
    (run / "actor.npz").write_bytes(b"")
    status = evaluation_status(results, study, claim, [0])[0]
    assert status.state == "blocked" and status.critic == run / "weights.pt"
    (run / "weights.pt").write_bytes(b"")
    status = evaluation_status(results, study, claim, [0])[0]
    assert status.state == "missing"
    cmd = evaluate_command(claim, status, "long_range", 1)
    assert f"selection.critic={(run / 'weights.pt').resolve()}" in cmd and "selection.candidates=16" in cmd

    conf, text = _navigator_conf(tmp_path)
    old = ("    world: two_rooms, via-points 0.5 m apart, the critics choosing\n    controllers: [sac_astar]\n"
           "    controller_overrides: [selection.candidates=16]\n    critic: weights.pt\n")
    _refused(conf, text, old, old.replace("weights.pt", "actor.npz"), r"critic 'actor.npz'; expected one of")
    _refused(conf, text, old, old.replace("    critic: weights.pt\n", ""),
             r"claims.bench_smooth_via05_critic: a critic selection")


# ---------------------------------------------------------------------- checkpoint selection
def test_a_checkpoint_selection_is_validated(tmp_path):
    """select: names one of the claim's controllers, a test set, at least one episode, runs of this
    study, and validation seeds that are none of the test sets' or held-out goals'; unknown keys
    are named."""
    conf, text = _navigator_conf(tmp_path)
    (conf / "study" / "navigator.yaml").write_text(text)
    claim = load_study("navigator", conf=conf).claims["bench_smooth_select_via05_bounded"]
    assert claim.select is not None and claim.select.seed == 3_000_000 and claim.select.episodes == 50
    assert load_study("navigator").claims["bench_smooth_select_held_out_via05_bounded"].select is None
    title = ("    title: the smooth policies trained again, each seed's checkpoint chosen by its deployed score on "
             "validation episodes\n    policies: smooth_select/nav_smooth\n")
    old = title + "    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}\n"
    where = r"claims.bench_smooth_select_via05_bounded.select"
    _refused(conf, text, old, old.replace("controller: sac_astar", "controller: dwa_astar"),
             where + r".controller 'dwa_astar'; expected one of the claim's controllers \['sac_astar'\]")
    _refused(conf, text, old, old.replace("long_range", "far"), where + r".scenario 'far'; expected one of")
    _refused(conf, text, old, old.replace("episodes: 50", "episodes: 0"), where + r".episodes must be >= 1, got 0")
    _refused(conf, text, old, old.replace("seed: 3000000", "seed: 2000500"),
             where + r": validation seeds 2000500..2000549 overlap the test sets' seeds \(2000000..2999999\)")
    _refused(conf, text, old, old.replace("seed: 3000000", "seed: 999990"),
             where + r": validation seeds 999990..1000039 overlap the held-out goals' seeds")
    _refused(conf, text, old, old.replace("episodes: 50", "episode: 50"), where + r": .*'episode'.*expected keys of "
             r"controller, scenario, episodes, seed")
    thesis = "policies: thesis:claim3/action_freq_5hz"
    _refused(conf, text, old, old.replace("policies: smooth_select/nav_smooth", thesis),
             where + r": policies 'thesis:claim3/action_freq_5hz' are trained by study 'thesis'")


def _write_validation_summary(out: Path, success: float, collision: float) -> None:
    """A ``summary.json`` as ``sacnav.evaluate`` writes it, for one sac_astar long-range score."""
    metrics = {"success_rate": {"value": success}, "collision_rate": {"value": collision},
               "timeout_rate": {"value": 1 - success - collision}, "spl": {"value": success * 0.9}}
    (out / "summary.json").write_text(json.dumps([{"controller": "sac_astar", "scenario": "long_range",
                                                   "metrics": metrics}]))


def test_a_selection_waits_for_every_milestone_network_then_scores_each(tmp_path, monkeypatch):
    """A claim with select is blocked until its run is complete with all its milestones' networks
    (the smooth runs that predate eval.keep_weights have none); then every milestone is scored on
    the validation episodes, the best by success (then collisions, SPL, step) is exported as the
    claim's actor.npz, and selection.csv records each against its held-out score."""
    import sacnav.study.evaluation as ev

    study = load_study("navigator")
    claim = study.claims["bench_smooth_select_via05_bounded"]
    trainer = study.claims["smooth_select"]
    run = run_dir(tmp_path, study, "smooth_select/nav_smooth", 0)
    _fake_run(run, trainer.budget, trainer.milestones, [0.1, 0.5, 0.6, 0.7, 0.7, 0.65, 0.6, 0.72])
    (status,) = ev.evaluation_status(tmp_path, study, claim, [0])
    assert status.state == "blocked" and "the 8 milestone networks" in status.needs and "0 there" in status.needs
    steps = [int(r["step"]) for r in csv.DictReader((run / "eval.csv").open())]
    (run / "checkpoints").mkdir()
    for step in steps[:-1]:
        (run / "checkpoints" / f"eval_{step}.pt").write_bytes(b"")
    (status,) = ev.evaluation_status(tmp_path, study, claim, [0])
    assert status.state == "blocked" and len(status.candidates) == 7
    # Priced before the run ends: all 8 milestones x 50 validation episodes, then the test sets.
    rates = ev.RecordedRates({("sac_astar", "two_rooms", sc): 2.0 for sc in claim.scenarios}, {})
    assert ev.estimated_evaluation_seconds(claim, status, rates) == (2.0 * (8 * 50 + 3 * 100), [])
    (run / "checkpoints" / f"eval_{steps[-1]}.pt").write_bytes(b"")
    (run / "checkpoints" / "eval_x.pt").write_bytes(b"")  # not a milestone's name: ignored
    (status,) = ev.evaluation_status(tmp_path, study, claim, [0])
    assert status.state == "missing" and list(status.candidates) == steps
    assert status.policy == tmp_path / "navigator" / claim.key / "seed0" / "actor.npz"
    network, actor, out = run / "checkpoints" / f"eval_{steps[2]}.pt", tmp_path / "a.npz", tmp_path / "out"
    cmd = ev.selection_command(claim, network, actor, out, 2)
    # The claim's navigator and world, the selection's episodes; no test-set episodes count.
    assert [c for c in cmd if c.startswith(("episodes=", "seed=", "scenario="))] == [
        "scenario=long_range", "episodes=50", "seed=3000000"]
    assert "navigator.bounds=[0,0,12,6]" in cmd and f"checkpoint={actor.resolve()}" in cmd
    assert "controller=[sac_astar]" in cmd and not any(c.startswith("selection.critic") for c in cmd)

    # Validation scores by step: the fourth and sixth tie on success; the sixth collides less.
    scores = dict(zip(steps, [(0.2, 0.3), (0.8, 0.1), (0.86, 0.1), (0.9, 0.06), (0.7, 0.2), (0.9, 0.02),
                              (0.88, 0.0), (0.6, 0.3)], strict=True))
    exported, launched = [], []

    def fake_export(checkpoint, fmt, out):
        exported.append((Path(checkpoint).name, Path(out).name))
        Path(out).write_bytes(b"npz")
        return Path(out), 0.0

    def fake_launch(cmd, log):
        step = int(next(c for c in cmd if c.startswith("out=")).rsplit("step", 1)[1])
        launched.append(step)
        success, collision = scores[step]
        out = Path(next(c for c in cmd if c.startswith("out=")).split("=", 1)[1])
        out.mkdir(parents=True)
        _write_validation_summary(out, success, collision)
        return 0

    monkeypatch.setattr("sacnav.export.export", fake_export)
    monkeypatch.setattr(ev, "launch", fake_launch)
    assert ev.select_checkpoint(claim, status, 2, tmp_path / "log") == 0
    assert launched == steps
    assert exported[-1] == (f"eval_{steps[5]}.pt", "actor.npz")
    rows = ev.read_selection(status.path)
    assert [r["step"] for r in rows] == steps and [r["chosen"] for r in rows] == [0, 0, 0, 0, 0, 1, 0, 0]
    # best.pt holds the last milestone (0.72 held-out), which validation ranks last but one.
    assert [r["held_out_best"] for r in rows] == [0] * 7 + [1] and rows[7]["held_out_success_rate"] == 0.72
    assert ev.evaluation_status(tmp_path, study, claim, [0])[0].candidates == {}
    # Scored milestones are not scored again (a crashed selection goes on where it stopped).
    (status.path / "selection.csv").unlink()
    launched.clear()
    assert ev.select_checkpoint(claim, ev.evaluation_status(tmp_path, study, claim, [0])[0], 2, tmp_path / "l") == 0
    assert launched == [] and [r["chosen"] for r in ev.read_selection(status.path)][5] == 1
    from sacnav.study.report import _selection_table

    text = "\n".join(_selection_table(tmp_path, study, claim))
    # One row per milestone (the evaluation at 60,037 steps is the 60,000 one).
    assert "| 60,000 | 0.65 | **0.90 (0.02)** |" in text and "| 80,000 | 0.72* | 0.60 (0.30) |" in text


def test_a_snapshot_ensemble_selection_exports_the_best_k_milestones_as_one_policy(tmp_path, monkeypatch):
    """select.ensemble_top=3: the three best milestones by the selection's order are marked chosen
    and exported together (each member, then the members joined by '+') into the claim's
    actor.npz; ensemble_top is 0 or 2 to the milestones (or the confirmed ones), without critics."""
    import dataclasses

    import sacnav.study.evaluation as ev

    study = load_study("navigator")
    base = study.claims["bench_smooth_select_via05_bounded"]
    assert base.select is not None
    claim = dataclasses.replace(base, select=dataclasses.replace(base.select, ensemble_top=3))
    trainer = study.claims["smooth_select"]
    run = run_dir(tmp_path, study, "smooth_select/nav_smooth", 0)
    _fake_run(run, trainer.budget, trainer.milestones, [0.1, 0.5, 0.6, 0.7, 0.7, 0.65, 0.6, 0.72])
    steps = [int(r["step"]) for r in csv.DictReader((run / "eval.csv").open())]
    (run / "checkpoints").mkdir()
    for step in steps:
        (run / "checkpoints" / f"eval_{step}.pt").write_bytes(b"")
    scores = dict(zip(steps, [(0.2, 0.3), (0.8, 0.1), (0.86, 0.1), (0.9, 0.06), (0.7, 0.2), (0.9, 0.02),
                              (0.88, 0.0), (0.6, 0.3)], strict=True))
    exported = []

    def fake_export(checkpoint, fmt, out):
        exported.append((str(checkpoint), Path(out).name))
        Path(out).write_bytes(b"npz")
        return Path(out), 0.0

    def fake_launch(cmd, log):
        out = Path(next(c for c in cmd if c.startswith("out=")).split("=", 1)[1])
        out.mkdir(parents=True)
        _write_validation_summary(out, *scores[int(out.name.removeprefix("step"))])
        return 0

    monkeypatch.setattr("sacnav.export.export", fake_export)
    monkeypatch.setattr(ev, "launch", fake_launch)
    (status,) = ev.evaluation_status(tmp_path, study, claim, [0])
    assert ev.select_checkpoint(claim, status, 1, tmp_path / "log") == 0
    best = [steps[5], steps[3], steps[6]]  # 0.90 (0.02), 0.90 (0.06), 0.88 (0.00)
    # Each milestone is exported once to be scored, then the three best again, then them together.
    assert len(exported) == len(steps) + 4
    assert [Path(c).name for c, _ in exported[-4:-1]] == [f"eval_{k}.pt" for k in best]
    joined, out = exported[-1]
    assert out == "actor.npz" and [Path(p).name for p in joined.split("+")] == [f"step{k}.npz" for k in best]
    rows = ev.read_selection(status.path)
    assert [r["chosen"] for r in rows] == [0, 0, 0, 1, 0, 1, 1, 0]

    conf, text = _navigator_conf(tmp_path)
    old = "    select: {controller: sac_astar, scenario: long_range, episodes: 50, seed: 3000000}\n    contrasts:\n" \
          "      - *plain_vs_dwa\n      - {better: sac_astar, worse: bench_smooth_select_held_out_via05_bounded"
    where = r"claims.bench_smooth_select_via05_bounded.select.ensemble_top"
    _refused(conf, text, old, old.replace("seed: 3000000}", "seed: 3000000, ensemble_top: 9}"),
             where + r" must be 0 \(the best alone\) or 2 to 8 \(the milestones kept\), got 9")
    _refused(conf, text, old, old.replace("seed: 3000000}", "seed: 3000000, ensemble_top: 1}"), where)
    _refused(conf, text, old, old.replace("seed: 3000000}", "seed: 3000000, confirm_top: 2, confirm_episodes: 10, "
                                                             "ensemble_top: 3}"),
             where + r" must be 0 \(the best alone\) or 2 to 2 \(the milestones confirmed\)")


def test_a_selection_copies_the_scores_another_claim_made_on_the_same_episodes(tmp_path, monkeypatch):
    """A confirmation bench on the runs a plain selection bench chose from scores the same 50
    validation episodes per milestone: same_validation says so (and not for another navigator), and
    select_checkpoint copies those folders, without the other's confirmation, instead of
    evaluating again."""
    import sacnav.study.evaluation as ev

    study = load_study("navigator")
    c = study.claims
    assert ev.same_validation(c["bench_budget_500k_confirm_via05_mapped"],
                              c["bench_budget_500k_select_via05_mapped"]) == (True, False)
    assert ev.same_validation(c["bench_smooth_select_via05_mapped"],
                              c["bench_smooth_select_via05_bounded"]) == (False, False)  # miss probability
    assert ev.same_validation(c["bench_smooth_select_via05_mapped"], c["smooth_select"]) == (False, False)
    claim = c["bench_smooth_select_via05_bounded"]
    trainer = c["smooth_select"]
    run = run_dir(tmp_path, study, "smooth_select/nav_smooth", 0)
    _fake_run(run, trainer.budget, trainer.milestones, [0.1, 0.5, 0.6, 0.7, 0.7, 0.65, 0.6, 0.72])
    steps = [int(r["step"]) for r in csv.DictReader((run / "eval.csv").open())]
    (run / "checkpoints").mkdir()
    other = tmp_path / "navigator" / "other_bench"
    for k, step in enumerate(steps):
        (run / "checkpoints" / f"eval_{step}.pt").write_bytes(b"")
        scored = other / "seed0" / "selection" / f"step{step}"
        (scored / "confirm").mkdir(parents=True)
        _write_validation_summary(scored, 0.5 + 0.05 * k, 0.1)
    launched = []
    monkeypatch.setattr("sacnav.export.export", lambda checkpoint, fmt, out: (Path(out), 0.0))
    monkeypatch.setattr(ev, "launch", lambda cmd, log: launched.append(cmd) or 1)
    (status,) = ev.evaluation_status(tmp_path, study, claim, [0])
    # The estimate prices what will be copied at nothing: only the three test sets are left.
    rates = ev.RecordedRates({("sac_astar", "two_rooms", sc): 1.0 for sc in claim.scenarios}, {})
    assert ev.estimated_evaluation_seconds(claim, status, rates)[0] == 8 * 50 + 3 * 100
    assert ev.estimated_evaluation_seconds(claim, status, rates, shared=[other])[0] == 3 * 100
    # Two claims that will share scores neither has made yet: the second prices none of them.
    priced: set = set()
    assert ev.estimated_evaluation_seconds(claim, status, rates, priced=priced)[0] == 8 * 50 + 3 * 100
    assert ev.estimated_evaluation_seconds(claim, status, rates, priced=priced)[0] == 3 * 100
    assert ev.select_checkpoint(claim, status, 1, tmp_path / "log", shared=[other]) == 0
    assert launched == []
    rows = ev.read_selection(status.path)
    assert [r["success_rate"] for r in rows] == pytest.approx([0.5 + 0.05 * k for k in range(8)])
    assert rows[-1]["chosen"] == 1
    assert (status.path / "selection" / f"step{steps[0]}" / "summary.json").exists()
    assert not (status.path / "selection" / f"step{steps[0]}" / "confirm").exists()


def test_choose_prefers_success_then_fewer_collisions_then_spl_then_the_later_step():
    from sacnav.study.evaluation import choose

    def row(step, success, collision, spl):
        return {"step": step, "success_rate": success, "collision_rate": collision, "spl": spl}

    assert choose([row(1, 0.8, 0.0, 0.9), row(2, 0.9, 0.1, 0.5)])["step"] == 2
    assert choose([row(1, 0.9, 0.05, 0.5), row(2, 0.9, 0.1, 0.9)])["step"] == 1
    assert choose([row(1, 0.9, 0.1, 0.8), row(2, 0.9, 0.1, 0.7)])["step"] == 1
    assert choose([row(1, 0.9, 0.1, 0.8), row(2, 0.9, 0.1, 0.8)])["step"] == 2


def test_a_confirmed_selection_scores_the_best_again_and_chooses_on_all_their_episodes(tmp_path, monkeypatch):
    """select.confirm_top: the best milestones of the 50-episode scores are scored on the
    confirmation's further episodes (the same sequence continued, none repeated), and the choice
    among them is on all their validation episodes pooled; selection.csv and the report say so."""
    import sacnav.study.evaluation as ev
    from sacnav.study.report import _selection_table

    study = load_study("navigator")
    claim = study.claims["bench_budget_500k_confirm_via05_mapped"]
    assert claim.select is not None and (claim.select.confirm_top, claim.select.confirm_episodes) == (3, 150)
    trainer = study.claims["budget_500k"]
    run = run_dir(tmp_path, study, "budget_500k/nav_smooth", 0)
    _fake_run(run, trainer.budget, trainer.milestones, list(np.linspace(0.5, 0.7, trainer.milestones)))
    steps = [int(r["step"]) for r in csv.DictReader((run / "eval.csv").open())]
    (run / "checkpoints").mkdir()
    for step in steps:
        (run / "checkpoints" / f"eval_{step}.pt").write_bytes(b"")
    (status,) = ev.evaluation_status(tmp_path, study, claim, [0])
    assert status.state == "missing" and list(status.candidates) == steps
    rates = ev.RecordedRates({("sac_astar", "two_rooms", sc): 1.0 for sc in claim.scenarios}, {})
    assert ev.estimated_evaluation_seconds(claim, status, rates)[0] == 10 * 50 + 3 * 150 + 3 * 100

    network, actor = run / "checkpoints" / f"eval_{steps[0]}.pt", tmp_path / "a.npz"
    cmd = ev.confirm_command(claim, network, actor, tmp_path / "out", 2)
    assert [c for c in cmd if c.startswith(("episodes=", "seed=", "scenario="))] == [
        "scenario=long_range", "seed=3000000", "episodes=200"]
    assert f"only=[{','.join(str(k) for k in range(50, 200))}]" in cmd

    # 50-episode scores: milestones 3, 6 and 9 tie at 1.00 (9 the later, ranked first), 5 at 0.98;
    # on the next 150 episodes milestone 6 holds best (pooled 197/200) and is chosen.
    first = {steps[i]: (1.0, 0.0) for i in (3, 6, 9)} | {steps[5]: (0.98, 0.02)}
    more = {steps[3]: (0.96, 0.04), steps[6]: (0.98, 0.02), steps[9]: (0.94, 0.04)}
    launched = []

    def fake_launch(cmd, log):
        out = Path(next(c for c in cmd if c.startswith("out=")).split("=", 1)[1])
        confirming = out.name == "confirm"
        step = int((out.parent if confirming else out).name.removeprefix("step"))
        launched.append((step, confirming))
        success, collision = (more if confirming else first).get(step, (0.5, 0.3))
        out.mkdir(parents=True, exist_ok=True)
        _write_validation_summary(out, success, collision)
        return 0

    def fake_export(checkpoint, fmt, out):
        Path(out).write_bytes(Path(checkpoint).name.encode())
        return Path(out), 0.0

    monkeypatch.setattr("sacnav.export.export", fake_export)
    monkeypatch.setattr(ev, "launch", fake_launch)
    assert ev.select_checkpoint(claim, status, 2, tmp_path / "log") == 0
    assert launched == [(s, False) for s in steps] + [(steps[9], True), (steps[6], True), (steps[3], True)]
    assert (status.path / "actor.npz").read_bytes() == f"eval_{steps[6]}.pt".encode()
    rows = ev.read_selection(status.path)
    assert [r["confirmed"] for r in rows] == [0, 0, 0, 1, 0, 0, 1, 0, 0, 1]
    assert [r["chosen"] for r in rows] == [0] * 6 + [1] + [0] * 3
    assert rows[6]["pooled_success_rate"] == pytest.approx((50 * 1.0 + 150 * 0.98) / 200)
    assert rows[3]["pooled_collision_rate"] == pytest.approx((50 * 0.0 + 150 * 0.04) / 200)
    assert np.isnan(rows[5]["pooled_success_rate"])
    text = "\n".join(_selection_table(tmp_path, study, claim))
    assert "scored on 150 more validation episodes" in text
    assert "| 350,000 | 0.63 | **1.00 (0.00) -> 0.985 (0.015)** |" in text
    assert "| 500,000 | 0.70* | 1.00 (0.00) -> 0.955 (0.030) |" in text
    # A crashed selection goes on where it stopped: nothing is scored twice, and the estimate
    # prices only the confirmation left (one milestone's 150 episodes) and the test sets.
    (status.path / "selection.csv").unlink()
    (status.path / "selection" / f"step{steps[3]}" / "confirm" / "summary.json").unlink()
    status = ev.evaluation_status(tmp_path, study, claim, [0])[0]
    assert ev.estimated_evaluation_seconds(claim, status, rates)[0] == 150 + 3 * 100
    launched.clear()
    assert ev.select_checkpoint(claim, status, 2, tmp_path / "l") == 0
    assert launched == [(steps[3], True)]


def test_a_confirmation_is_validated(tmp_path):
    conf, text = _navigator_conf(tmp_path)
    # Two claims confirm the same way; the policies line names budget_500k's.
    old = "policies: budget_500k/nav_smooth\n    select: {controller: sac_astar, scenario: long_range, episodes: 50, " \
          "seed: 3000000, confirm_top: 3, confirm_episodes: 150}"
    where = r"claims.bench_budget_500k_confirm_via05_mapped.select"
    _refused(conf, text, old, old.replace("confirm_top: 3", "confirm_top: 0"),
             where + r".confirm_episodes=150 with confirm_top=0")
    _refused(conf, text, old, old.replace("confirm_top: 3", "confirm_top: 1"),
             where + r": confirm_top must be 0 \(no confirmation\) or >= 2 with confirm_episodes >= 1, got "
                     r"confirm_top=1, confirm_episodes=150")
    _refused(conf, text, old, old.replace("confirm_episodes: 150", "confirm_episodes: 0"),
             where + r": confirm_top must be 0 .* got confirm_top=3, confirm_episodes=0")
    # The confirmation's episodes count in the overlap with the held-out goals.
    _refused(conf, text, old, old.replace("seed: 3000000", "seed: 999850"),
             where + r": validation seeds 999850..1000049 overlap the held-out goals' seeds")


def test_a_claim_left_out_of_the_order_is_refused(tmp_path):
    """Every claim is in ``order``: one left out would be neither run by default nor reported."""
    conf, text = _navigator_conf(tmp_path)
    _refused(conf, text, " smooth_bins36, bench_smooth_bins36_select", " bench_smooth_bins36_select",
             r"order leaves out claims \['smooth_bins36'\]")
    _refused(conf, text, "order: [planner_in_loop, ", "order: [not_a_claim, planner_in_loop, ",
             r"order names unknown claims \['not_a_claim'\]")


def test_a_one_policy_contrast_takes_its_interval_over_the_test_episodes(tmp_path):
    """A claim with one seed has no interval across seeds: the difference is the paired t over
    the episodes both controllers ran (success, collision, timeout, SPL per episode)."""
    from scipy.special import stdtrit

    from sacnav.study.report import episode_difference

    outcomes = {"a": ["success"] * 8 + ["collision_static", "timeout"], "b": ["success"] * 10}
    for name, rows in outcomes.items():
        (tmp_path / name).mkdir()
        lines = ["controller,scenario,episode,outcome,spl"] + [
            f"sac_astar,long_range,{k},{o},{0.9 if o == 'success' else 0.0}" for k, o in enumerate(rows)]
        (tmp_path / name / "episodes.csv").write_text("\n".join(lines) + "\n")
    a, b = (tmp_path / "a", "sac_astar"), (tmp_path / "b", "sac_astar")
    d = episode_difference(a, b, "long_range", "success_rate")
    half = float(stdtrit(9, 0.975)) * np.std([0.0] * 8 + [-1.0, -1.0], ddof=1) / np.sqrt(10)
    assert d.method == "paired t over episodes"
    assert (d.value, d.low, d.high) == pytest.approx((-0.2, -0.2 - half, -0.2 + half))
    assert episode_difference(a, b, "long_range", "collision_rate").value == pytest.approx(0.1)
    assert episode_difference(a, b, "long_range", "spl").value == pytest.approx(-0.18)
    with pytest.raises(StudyError, match="no per-episode values of discomfort_frequency"):
        episode_difference(a, b, "long_range", "discomfort_frequency")


def test_one_seed_benches_are_reported_with_intervals_over_their_episodes(tmp_path):
    """budget_500k's benches have one seed: against dwa_astar (the references) and against
    another claim's policies (seed 0 of each, or one run against seven) the report pairs the same
    test episodes instead of failing for want of two seeds."""
    study = load_study("navigator")
    outcomes = {"bench_budget_500k_select_via05_mapped/seed0": ["success"] * 8 + ["collision_static", "timeout"],
                "bench_budget_500k_held_out_via05_mapped/seed0": ["success"] * 6 + ["collision_static"] * 4,
                "bench_smooth_select_via05_mapped/seed0": ["success"] * 9 + ["collision_static"]}
    folders = {**{k: ("sac_astar", v) for k, v in outcomes.items()},
               "bench_smooth_select_via05_mapped/references": ("dwa_astar", ["success"] * 10)}
    for folder, (controller, rows) in folders.items():
        out = tmp_path / "navigator" / folder
        episodes = [{"controller": controller, "scenario": sc, "episode": k, "outcome": o,
                     "spl": 0.9 if o == "success" else 0.0}
                    for sc in ("long_range", "standard", "same_room") for k, o in enumerate(rows)]
        _write_csv(out / "episodes.csv", episodes)
        n = len(rows)
        metrics = {"success_rate": rows.count("success") / n, "collision_rate": rows.count("collision_static") / n,
                   "spl": 0.9 * rows.count("success") / n}
        (out / "summary.json").write_text(json.dumps([
            {"controller": controller, "world": "two_rooms", "scenario": sc,
             "metrics": {k: {"value": v, "n": n} for k, v in metrics.items()}}
            for sc in ("long_range", "standard", "same_room")]))
    results = collect(tmp_path, study)

    def row(claim, worse, metric):
        return next(r for r in results[claim].rows
                    if r.contrast.worse == worse and r.metric == metric and r.scenario == "long_range")

    vs_dwa = row("bench_budget_500k_select_via05_mapped", "bench_budget_500k_select_via05_mapped/dwa_astar",
                 "success_rate")
    assert vs_dwa.diff.value == pytest.approx(-0.2) and vs_dwa.diff.method == "paired t over episodes"
    assert vs_dwa.note.startswith("one policy, over its test episodes") and vs_dwa.verdict == "inconclusive"
    collisions = row("bench_budget_500k_select_via05_mapped", "bench_budget_500k_select_via05_mapped/dwa_astar",
                     "collision_rate")
    assert collisions.diff.value == pytest.approx(0.1)
    # One run against the seven of the 80,000-step claim: its seed 0, episode by episode.
    longer = row("bench_budget_500k_select_via05_mapped", "bench_smooth_select_via05_mapped/sac_astar", "success_rate")
    assert longer.diff.value == pytest.approx(-0.1) and "seed 0 of each" in longer.note
    assert "0:1 discordant" in longer.note
    held_out = row("bench_budget_500k_held_out_via05_mapped", "bench_budget_500k_select_via05_mapped/sac_astar",
                   "success_rate")
    assert held_out.diff.value == pytest.approx(-0.2) and "0:2 discordant" in held_out.note
    assert held_out.verdict == "inconclusive"


def test_more_validation_scores_only_episodes_the_selection_did_not_see():
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from more_validation import validation_command

    study = load_study("navigator")
    claim = study.claims["bench_smooth_finetune_tight_select_via05_mapped"]
    cmd = validation_command(claim, Path("actor.npz"), Path("out"), first=claim.select.episodes, episodes=4, workers=1)
    args = dict(a.split("=", 1) for a in cmd[3:])
    assert args["seed"] == str(claim.select.seed) and args["scenario"] == claim.select.scenario
    # The sequence continued past the 50 episodes that chose the checkpoint, none repeated.
    assert args["episodes"] == "54" and args["only"] == "[50,51,52,53]"
    # The claim's deployment settings kept, its test-set episode count not.
    assert args["navigator.via_spacing"] == "0.5" and args["navigator.bounds"] == "[0,0,12,6]"
    assert sum(a.startswith("episodes=") for a in cmd) == 1
    # A claim without a selection is scored on the default selection's sequence.
    start = validation_command(study.claims["bench_smooth_start_via05_mapped"], Path("a.npz"), Path("o"), 50, 4, 1)
    assert "seed=3000000" in start and "controller=[sac_astar]" in start
    # A classic reference drives the same episodes without a checkpoint.
    ref = validation_command(claim, None, Path("o"), 50, 4, 1, controller="dwa_astar")
    assert "controller=[dwa_astar]" in ref and not any(a.startswith("checkpoint=") for a in ref)
    assert [a for a in ref if a.startswith("only=")] == ["only=[50,51,52,53]"]
    # A claim deploying another's choices in the hybrid drives its own controller and recovery;
    # the classic reference drives without them.
    hybrid = study.claims["bench_smooth_select_hybrid_via05_mapped"]
    cmd = validation_command(hybrid, Path("a.npz"), Path("o"), 50, 4, 1)
    assert "controller=[sac_astar_shield]" in cmd and "recovery.patience=10.0" in cmd and "seed=3000000" in cmd
    ref = validation_command(hybrid, None, Path("o"), 50, 4, 1, controller="dwa_astar")
    assert not any(a.startswith("recovery.") for a in ref)


def test_a_claim_deploys_the_checkpoints_another_chose(tmp_path):
    """chosen_by: the seeds' policies are the actor.npz the selecting claim wrote, not the runs'
    held-out best; a claim that names a non-selecting claim, other runs or seeds it never chose is
    refused, naming the key."""
    from sacnav.study.evaluation import policy_file

    study = load_study("navigator")
    claim = study.claims["bench_smooth_select_hybrid_via05_mapped"]
    assert claim.chosen_by == "bench_smooth_select_via05_mapped" and claim.select is None
    assert policy_file(tmp_path, study, claim, 13) == \
        tmp_path / "navigator" / "bench_smooth_select_via05_mapped" / "seed13" / "actor.npz"
    conf, text = _navigator_conf(tmp_path)
    # The hybrid bench's block up to its chosen_by line (other claims name the same choice).
    line = "chosen_by: bench_smooth_select_via05_mapped"
    start = text.index("  bench_smooth_select_hybrid_via05_mapped:\n")
    old = text[start:text.index(line, start) + len(line)]
    where = r"claims.bench_smooth_select_hybrid_via05_mapped.chosen_by"
    _refused(conf, text, old, old.replace(line, "chosen_by: bench_smooth_start_via05_mapped"),
             where + r" 'bench_smooth_start_via05_mapped' must be an evaluation claim with select:")
    _refused(conf, text, old, old.replace(line, "chosen_by: bench_smooth_tight_select_via05_mapped"),
             where + r" 'bench_smooth_tight_select_via05_mapped' chooses among 'smooth_tight/nav_smooth_tight'")
    # The snapshot bench selects among the same runs, for seeds 7 and 8 only.
    _refused(conf, text, old, old.replace(line, "chosen_by: bench_smooth_snapshot_via05_mapped"),
             where + r": seeds \[0, 1, 2, 3, 4, 5, 6, 9, 10, 11, 12, 13, 14\] are not chosen by "
             r"'bench_smooth_snapshot_via05_mapped'")
