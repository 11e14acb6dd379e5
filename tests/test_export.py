"""Policy export: torch, onnxruntime and the numpy forward pass agree; metadata; CLI; no torch needed."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from sacnav.agents.sac import SACConfig
from sacnav.config import env_config_from_dict
from sacnav.export import export, main, sample_observations
from sacnav.policy import load_policy
from sacnav.robot.exported import ExportError, NumpyPolicy, OnnxPolicy, load_exported
from sacnav.training import LoggingConfig, RunConfig, TrainConfig, Workspace

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    """A real workspace checkpoint with a tiny actor (untrained, but the format is the real one)."""
    torch.manual_seed(0)
    env = env_config_from_dict({"world": "two_rooms", "action": {"mode": "decoupled"}, "control_hz": 5})
    config = RunConfig(TrainConfig(total_steps=1, threads=1, logging=LoggingConfig(tensorboard=False, progress=False)),
                       env, SACConfig(hidden=[32, 16], buffer_size=64, batch_size=8))
    workspace = Workspace(config, tmp_path_factory.mktemp("run"))
    # Large head weights push tanh into saturation for some inputs, so the parity covers both ends.
    with torch.no_grad():
        workspace.agent.actor.head.weight.mul_(20)
    return workspace.save("best")


@pytest.fixture(scope="module")
def exports(checkpoint, tmp_path_factory):
    out = tmp_path_factory.mktemp("export")
    npz, npz_error = export(checkpoint, "npz", out / "policy.npz")
    onnx_path, onnx_error = export(checkpoint, "onnx", out / "policy.onnx")
    return npz, onnx_path, npz_error, onnx_error


def test_torch_onnxruntime_and_numpy_agree(checkpoint, exports):
    npz, onnx_path, npz_error, onnx_error = exports
    torch_policy = load_policy(checkpoint)
    numpy_policy, onnx_policy = NumpyPolicy.load(npz), OnnxPolicy(onnx_path)
    obs = sample_observations(torch_policy, 512, seed=1)
    a_torch, a_numpy, a_onnx = torch_policy(obs), numpy_policy(obs), onnx_policy(obs)
    assert a_torch.shape == a_numpy.shape == a_onnx.shape == (512, 2)
    # float32 throughout; with the head scaled 20x the pre-activations reach ~100, where numpy's,
    # torch's and onnxruntime's kernels sum in different orders (seen: 2.4e-5 rad/s on an AMD EPYC
    # Zen 3, under 1e-5 on Sapphire Rapids). 5e-5 rad/s is still 1e-5 of the range.
    assert np.abs(a_torch - a_numpy).max() < 5e-5 and np.abs(a_torch - a_onnx).max() < 5e-5
    assert max(npz_error, onnx_error) < 5e-5  # the exporter's own check
    # Saturated and unsaturated actions are both covered, within the bounds (rad/s).
    assert np.isclose(np.abs(a_torch), 5.0, atol=1e-3).any() and (np.abs(a_torch) < 4.0).any()
    assert np.abs(a_numpy).max() <= 5.0
    # One observation gives one action.
    np.testing.assert_allclose(numpy_policy(obs[0]), a_numpy[0])
    np.testing.assert_allclose(onnx_policy(obs[0]), a_onnx[0], atol=1e-6)
    with pytest.raises(ValueError, match="observation must have shape"):
        numpy_policy(obs[:, :10])


def test_metadata_rebuilds_the_env_config(checkpoint, exports):
    npz, onnx_path, *_ = exports
    torch_policy = load_policy(checkpoint)
    for path in (npz, onnx_path):
        policy = load_exported(path)
        assert policy.env_config == torch_policy.env_config  # every field, nested
        assert policy.env_config.task.goal_distance == (1.0, math.inf)  # non-finite floats survive JSON
        assert policy.env_config.action.mode == "decoupled"
        np.testing.assert_array_equal(policy.action_low, torch_policy.action_low)
        np.testing.assert_array_equal(policy.action_high, torch_policy.action_high)
        assert policy.metadata.hidden == [32, 16] and policy.obs_dim == 104
        assert len(policy.metadata.source["sha256"]) == 64


def test_onnx_model_is_valid_with_a_dynamic_batch(exports):
    import onnx

    model = onnx.load(exports[1])
    onnx.checker.check_model(model, full_check=True)
    assert model.ir_version == 8 and model.opset_import[0].version == 17
    (inp,), (out,) = model.graph.input, model.graph.output
    assert (inp.name, out.name) == ("obs", "action")
    assert inp.type.tensor_type.shape.dim[0].dim_param == "batch"


def test_export_cli(checkpoint, tmp_path, capsys):
    out = tmp_path / "p.npz"
    assert main([f"checkpoint={checkpoint}", "format=npz", f"out={out}"]) == 0
    assert "max |torch - npz|" in capsys.readouterr().out and out.is_file()
    missing = [f"checkpoint={tmp_path / 'missing.pt'}", "format=onnx", f"out={tmp_path / 'p.onnx'}"]
    for argv, match in [(missing, "sacnav.export: error: no checkpoint"),
                        ([f"checkpoint={checkpoint}", "format=tflite"], "format must be one of onnx, npz"),
                        (["format=onnx"], "checkpoint=PATH is required"),
                        ([f"checkpoint={checkpoint}", "format=npz", "output=x"], "unknown argument"),
                        ([str(checkpoint)], "not of the form key=value")]:
        with pytest.raises(SystemExit) as exit_info:
            main(argv)
        assert exit_info.value.code == 2 and match in capsys.readouterr().err
    with pytest.raises(ExportError, match=r"must end in \.onnx"):
        export(checkpoint, "onnx", tmp_path / "p.npz")


def test_python_m_entry_point(checkpoint, tmp_path):
    out = tmp_path / "cli.onnx"
    result = subprocess.run([sys.executable, "-m", "sacnav.export", f"checkpoint={checkpoint}", "format=onnx",
                             f"out={out}"], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    assert out.is_file()


def test_npz_policy_and_dry_run_work_without_torch(exports, tmp_path):
    """Boards without torch: the numpy policy and the whole runtime load with torch blocked."""
    npz = exports[0]
    code = f"""
import sys
sys.modules["torch"] = None  # any import of torch now fails
import numpy as np
from sacnav.robot.exported import load_exported
from sacnav.robot.config import RuntimeConfig
from sacnav.robot.runtime import build
policy = load_exported({str(npz)!r})
action = policy(np.zeros(policy.obs_dim, np.float32))
assert action.shape == (2,) and np.all(np.abs(action) <= 5.0)
config = RuntimeConfig(policy={str(npz)!r}, dry_run=True, max_steps=5, log_dir={str(tmp_path)!r})
result = build(config).loop.run()
assert result.status == "max_steps" and result.driven_steps == 5, result
assert not any(name == "torch" or name.startswith("torch.") for name in sys.modules if sys.modules[name])
print("ok")
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0 and result.stdout.strip().endswith("ok"), result.stderr
