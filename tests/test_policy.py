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


def test_torch_and_numpy_give_the_same_gaussian_and_onnx_cannot_sample(files):
    """The sample fallback's Gaussian: the numpy file reproduces the torch actor's mean and bounded
    std, its tanh(mean) is the deterministic action, and the ONNX export (mean only) is refused."""
    from sacnav.agents.networks import LOG_STD_MAX, LOG_STD_MIN
    from sacnav.policy import can_sample, sample_action
    from sacnav.robot import exported

    assert (exported.LOG_STD_MIN, exported.LOG_STD_MAX) == (LOG_STD_MIN, LOG_STD_MAX)
    torch_policy, numpy_policy, onnx_policy = (load_policy(p) for p in files)
    for obs in sample_observations(torch_policy, 8, seed=5):
        (m_t, s_t), (m_n, s_n) = torch_policy.gaussian(obs), numpy_policy.gaussian(obs)
        np.testing.assert_allclose(m_n, m_t, atol=1e-5)
        np.testing.assert_allclose(s_n, s_t, rtol=1e-5)
        assert np.all((s_t >= np.exp(LOG_STD_MIN)) & (s_t <= np.exp(LOG_STD_MAX)))
        np.testing.assert_allclose(np.tanh(m_n), numpy_policy.normalised(obs), atol=1e-5)
    assert can_sample(torch_policy) and can_sample(numpy_policy) and not can_sample(onnx_policy)
    with pytest.raises(CheckpointError, match="ONNX export has the mean only"):
        sample_action(onnx_policy, obs, np.random.default_rng(0))


def test_sampled_actions_follow_the_squashed_gaussian(files):
    """tanh(mean + std z) in env units: within the bounds, and its pre-tanh spread is the std."""
    from sacnav.policy import sample_action

    policy = load_policy(files[1])
    obs = sample_observations(policy, 1, seed=6)[0]
    mean, std = policy.gaussian(obs)
    rng = np.random.default_rng(7)
    a = np.stack([sample_action(policy, obs, rng) for _ in range(4000)])
    assert np.all(a >= policy.action_low) and np.all(a <= policy.action_high)
    u = np.arctanh(np.clip(a / policy.action_high, -1 + 1e-12, 1 - 1e-12))
    np.testing.assert_allclose(u.mean(0), mean, atol=4 * std.max() / np.sqrt(4000) + 1e-3)
    np.testing.assert_allclose(u.std(0), std, rtol=0.08)
