"""One Policy protocol for torch, numpy and ONNX policies: load_policy picks by suffix, the
evaluation runs an exported file, and an exported npz can be exported again."""

import numpy as np
import pytest
import torch

from sacnav.agents.sac import SACConfig
from sacnav.config import env_config_from_dict
from sacnav.export import export, sample_observations
from sacnav.navigation.evaluation import EvaluateConfig, evaluate
from sacnav.policy import Policy, TorchPolicy, load_policy
from sacnav.robot.exported import NumpyPolicy, OnnxPolicy
from sacnav.training import LoggingConfig, RunConfig, TrainConfig, Workspace
from sacnav.training.checkpoint import CheckpointError


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    torch.manual_seed(0)
    env = env_config_from_dict({"world": "two_rooms", "control_hz": 5})
    config = RunConfig(TrainConfig(total_steps=1, threads=1, logging=LoggingConfig(tensorboard=False, progress=False)),
                       env, SACConfig(hidden=[32, 16], buffer_size=64, batch_size=8))
    ckpt = Workspace(config, tmp_path_factory.mktemp("run")).save("best")
    out = tmp_path_factory.mktemp("export")
    npz, _ = export(ckpt, "npz", out / "policy.npz")
    onnx_path, _ = export(ckpt, "onnx", out / "policy.onnx")
    return ckpt, npz, onnx_path


def test_load_policy_by_suffix_implements_the_protocol(files):
    kinds = [type(load_policy(p)) for p in files]
    assert kinds == [TorchPolicy, NumpyPolicy, OnnxPolicy]
    policies = [load_policy(p) for p in files]
    obs = sample_observations(policies[0], 64, seed=3)
    for p in policies:
        assert isinstance(p, Policy)
        assert p.obs_dim == policies[0].obs_dim and p.env_config == policies[0].env_config
        # normalised() and __call__() agree through the action bounds, for every kind.
        np.testing.assert_allclose(p(obs), p.normalised(obs) * 5.0, atol=1e-5)
        np.testing.assert_allclose(p(obs), policies[0](obs), atol=1e-5)


def test_load_policy_refuses_unknown_and_missing_files(tmp_path):
    with pytest.raises(CheckpointError, match=r"unknown policy file type '\.txt'.*\.pt, \.npz, \.onnx"):
        load_policy(tmp_path / "policy.txt")
    with pytest.raises(CheckpointError, match="no exported policy at"):
        load_policy(tmp_path / "missing.npz")


def test_export_from_an_exported_npz_keeps_the_lineage(files, tmp_path):
    ckpt, npz, _ = files
    onnx_again, error = export(npz, "onnx", tmp_path / "again.onnx")
    assert error < 1e-5
    again = OnnxPolicy(onnx_again)
    assert again.metadata.source["exported_from"]["checkpoint"] == str(ckpt)
    obs = sample_observations(again, 32, seed=4)
    np.testing.assert_allclose(again(obs), load_policy(ckpt)(obs), atol=1e-5)


def test_evaluate_runs_the_exported_file_like_the_checkpoint(files, tmp_path):
    """The evaluator drives the exact file the robot runs; float32 numpy against torch changes an
    action by ~1e-6 rad/s at most, which leaves these episodes' outcomes and lengths unchanged."""
    ckpt, npz, _ = files
    rows = {}
    for name, path in (("pt", ckpt), ("npz", npz)):
        ec = EvaluateConfig(controller=["sac", "sac_astar"], episodes=3, checkpoint=str(path),
                            out=str(tmp_path / name), figures=False)
        rows[name] = [(r.controller, r.seed, r.outcome, r.steps) for r in evaluate(ec, {"world": "two_rooms"},
                                                                                   progress=False)["records"]]
    assert rows["pt"] == rows["npz"] and len(rows["pt"]) == 6
