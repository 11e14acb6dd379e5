"""Export a trained actor for the robot: ONNX, or numpy ``.npz`` for boards without torch.

    python -m sacnav.export checkpoint=outputs/train/<date>/<time>/checkpoints/best.pt format=onnx out=policy.onnx
    python -m sacnav.export checkpoint=.../best.pt format=npz out=policy.npz
    python -m sacnav.export checkpoint=policies/thesis_5hz_two_rooms.npz format=onnx out=policy.onnx

The file holds the deterministic actor (``tanh(mean)`` rescaled to the action bounds, rad/s) and,
as JSON metadata, the action bounds and the env config of the run (see
:mod:`sacnav.robot.exported`). The ONNX graph is built directly from the actor's layers (Gemm,
Relu, Slice, Tanh, Mul, Add; opset 17, IR version 8, so onnxruntime 1.12 or newer loads it). After
writing, the file is loaded back (onnxruntime, or the numpy forward pass) and compared with torch
on random observations; the export fails if they differ by more than ``tolerance`` (rad/s).
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from sacnav import __version__
from sacnav.policy import Policy, TorchPolicy, load_policy
from sacnav.robot.exported import (
    ONNX_METADATA_KEY,
    ExportedPolicy,
    ExportError,
    NumpyPolicy,
    OnnxPolicy,
    PolicyMetadata,
)

FORMATS = ("onnx", "npz")
OPSET = 17
IR_VERSION = 8

USAGE = """\
usage: python -m sacnav.export checkpoint=PATH format=onnx|npz [out=FILE] [tolerance=1e-4]

Writes the actor of a sacnav training checkpoint (checkpoints/best.pt or last.pt of a run) as ONNX
or as a numpy .npz, with the action bounds and env config as metadata, then checks the file
against torch. out defaults to the checkpoint's path with the format's suffix."""


class ExportMismatch(ExportError):
    """The written file does not reproduce the torch actor: a failure while running (exit 1)."""

    exit_code = 1


def actor_layers(policy: Policy) -> tuple[list[tuple[np.ndarray, np.ndarray]], tuple[np.ndarray, np.ndarray]]:
    """The actor's trunk ``[(W, b), ...]`` (each followed by a ReLU) and head ``(W, b)`` as float32
    arrays, from a torch or a numpy policy; :class:`ExportError` if the trunk is not the
    Linear/ReLU stack this format describes, or the policy is an ONNX file."""
    if isinstance(policy, NumpyPolicy):
        return [(w.copy(), b.copy()) for w, b in policy.trunk], (policy.head[0].copy(), policy.head[1].copy())
    if not isinstance(policy, TorchPolicy):
        raise ExportError(f"cannot export from {policy.path}: export from a training checkpoint (.pt) or an "
                          f".npz policy")
    modules: list[nn.Module] = []

    def flatten(module: nn.Module) -> None:
        if isinstance(module, nn.Sequential):
            for child in module:
                flatten(child)
        else:
            modules.append(module)

    flatten(policy.actor.trunk)
    kinds = [type(m).__name__ for m in modules]
    if len(modules) % 2 or not all(isinstance(a, nn.Linear) and isinstance(r, nn.ReLU)
                                   for a, r in zip(modules[::2], modules[1::2], strict=True)):
        raise ExportError(f"the actor's trunk must alternate Linear and ReLU layers, got {kinds}")

    def arrays(linear: nn.Linear) -> tuple[np.ndarray, np.ndarray]:
        return (linear.weight.detach().cpu().numpy().astype(np.float32),
                linear.bias.detach().cpu().numpy().astype(np.float32))

    linears = [m for m in modules[::2] if isinstance(m, nn.Linear)]  # all of them, checked above
    return [arrays(m) for m in linears], arrays(policy.actor.head)


def policy_metadata(policy: Policy, checkpoint: Path) -> PolicyMetadata:
    digest = hashlib.sha256(checkpoint.read_bytes()).hexdigest()
    hidden = [w.shape[0] for w, _ in actor_layers(policy)[0]]
    source: dict[str, Any] = {"checkpoint": str(checkpoint), "sha256": digest, "sacnav_version": __version__}
    if isinstance(policy, NumpyPolicy) and policy.metadata.source:
        source["exported_from"] = policy.metadata.source  # keep the lineage back to the training run
    return PolicyMetadata(policy.obs_dim, policy.act_dim, hidden, np.asarray(policy.action_low).tolist(),
                          np.asarray(policy.action_high).tolist(), policy.env_config, dict(policy.env_raw), source)


def export_npz(policy: Policy, out: str | Path, metadata: PolicyMetadata) -> Path:
    trunk, head = actor_layers(policy)
    return NumpyPolicy(trunk, head, metadata).save(out)


def export_onnx(policy: Policy, out: str | Path, metadata: PolicyMetadata) -> Path:
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    trunk, (head_w, head_b) = actor_layers(policy)
    act_dim = policy.act_dim
    inits, nodes = [], []
    x = "obs"
    for i, (w, b) in enumerate(trunk):
        inits += [numpy_helper.from_array(w, f"trunk.{i}.weight"), numpy_helper.from_array(b, f"trunk.{i}.bias")]
        nodes += [helper.make_node("Gemm", [x, f"trunk.{i}.weight", f"trunk.{i}.bias"], [f"trunk.{i}.linear"],
                                   transB=1),
                  helper.make_node("Relu", [f"trunk.{i}.linear"], [f"trunk.{i}.relu"])]
        x = f"trunk.{i}.relu"
    scale = ((policy.action_high - policy.action_low) / 2).astype(np.float32)
    bias = ((policy.action_high + policy.action_low) / 2).astype(np.float32)
    inits += [numpy_helper.from_array(head_w, "head.weight"), numpy_helper.from_array(head_b, "head.bias"),
              numpy_helper.from_array(np.array([0], np.int64), "mean.start"),
              numpy_helper.from_array(np.array([act_dim], np.int64), "mean.end"),
              numpy_helper.from_array(np.array([1], np.int64), "mean.axis"),
              numpy_helper.from_array(scale, "action.scale"), numpy_helper.from_array(bias, "action.bias")]
    nodes += [helper.make_node("Gemm", [x, "head.weight", "head.bias"], ["head.out"], transB=1),
              helper.make_node("Slice", ["head.out", "mean.start", "mean.end", "mean.axis"], ["mean"]),
              helper.make_node("Tanh", ["mean"], ["action.normalised"]),
              helper.make_node("Mul", ["action.normalised", "action.scale"], ["action.scaled"]),
              helper.make_node("Add", ["action.scaled", "action.bias"], ["action"])]
    graph = helper.make_graph(
        nodes, "sacnav_actor", [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["batch", policy.obs_dim])],
        [helper.make_tensor_value_info("action", TensorProto.FLOAT, ["batch", act_dim])], initializer=inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", OPSET)], producer_name="sacnav",
                              producer_version=__version__,
                              doc_string="sacnav SAC actor: deterministic action tanh(mean) in env units (rad/s)")
    model.ir_version = IR_VERSION
    helper.set_model_props(model, {ONNX_METADATA_KEY: metadata.to_json()})
    onnx.checker.check_model(model, full_check=True)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    onnx.save(model, out)
    return out


def sample_observations(policy: Policy, n: int, seed: int = 0) -> np.ndarray:
    """``n`` observations to compare exports on: uniform within the observation space of the
    policy's env (goal offsets within 20 m), standard normal for other envs."""
    rng = np.random.default_rng(seed)
    if policy.env_config is None:
        return rng.standard_normal((n, policy.obs_dim)).astype(np.float32)
    from sacnav.envs.observation import ObservationBuilder

    space = ObservationBuilder.from_env_config(policy.env_config, goal_bound=20.0).space()
    return rng.uniform(space.low, space.high, (n, policy.obs_dim)).astype(np.float32)


def max_difference(policy: Policy, exported: ExportedPolicy, obs: np.ndarray) -> float:
    """Largest absolute difference (env units) between torch and an export on ``obs``."""
    return float(np.max(np.abs(policy(obs) - exported(obs))))


def export(checkpoint: str | Path, fmt: str, out: str | Path | None = None,
           tolerance: float = 1e-4) -> tuple[Path, float]:
    """Export and verify; returns the file and the largest torch-vs-export difference (rad/s)."""
    if fmt not in FORMATS:
        raise ExportError(f"unknown format {fmt!r}; valid choices: {', '.join(FORMATS)}")
    checkpoint = Path(checkpoint)
    policy = load_policy(checkpoint)
    out = Path(out) if out is not None else checkpoint.with_suffix(f".{fmt}")
    if out.suffix != f".{fmt}":
        raise ExportError(f"out={out} must end in .{fmt} for format={fmt} (the robot picks the reader by suffix)")
    metadata = policy_metadata(policy, checkpoint)
    path = export_onnx(policy, out, metadata) if fmt == "onnx" else export_npz(policy, out, metadata)
    exported = OnnxPolicy(path) if fmt == "onnx" else NumpyPolicy.load(path)
    error = max_difference(policy, exported, sample_observations(policy, 256))
    if not error <= tolerance:
        raise ExportMismatch(f"{path} differs from the torch actor by {error:.3g} (more than {tolerance:g})")
    return path, error


def _main(args: dict[str, Any]) -> int:
    from sacnav.cliargs import UsageError

    unknown = set(args) - {"checkpoint", "format", "out", "tolerance"}
    if unknown:
        raise UsageError(f"unknown argument(s) {', '.join(sorted(unknown))}")
    if "checkpoint" not in args:
        raise UsageError("checkpoint=PATH is required")
    fmt = args.get("format")
    if fmt not in FORMATS:
        raise UsageError(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    tolerance = args.get("tolerance", 1e-4)
    if not isinstance(tolerance, (int, float)) or tolerance <= 0:
        raise UsageError(f"tolerance must be a positive number, got {tolerance!r}")
    torch.set_num_threads(1)
    out = args.get("out")
    path, error = export(str(args["checkpoint"]), fmt, None if out is None else str(out), float(tolerance))
    print(f"wrote {path} ({fmt}); max |torch - {fmt}| = {error:.2e} on 256 random observations")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    from sacnav.cliargs import run_cli

    return run_cli(_main, argv, USAGE)


if __name__ == "__main__":
    raise SystemExit(main())
