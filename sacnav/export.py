"""Export a trained actor for the robot: ONNX, or numpy ``.npz`` for boards without torch.

    python -m sacnav.export checkpoint=outputs/train/<date>/<time>/checkpoints/best.pt format=onnx out=policy.onnx
    python -m sacnav.export checkpoint=.../best.pt format=npz out=policy.npz
    python -m sacnav.export checkpoint=policies/thesis_5hz_two_rooms.npz format=onnx out=policy.onnx
    python -m sacnav.export checkpoint=a/actor.npz+b/actor.npz+c/actor.npz format=npz out=ensemble.npz

The file holds the deterministic actor (``tanh(mean)`` rescaled to the action bounds, rad/s) and,
as JSON metadata, the action bounds and the env config of the run (see
:mod:`sacnav.robot.exported`). The ONNX graph is built directly from the actor's layers (Gemm,
Relu, Slice, Tanh, Mul, Add; opset 17, IR version 8, so onnxruntime 1.12 or newer loads it). After
writing, the file is loaded back (onnxruntime, or the numpy forward pass) and compared with torch
on random observations; the export fails if they differ by more than ``tolerance`` (rad/s).
Several policies joined by ``+`` (:class:`~sacnav.policy.PolicyEnsemble`) export as one
ensemble file, which acts as the median of its actors (:mod:`sacnav.robot.exported`).
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from sacnav import __version__
from sacnav.policy import Policy, PolicyEnsemble, TorchPolicy, load_policy, member_paths
from sacnav.robot.exported import (
    ONNX_METADATA_KEY,
    ExportedPolicy,
    ExportError,
    NumpyEnsemble,
    NumpyPolicy,
    PolicyMetadata,
    load_exported,
)

FORMATS = ("onnx", "npz")
OPSET = 17
IR_VERSION = 8

USAGE = """\
usage: python -m sacnav.export checkpoint=PATH format=onnx|npz [out=FILE] [tolerance=1e-4]

Writes the actor of a sacnav training checkpoint (checkpoints/best.pt or last.pt of a run) as ONNX
or as a numpy .npz, with the action bounds and env config as metadata, then checks the file
against torch. out defaults to the checkpoint's path with the format's suffix. Several policy files
joined by + (a.npz+b.npz+c.npz) export as one ensemble file (the median of their actions); out= is
then required."""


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


def file_digest(path: Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def policy_metadata(policy: Policy, checkpoint: Path, digest: str | None = None) -> PolicyMetadata:
    """The metadata an exported file carries for ``policy`` read from ``checkpoint`` (``digest``:
    that file's SHA-256 where the caller has it)."""
    digest = digest or file_digest(checkpoint)
    hidden = [w.shape[0] for w, _ in actor_layers(policy)[0]]
    source: dict[str, Any] = {"checkpoint": str(checkpoint), "sha256": digest, "sacnav_version": __version__}
    if isinstance(policy, NumpyPolicy) and policy.metadata.source:
        source["exported_from"] = policy.metadata.source  # keep the lineage back to the training run
    return PolicyMetadata(policy.obs_dim, policy.act_dim, hidden, np.asarray(policy.action_low).tolist(),
                          np.asarray(policy.action_high).tolist(), policy.env_config, dict(policy.env_raw), source)


def ensemble_members(policy: Policy) -> list[Policy] | None:
    """The members of an ensemble (loaded from files joined by ``+`` or from an ensemble file),
    ``None`` for one actor."""
    return list(policy.members) if isinstance(policy, (PolicyEnsemble, NumpyEnsemble)) else None


def ensemble_metadata(members: list[Policy], files: list[Path]) -> tuple[list[PolicyMetadata], PolicyMetadata]:
    """Each member's metadata (from its file ``files[k]``) and the ensemble's: the first member's
    sizes, bounds and env config, ``members`` = their number, each member's source kept."""
    # One ensemble file stands for all its members: read and hash it once.
    digests = {f: file_digest(f) for f in set(files)}
    parts = [replace(policy_metadata(m, f, digests[f]), members=1) for m, f in zip(members, files, strict=True)]
    hidden = {tuple(p.hidden) for p in parts}
    if len(hidden) > 1:
        raise ExportError(f"the ensemble's actors have different hidden sizes {sorted(hidden)}; one file holds "
                          f"actors of one shape")
    source = {"members": [p.source for p in parts], "sacnav_version": __version__}
    return parts, replace(parts[0], members=len(parts), source=source)


def export_npz(policy: Policy, out: str | Path, metadata: PolicyMetadata,
               members: list[PolicyMetadata] | None = None) -> Path:
    """One actor's ``.npz``, or an ensemble's (``members``: each member's metadata)."""
    actors = ensemble_members(policy)
    if actors is None:
        trunk, head = actor_layers(policy)
        return NumpyPolicy(trunk, head, metadata).save(out)
    assert members is not None and len(members) == len(actors)
    return NumpyEnsemble([NumpyPolicy(*actor_layers(a), m) for a, m in zip(actors, members, strict=True)],
                         metadata).save(out)


def _actor_graph(policy: Policy, prefix: str) -> tuple[list, list, str]:
    """Initialisers and nodes computing one actor's ``tanh(mean)`` from ``obs``, their names
    prefixed by ``prefix``, and the name of that output."""
    from onnx import helper, numpy_helper

    trunk, (head_w, head_b) = actor_layers(policy)
    inits, nodes = [], []
    x, p = "obs", prefix
    for i, (w, b) in enumerate(trunk):
        inits += [numpy_helper.from_array(w, f"{p}trunk.{i}.weight"), numpy_helper.from_array(b, f"{p}trunk.{i}.bias")]
        nodes += [helper.make_node("Gemm", [x, f"{p}trunk.{i}.weight", f"{p}trunk.{i}.bias"],
                                   [f"{p}trunk.{i}.linear"], transB=1),
                  helper.make_node("Relu", [f"{p}trunk.{i}.linear"], [f"{p}trunk.{i}.relu"])]
        x = f"{p}trunk.{i}.relu"
    inits += [numpy_helper.from_array(head_w, f"{p}head.weight"), numpy_helper.from_array(head_b, f"{p}head.bias"),
              numpy_helper.from_array(np.array([0], np.int64), f"{p}mean.start"),
              numpy_helper.from_array(np.array([policy.act_dim], np.int64), f"{p}mean.end"),
              numpy_helper.from_array(np.array([1], np.int64), f"{p}mean.axis")]
    nodes += [helper.make_node("Gemm", [x, f"{p}head.weight", f"{p}head.bias"], [f"{p}head.out"], transB=1),
              helper.make_node("Slice", [f"{p}head.out", f"{p}mean.start", f"{p}mean.end", f"{p}mean.axis"],
                               [f"{p}mean"]),
              helper.make_node("Tanh", [f"{p}mean"], [f"{p}action.normalised"])]
    return inits, nodes, f"{p}action.normalised"


def _median_graph(outputs: list[str]) -> tuple[list, list, str]:
    """Nodes taking the coordinate-wise median of the (batch, act_dim) ``outputs``: stacked on a
    new first axis, sorted along it (TopK), the middle one (odd count) or the mean of the middle
    two (even) kept."""
    from onnx import helper, numpy_helper

    k = len(outputs)
    lo, hi = (k - 1) // 2, k // 2 + 1
    inits = [numpy_helper.from_array(np.array([0], np.int64), "members.axis"),
             numpy_helper.from_array(np.array([k], np.int64), "members.k"),
             numpy_helper.from_array(np.array([lo], np.int64), "members.lo"),
             numpy_helper.from_array(np.array([hi], np.int64), "members.hi")]
    nodes = [helper.make_node("Unsqueeze", [o, "members.axis"], [f"{o}.stacked"]) for o in outputs]
    nodes += [helper.make_node("Concat", [f"{o}.stacked" for o in outputs], ["members.actions"], axis=0),
              helper.make_node("TopK", ["members.actions", "members.k"], ["members.sorted", "members.order"],
                               axis=0),
              helper.make_node("Slice", ["members.sorted", "members.lo", "members.hi", "members.axis"],
                               ["members.middle"]),
              helper.make_node("ReduceMean", ["members.middle"], ["action.normalised"], axes=[0], keepdims=0)]
    return inits, nodes, "action.normalised"


def export_onnx(policy: Policy, out: str | Path, metadata: PolicyMetadata) -> Path:
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    act_dim = policy.act_dim
    actors = ensemble_members(policy)
    if actors is None:
        inits, nodes, normalised = _actor_graph(policy, "")
    else:
        inits, nodes = [], []
        outputs: list[str] = []
        for k, actor in enumerate(actors):
            i, n, o = _actor_graph(actor, f"member{k}.")
            inits, nodes = inits + i, nodes + n
            outputs.append(o)
        i, n, normalised = _median_graph(outputs)
        inits, nodes = inits + i, nodes + n
    scale = ((policy.action_high - policy.action_low) / 2).astype(np.float32)
    bias = ((policy.action_high + policy.action_low) / 2).astype(np.float32)
    inits += [numpy_helper.from_array(scale, "action.scale"), numpy_helper.from_array(bias, "action.bias")]
    nodes += [helper.make_node("Mul", [normalised, "action.scale"], ["action.scaled"]),
              helper.make_node("Add", ["action.scaled", "action.bias"], ["action"])]
    graph = helper.make_graph(
        nodes, "sacnav_actor", [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["batch", policy.obs_dim])],
        [helper.make_tensor_value_info("action", TensorProto.FLOAT, ["batch", act_dim])], initializer=inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", OPSET)], producer_name="sacnav",
                              producer_version=__version__,
                              doc_string="sacnav SAC actor: deterministic action tanh(mean) in env units (rad/s)"
                              if actors is None else f"sacnav ensemble of {len(actors)} SAC actors: the median of "
                              "their tanh(mean) in env units (rad/s)")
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
    files = member_paths(checkpoint)
    policy = load_policy(checkpoint)
    if out is None and len(files) > 1:
        raise ExportError(f"an ensemble of {len(files)} files ({checkpoint}) needs out=FILE")
    out = Path(out) if out is not None else files[0].with_suffix(f".{fmt}")
    if out.suffix != f".{fmt}":
        raise ExportError(f"out={out} must end in .{fmt} for format={fmt} (the robot picks the reader by suffix)")
    actors = ensemble_members(policy)
    members = None
    if actors is None:
        metadata = policy_metadata(policy, files[0])
    else:
        # Members read from one ensemble file each come from that file.
        members, metadata = ensemble_metadata(actors, files if len(files) == len(actors) else files * len(actors))
    path = export_onnx(policy, out, metadata) if fmt == "onnx" else export_npz(policy, out, metadata, members)
    exported = load_exported(path)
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
