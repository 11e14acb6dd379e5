"""Several actors deployed as one: the median of their normalised actions, loaded from files joined
by '+', refused where the members do not observe and drive alike, driven by the SAC controllers,
and declared by a study's evaluation claim (ensemble: of, members)."""

from pathlib import Path

import numpy as np
import pytest
import torch

from sacnav.agents.sac import SACConfig
from sacnav.config import ConfigError, env_config_from_dict, from_dict
from sacnav.export import export, file_digest, sample_observations
from sacnav.navigation.evaluation import EvaluateConfig, evaluate
from sacnav.policy import Policy, PolicyEnsemble, load_policy, member_paths
from sacnav.training import LoggingConfig, RunConfig, TrainConfig, Workspace
from sacnav.training.checkpoint import CheckpointError


def _actor(tmp_path_factory, seed: int, **env) -> str:
    torch.manual_seed(seed)
    config = RunConfig(TrainConfig(total_steps=1, threads=1, seed=seed,
                                   logging=LoggingConfig(tensorboard=False, progress=False)),
                       env_config_from_dict({"world": "two_rooms", "control_hz": 5, **env}),
                       SACConfig(hidden=[32, 16], buffer_size=64, batch_size=8))
    ckpt = Workspace(config, tmp_path_factory.mktemp(f"run{seed}")).save("best")
    path, _ = export(ckpt, "npz", tmp_path_factory.mktemp(f"export{seed}") / "actor.npz")
    return str(path)


@pytest.fixture(scope="module")
def actors(tmp_path_factory):
    """Three differently initialised actors of one config, and one observing a single frame."""
    same = [_actor(tmp_path_factory, k) for k in (0, 1, 2)]
    other = _actor(tmp_path_factory, 3, observation={"frame_stack": 1})
    return same, other


def test_the_ensemble_acts_as_the_median_of_its_members_normalised_actions(actors):
    same, _ = actors
    members = [load_policy(p) for p in same]
    ensemble = load_policy("+".join(same))
    assert isinstance(ensemble, PolicyEnsemble) and isinstance(ensemble, Policy)
    assert str(ensemble.path) == "+".join(same) and ensemble.env_config == members[0].env_config
    obs = sample_observations(members[0], 64, seed=5)
    a = np.stack([m.normalised(obs) for m in members])  # (member, batch, act_dim)
    # The median of three is the one between the other two, entry by entry.
    expected = a.sum(0) - a.max(0) - a.min(0)
    np.testing.assert_allclose(ensemble.normalised(obs), expected, atol=1e-6)
    # Each member is the middle one somewhere (else the test could not tell a median from a member),
    # and the median is not the mean.
    middle = np.argsort(a, axis=0)[1]
    assert set(np.unique(middle)) == {0, 1, 2}
    assert np.abs(expected - a.mean(0)).max() > 1e-3
    # Two members: the median is their mean.
    pair = load_policy(f"{same[0]}+{same[1]}")
    np.testing.assert_allclose(pair.normalised(obs), a[:2].mean(0), atol=1e-6)
    # Env units: the bounds' rescaling of the mean, +-5 rad/s for the sacnav worlds.
    np.testing.assert_allclose(ensemble(obs), expected * 5.0, atol=1e-6)
    np.testing.assert_allclose(ensemble(obs[0]), expected[0] * 5.0, atol=1e-6)
    # A member twice is the member itself.
    twice = load_policy(f"{same[0]}+{same[0]}")
    np.testing.assert_allclose(twice(obs), members[0](obs), atol=1e-6)


def test_members_that_observe_otherwise_or_bad_joins_are_refused(actors, tmp_path):
    same, other = actors
    with pytest.raises(CheckpointError, match=r"member 1 .* takes \d+ inputs"):
        load_policy(f"{same[0]}+{other}")
    with pytest.raises(CheckpointError, match="has an empty member"):
        load_policy(same[0] + "+")
    with pytest.raises(CheckpointError, match="no exported policy at"):
        load_policy(f"{same[0]}+{tmp_path / 'missing.npz'}")
    with pytest.raises(ValueError, match="at least 2 members"):
        PolicyEnsemble([load_policy(same[0])])
    assert member_paths("a.npz") == [Path("a.npz")]
    assert member_paths("r/a.npz+b.pt") == [Path("r/a.npz"), Path("b.pt")]


def test_members_trained_at_another_rate_are_refused_naming_the_key(tmp_path_factory, actors):
    same, _ = actors
    fast = _actor(tmp_path_factory, 4, control_hz=20)
    with pytest.raises(CheckpointError, match=r"control_hz: 5(\.0)? vs 20"):
        load_policy(f"{same[0]}+{fast}")


def test_the_controllers_drive_an_ensemble_and_the_critic_selection_refuses_it(actors, tmp_path):
    same, _ = actors
    joined = "+".join(same)
    ec = EvaluateConfig(controller=["sac", "sac_astar"], episodes=2, checkpoint=joined, out=str(tmp_path / "e"),
                        figures=False)
    records = evaluate(ec, {"world": "two_rooms"}, progress=False)["records"]
    assert [r.controller for r in records] == ["sac", "sac", "sac_astar", "sac_astar"]
    assert all(r.steps > 0 for r in records)
    ec = from_dict(EvaluateConfig, {"controller": ["sac_astar"], "episodes": 1, "checkpoint": joined,
                                    "out": str(tmp_path / "s"), "figures": False,
                                    "selection": {"candidates": 4, "critic": str(tmp_path / "critic.pt")}})
    with pytest.raises(ConfigError, match=r"draws from the actor's Gaussian.*an ensemble of actors"):
        evaluate(ec, {"world": "two_rooms"}, progress=False)
    ec = from_dict(EvaluateConfig, {"controller": ["sac_astar"], "episodes": 1, "checkpoint": joined,
                                    "out": str(tmp_path / "r"), "figures": False,
                                    "recovery": {"patience": 5.0, "fallback": "sample"}})
    with pytest.raises(ConfigError, match=r"recovery.fallback=sample draws .*an ensemble of actors"):
        evaluate(ec, {"world": "two_rooms"}, progress=False)


# ---------------------------------------------------------------------- the study's ensemble claims
def _navigator_conf(tmp_path):
    import shutil

    from sacnav.study.spec import CONF

    conf = tmp_path / "conf"
    shutil.copytree(CONF / "arm", conf / "arm")
    (conf / "study").mkdir()
    return conf, (CONF / "study" / "navigator.yaml").read_text()


def test_an_ensemble_claim_evaluates_the_joined_choices_of_its_groups(tmp_path):
    """Each seed of an ensemble claim is its group's chosen actors joined by '+', blocked until
    every member is there, and the command passes each member's absolute path."""
    from sacnav.study.evaluation import evaluate_command, evaluation_status
    from sacnav.study.spec import load_study

    study = load_study("navigator")
    claim = study.claims["bench_smooth_ensemble_via05_mapped"]
    assert claim.ensemble is not None and claim.ensemble.of == "bench_smooth_select_via05_mapped"
    assert claim.ensemble.members == ((0, 1, 2), (3, 4, 5), (6, 7, 8), (9, 10, 11), (12, 13, 14))
    assert claim.seeds == [0, 1, 2, 3, 4]
    results = tmp_path / "results"
    chosen = results / "navigator" / "bench_smooth_select_via05_mapped"
    for seed in (3, 4):
        (chosen / f"seed{seed}").mkdir(parents=True)
        (chosen / f"seed{seed}" / "actor.npz").write_bytes(b"")
    status = evaluation_status(results, study, claim, [1])[0]
    assert status.state == "blocked" and str(chosen / "seed5" / "actor.npz") in status.needs
    (chosen / "seed5").mkdir()
    (chosen / "seed5" / "actor.npz").write_bytes(b"")
    status = evaluation_status(results, study, claim, [1])[0]
    assert status.state == "missing" and status.critic is None and not status.candidates
    cmd = evaluate_command(claim, status, "long_range", 1)
    members = "+".join(str((chosen / f"seed{k}" / "actor.npz").resolve()) for k in (3, 4, 5))
    assert f"checkpoint={members}" in cmd and "controller=[sac,sac_astar]" in cmd


def test_an_ensemble_claim_is_validated(tmp_path):
    """Groups of two or more seeds, disjoint, that the claim it draws on evaluates, as the claim's
    seeds 0, 1, ...; of names an evaluation claim of the same policies."""
    from sacnav.study.spec import load_study

    conf, text = _navigator_conf(tmp_path)
    old = ("    ensemble: {of: bench_smooth_select_via05_mapped, members: [[0, 1, 2], [3, 4, 5], [6, 7, 8], "
           "[9, 10, 11], [12, 13, 14]]}\n")
    where = r"claims.bench_smooth_ensemble_via05_mapped.ensemble"

    def refused(new: str, match: str) -> None:
        assert text.count(old) == 1
        (conf / "study" / "navigator.yaml").write_text(text.replace(old, new))
        with pytest.raises(ConfigError, match=match):
            load_study("navigator", conf=conf)

    (conf / "study" / "navigator.yaml").write_text(text)
    load_study("navigator", conf=conf)
    refused(old.replace("[6, 7, 8]", "[5, 7, 8]"), where + r".members .* share seeds; the groups must be disjoint")
    refused(old.replace("[6, 7, 8]", "[6]"), where + r".members .*: each group needs 2 or more seeds")
    refused(old.replace(", [12, 13, 14]", ""), where + r": the claim's seeds \[0, 1, 2, 3, 4\] must be the groups' "
            r"indices \[0, 1, 2, 3\]")
    refused(old.replace("of: bench_smooth_select_via05_mapped", "of: smooth_select"),
            where + r".of 'smooth_select' must be an evaluation claim of single policies")
    refused(old.replace("of: bench_smooth_select_via05_mapped", "of: bench_smooth_bins36_select_via05_mapped"),
            where + r".of 'bench_smooth_bins36_select_via05_mapped' evaluates 'smooth_bins36/nav_smooth_bins36'")
    refused(old.replace("members: [", "member: ["), where + r" must be \{of: <evaluation claim>")
    # An ensemble contrasted with a one-seed claim's policies would pair ensemble 0 with run 0.
    side = "      - {better: sac_astar, worse: bench_smooth_select_via05_mapped/sac_astar,\n         label: ensemble"
    assert text.count(side) == 1
    (conf / "study" / "navigator.yaml").write_text(
        text.replace(side, side.replace("bench_smooth_select_via05_mapped", "bench_budget_500k_select_via05_mapped")))
    with pytest.raises(ConfigError, match=r"claims.bench_smooth_ensemble_via05_mapped contrast names "
                                          r"bench_budget_500k_select_via05_mapped/sac_astar: an ensemble claim and "
                                          r"a claim of one seed do not pair"):
        load_study("navigator", conf=conf)


# ---------------------------------------------------------------------- one file for the robot
def test_an_ensemble_exports_as_one_file_that_acts_as_its_median(actors, tmp_path):
    """npz (numpy only) and ONNX (TopK median) both reproduce the ensemble; an npz export of it
    exports again; one actor's reader refuses the ensemble file instead of reading one member."""
    from sacnav.robot.exported import ExportError, NumpyEnsemble, NumpyPolicy, OnnxPolicy, load_exported

    same, _ = actors
    ensemble = load_policy("+".join(same))
    obs = sample_observations(ensemble, 128, seed=8)
    npz, error = export("+".join(same), "npz", tmp_path / "ensemble.npz")
    assert error < 1e-5
    packed = load_exported(npz)
    assert isinstance(packed, NumpyEnsemble) and packed.metadata.members == 3
    assert [m["checkpoint"] for m in packed.metadata.source["members"]] == same
    assert [m["sha256"] for m in packed.metadata.source["members"]] == [file_digest(Path(p)) for p in same]
    np.testing.assert_allclose(packed(obs), ensemble(obs), atol=1e-5)
    assert isinstance(load_policy(npz), NumpyEnsemble)  # evaluate, the demo and the robot read it the same way
    onnx_path, error = export(npz, "onnx", tmp_path / "ensemble.onnx")
    assert error < 1e-5
    onnx_policy = OnnxPolicy(onnx_path)
    assert onnx_policy.metadata.members == 3
    # Exported from the ensemble file, every member's source is that file (hashed once), the
    # lineage back to each member's own file kept.
    members = onnx_policy.metadata.source["members"]
    assert {m["sha256"] for m in members} == {file_digest(npz)}
    assert [m["exported_from"]["sha256"] for m in members] == [file_digest(Path(p)) for p in same]
    np.testing.assert_allclose(onnx_policy(obs), ensemble(obs), atol=1e-5)
    # An even count: the mean of the middle two (here, of both).
    pair, _ = export(f"{same[0]}+{same[1]}", "onnx", tmp_path / "pair.onnx")
    expected = (load_policy(same[0])(obs) + load_policy(same[1])(obs)) / 2
    np.testing.assert_allclose(OnnxPolicy(pair)(obs), expected, atol=1e-5)
    with pytest.raises(ExportError, match="holds an ensemble of 3 actors"):
        NumpyPolicy.load(npz)
    with pytest.raises(ExportError, match="needs out=FILE"):
        export("+".join(same), "npz")


def test_the_robot_dry_run_drives_an_ensemble_file(actors, tmp_path, capsys):
    from sacnav.robot.runtime import main

    same, _ = actors
    npz, _ = export("+".join(same), "npz", tmp_path / "ensemble.npz")
    code = main([f"policy={npz}", "dry_run=true", f"log_dir={tmp_path / 'logs'}", "max_steps=6"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "step    5" in out
