"""Exported policies: the actor without torch, with the env config it was trained in.

``python -m sacnav.export`` writes a policy as ONNX (run here with onnxruntime) or as a numpy
``.npz`` with the tiny forward pass below, for boards without torch or onnxruntime. Both carry
:class:`PolicyMetadata` as JSON (the ONNX model's ``sacnav`` metadata property, the npz's
``metadata`` entry): sizes, action bounds (rad/s) and the full sacnav
:class:`~sacnav.config.EnvConfig` (observation, lidar, robot, action mode, control rate), from
which the robot runtime rebuilds the exact observation builder and action mapping. Non-finite
floats in it (e.g. ``task.goal_distance = (1.0, inf)``) are written as the strings ``"inf"``,
``"-inf"``, ``"nan"``, so the JSON stays standard.

The network: ``x = relu(W_i x + b_i)`` for each trunk layer, ``mean = (W_h x + b_h)[:act_dim]``,
``action = tanh(mean) * (high - low) / 2 + (high + low) / 2``: the deterministic action of
:class:`sacnav.agents.networks.SquashedGaussianActor` in env units. Computed in float32.

An ensemble (:class:`~sacnav.policy.PolicyEnsemble`, ``metadata.members`` > 1) is one
file too: the npz holds each member's weights and metadata under ``member_<k>_``
(:class:`NumpyEnsemble`); the ONNX graph runs the members side by side and takes the median of
their ``tanh(mean)`` before the rescaling.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sacnav.config import EnvConfig, env_config_from_dict
from sacnav.errors import SacnavError

FORMAT = "sacnav-policy"
VERSION = 1
ONNX_METADATA_KEY = "sacnav"
_NON_FINITE = {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}
# The actor's log-std bounds, as sacnav.agents.networks (which needs torch) sets them; a test keeps
# the two equal.
LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0


class ExportError(SacnavError, ValueError):
    """An exported policy file is missing, malformed, or does not match its metadata."""


@dataclass
class PolicyMetadata:
    """What the robot needs besides the weights.

    ``env`` is ``None`` for a policy trained on a Gymnasium env (then ``env_raw`` has its id and
    kwargs); ``source`` records where it came from (checkpoint path, its SHA-256, sacnav version).
    """

    obs_dim: int
    act_dim: int
    hidden: list[int]
    action_low: list[float]  # env units (rad/s for sacnav worlds)
    action_high: list[float]
    env: EnvConfig | None
    env_raw: dict[str, Any] = field(default_factory=dict)
    source: dict[str, Any] = field(default_factory=dict)
    # 1: one actor; k >= 2: an ensemble of k actors of these sizes, acting as the coordinate-wise
    # median of their deterministic actions (sacnav.policy.PolicyEnsemble).
    members: int = 1

    def to_json(self) -> str:
        data = {"format": FORMAT, "version": VERSION, **{f.name: getattr(self, f.name)
                                                         for f in dataclasses.fields(self)}}
        data["env"] = dataclasses.asdict(self.env) if self.env is not None else None
        return json.dumps(_encode_non_finite(data), allow_nan=False, sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> PolicyMetadata:
        try:
            data = _decode_non_finite(json.loads(text))
        except json.JSONDecodeError as err:
            raise ExportError(f"policy metadata is not JSON: {err}") from err
        if data.get("format") != FORMAT or data.get("version") != VERSION:
            raise ExportError(f"not {FORMAT} version {VERSION} metadata (format {data.get('format')!r}, version "
                              f"{data.get('version')!r})")
        try:
            env = env_config_from_dict(data["env"]) if data["env"] is not None else None
            return cls(int(data["obs_dim"]), int(data["act_dim"]), [int(h) for h in data["hidden"]],
                       [float(v) for v in data["action_low"]], [float(v) for v in data["action_high"]], env,
                       dict(data.get("env_raw", {})), dict(data.get("source", {})), int(data.get("members", 1)))
        except KeyError as err:
            raise ExportError(f"policy metadata is missing {err}") from err


def _encode_non_finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, dict):
        return {k: _encode_non_finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_encode_non_finite(v) for v in value]
    return value


def _decode_non_finite(value: Any) -> Any:
    if isinstance(value, str) and value in _NON_FINITE:
        return _NON_FINITE[value]
    if isinstance(value, dict):
        return {k: _decode_non_finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_decode_non_finite(v) for v in value]
    return value


def median_action(members: Sequence[Any], obs: np.ndarray) -> np.ndarray:
    """The coordinate-wise median of the members' ``normalised(obs)``, in [-1, 1]^act_dim."""
    return np.median([np.asarray(m.normalised(obs), np.float64) for m in members], axis=0)


class ExportedPolicy:
    """Common part of the exported policies: metadata, bounds and input checks."""

    def __init__(self, metadata: PolicyMetadata, path: Path | None = None):
        self.metadata = metadata
        self.path = path
        self.obs_dim, self.act_dim = metadata.obs_dim, metadata.act_dim
        self.action_low = np.asarray(metadata.action_low, dtype=np.float64)
        self.action_high = np.asarray(metadata.action_high, dtype=np.float64)
        self._scale = (self.action_high - self.action_low) / 2
        self._bias = (self.action_high + self.action_low) / 2

    @property
    def env_config(self) -> EnvConfig | None:
        return self.metadata.env

    @property
    def env_raw(self) -> dict[str, Any]:
        return self.metadata.env_raw

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """Action in [-1, 1]^act_dim (the env-unit action with the bounds' rescaling undone)."""
        return (self(obs) - self._bias) / self._scale

    def _check(self, obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float32)
        if obs.shape[-1:] != (self.obs_dim,) or obs.ndim > 2:
            raise ValueError(f"observation must have shape ({self.obs_dim},) or (B, {self.obs_dim}), got {obs.shape}")
        return obs

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic action in env units (rad/s) for one observation or a batch."""
        raise NotImplementedError


class NumpyPolicy(ExportedPolicy):
    """The actor as numpy arrays (``.npz``); needs nothing but numpy."""

    def __init__(self, trunk: list[tuple[np.ndarray, np.ndarray]], head: tuple[np.ndarray, np.ndarray],
                 metadata: PolicyMetadata, path: Path | None = None):
        super().__init__(metadata, path)
        self.trunk = [(np.ascontiguousarray(w, np.float32), np.asarray(b, np.float32)) for w, b in trunk]
        self.head = (np.ascontiguousarray(head[0], np.float32), np.asarray(head[1], np.float32))
        sizes = [metadata.obs_dim, *metadata.hidden]
        shapes = [w.shape for w, _ in self.trunk]
        expected = [(b, a) for a, b in itertools.pairwise(sizes)]
        if shapes != expected or any(b.shape != (w.shape[0],) for w, b in self.trunk):
            raise ExportError(f"trunk weights {shapes} do not match metadata sizes {sizes} (expected {expected})")
        if self.head[0].shape != (2 * metadata.act_dim, sizes[-1]) or self.head[1].shape != (2 * metadata.act_dim,):
            raise ExportError(f"head weight {self.head[0].shape} does not match 2 x act_dim = {2 * metadata.act_dim} "
                              f"outputs from {sizes[-1]} inputs")

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """``tanh(mean)`` in [-1, 1]^act_dim."""
        x = self._check(obs)
        for w, b in self.trunk:
            x = np.maximum(x @ w.T + b, 0.0)
        w, b = self.head
        return np.tanh(x @ w[: self.act_dim].T + b[: self.act_dim])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.normalised(obs).astype(np.float64) * self._scale + self._bias

    def gaussian(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The actor's pre-tanh Gaussian for one observation: mean and std, each (act_dim,), with
        the log-std bounded as in training (:class:`~sacnav.agents.networks.SquashedGaussianActor`)."""
        x = self._check(obs)
        if x.shape != (self.obs_dim,):
            raise ValueError(f"observation has shape {x.shape}, the policy expects ({self.obs_dim},)")
        for w, b in self.trunk:
            x = np.maximum(x @ w.T + b, 0.0)
        out = (x @ self.head[0].T + self.head[1]).astype(np.float64)
        mean, raw = out[: self.act_dim], out[self.act_dim:]
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (np.tanh(raw) + 1.0)
        return mean, np.exp(log_std)

    def arrays(self, prefix: str = "") -> dict[str, np.ndarray]:
        """The weights as the npz file names them (``prefix`` for an ensemble's member)."""
        arrays = {}
        for i, (w, b) in enumerate(self.trunk):
            arrays[f"{prefix}trunk_{i}_weight"], arrays[f"{prefix}trunk_{i}_bias"] = w, b
        arrays[f"{prefix}head_weight"], arrays[f"{prefix}head_bias"] = self.head
        return arrays

    def save(self, path: str | Path) -> Path:
        return _save_npz(path, {"metadata": np.array(self.metadata.to_json()), **self.arrays()})

    @classmethod
    def load(cls, path: str | Path) -> NumpyPolicy:
        """One actor's ``.npz``; an ensemble's file is refused (:func:`load_exported` reads both)."""
        policy = load_npz(path)
        if not isinstance(policy, NumpyPolicy):
            raise ExportError(f"{path} holds an ensemble of {policy.metadata.members} actors; load it with "
                              f"load_exported or sacnav.policy.load_policy")
        return policy


class NumpyEnsemble(ExportedPolicy):
    """Several actors in one ``.npz`` (``metadata.members`` of them, each saved with its own
    metadata), acting as the coordinate-wise median of their deterministic actions, as
    :class:`~sacnav.policy.PolicyEnsemble` does; needs nothing but numpy."""

    def __init__(self, members: list[NumpyPolicy], metadata: PolicyMetadata, path: Path | None = None):
        super().__init__(metadata, path)
        if metadata.members < 2 or len(members) != metadata.members:
            raise ExportError(f"an ensemble file needs metadata.members >= 2 matching its {len(members)} actors, "
                              f"got members={metadata.members}")
        self.members = members

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """The members' coordinate-wise median ``tanh(mean)`` in [-1, 1]^act_dim."""
        return median_action(self.members, self._check(obs))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.normalised(obs) * self._scale + self._bias

    def save(self, path: str | Path) -> Path:
        arrays = {"metadata": np.array(self.metadata.to_json())}
        for k, m in enumerate(self.members):
            arrays[f"member_{k}_metadata"] = np.array(m.metadata.to_json())
            arrays |= m.arrays(f"member_{k}_")
        return _save_npz(path, arrays)


def _save_npz(path: str | Path, arrays: dict[str, np.ndarray]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("wb") as f:  # a file object: np.savez would append .npz to other suffixes
        # numpy's stub: mypy fears that **arrays could fill savez's allow_pickle: bool
        np.savez(f, **arrays)  # type: ignore[arg-type]
    return path


def load_npz(path: str | Path) -> NumpyPolicy | NumpyEnsemble:
    """An exporter's ``.npz``: one actor, or an ensemble of them (``metadata.members`` > 1)."""
    path = Path(path)
    if not path.is_file():
        raise ExportError(f"no exported policy at {path}")

    def actor(f: Any, metadata: PolicyMetadata, prefix: str) -> NumpyPolicy:
        trunk = [(f[f"{prefix}trunk_{i}_weight"], f[f"{prefix}trunk_{i}_bias"]) for i in range(len(metadata.hidden))]
        return NumpyPolicy(trunk, (f[f"{prefix}head_weight"], f[f"{prefix}head_bias"]), metadata, path)

    try:
        with np.load(path, allow_pickle=False) as f:
            metadata = PolicyMetadata.from_json(str(f["metadata"]))
            if metadata.members == 1:
                return actor(f, metadata, "")
            members = [actor(f, PolicyMetadata.from_json(str(f[f"member_{k}_metadata"])), f"member_{k}_")
                       for k in range(metadata.members)]
    except (KeyError, ValueError, OSError) as err:
        if isinstance(err, ExportError):
            raise
        raise ExportError(f"{path} is not a sacnav npz policy: {err}") from err
    return NumpyEnsemble(members, metadata, path)


class OnnxPolicy(ExportedPolicy):
    """An ONNX policy run with onnxruntime on the CPU; input ``obs`` (B, obs_dim), output
    ``action`` (B, act_dim) in env units."""

    def __init__(self, path: str | Path, providers: list[str] | None = None):
        path = Path(path)
        if not path.is_file():
            raise ExportError(f"no exported policy at {path}")
        import onnxruntime as ort

        options = ort.SessionOptions()
        options.intra_op_num_threads = 1  # one small MLP per control step
        self.session = ort.InferenceSession(str(path), options, providers=providers or ["CPUExecutionProvider"])
        props = self.session.get_modelmeta().custom_metadata_map
        if ONNX_METADATA_KEY not in props:
            raise ExportError(f"{path} has no '{ONNX_METADATA_KEY}' metadata; export it with python -m sacnav.export")
        super().__init__(PolicyMetadata.from_json(props[ONNX_METADATA_KEY]), path)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = self._check(obs)
        out = self.session.run(["action"], {"obs": np.atleast_2d(x)})[0].astype(np.float64)
        return out if x.ndim == 2 else out[0]


def load_exported(path: str | Path) -> ExportedPolicy:
    """An exported policy by file suffix: ``.npz`` (numpy; one actor or an ensemble) or ``.onnx``
    (onnxruntime)."""
    path = Path(path)
    if path.suffix == ".npz":
        return load_npz(path)
    if path.suffix == ".onnx":
        return OnnxPolicy(path)
    raise ExportError(f"unknown policy file type {path.suffix!r} ({path}); expected .npz or .onnx from "
                      f"python -m sacnav.export")
