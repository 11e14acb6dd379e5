"""A trained policy for deployment: the actor and the environment config it was trained with.

:class:`Policy` is what the evaluation CLI, the exporter and the robot runtime drive: it maps an
observation (or a batch) to the deterministic action ``tanh(mean)`` rescaled to the environment's
action bounds, i.e. wheel speeds in rad/s for the sacnav worlds, and carries the
:class:`~sacnav.config.EnvConfig` the policy was trained in, from which the observation is built.
Three implementations, picked by :func:`load_policy` from the file's suffix:

- ``.pt``: :class:`TorchPolicy`, from a training checkpoint (``checkpoints/best.pt``, ``last.pt``)
  or a study's ``weights.pt``;
- ``.npz``: :class:`~sacnav.robot.exported.NumpyPolicy`, the exporter's numpy file (no torch);
- ``.onnx``: :class:`~sacnav.robot.exported.OnnxPolicy`, run with onnxruntime.

So ``python -m sacnav.evaluate checkpoint=policy.npz`` evaluates the exact file the robot runs.

Several files joined by ``+`` (``a.npz+b.npz+c.npz``) load as one :class:`PolicyEnsemble`:
independently trained policies of one configuration (the same observation, lidar, robot and action
settings, so one observation builder feeds them all), acting as the coordinate-wise median of
their ``tanh(mean)`` in the normalised box, rescaled to the env's bounds. With three members one
policy that errs on a state is outvoted there by the two that agree, however far off it is; a
mean would move by a third of its error, and a member that steers the other way stalls it
(docs/training.md, "Three policies as one"). With two the median is the mean. It has no single
Gaussian, so the sampled recovery and the critic selection refuse it; ``sacnav.export`` writes it
as one file for the robot (:mod:`sacnav.robot.exported`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, is_dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
import torch

from sacnav.agents.networks import SquashedGaussianActor
from sacnav.config import EnvConfig, env_config_from_dict
from sacnav.robot.exported import median_action  # numpy only: the robot side shares it
from sacnav.training.checkpoint import CheckpointError, load_checkpoint


@runtime_checkable
class Policy(Protocol):
    """A deterministic policy with its action bounds and the config of the env it learned in."""

    obs_dim: int
    act_dim: int
    action_low: np.ndarray  # env units (rad/s for sacnav worlds)
    action_high: np.ndarray

    @property
    def path(self) -> Path | None:
        """The file it was loaded from."""
        ...

    @property
    def env_config(self) -> EnvConfig | None:
        """The sacnav env config of training, ``None`` for a Gymnasium env (see ``env_raw``)."""
        ...

    @property
    def env_raw(self) -> dict[str, Any]:
        """The env config as saved (for a Gymnasium env: its id and kwargs)."""
        ...

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """Action in [-1, 1]^act_dim for one observation (obs_dim,) or a batch (B, obs_dim)."""
        ...

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Action in env units for one observation or a batch."""
        ...


@dataclass
class TorchPolicy:
    """The torch actor of a training checkpoint (implements :class:`Policy`).

    Attributes:
        actor: the squashed Gaussian actor (evaluation mode, on the CPU).
        action_low, action_high: the env's action bounds (rad/s for sacnav worlds).
        env_config: the sacnav :class:`EnvConfig` of the training run, or ``None`` for a policy
            trained on a Gymnasium env (then ``env_raw`` holds that env's id and kwargs).
        obs_dim, act_dim: input and output sizes.
        path: the checkpoint it came from.
    """

    actor: SquashedGaussianActor
    action_low: np.ndarray
    action_high: np.ndarray
    env_config: EnvConfig | None
    env_raw: dict[str, Any]
    obs_dim: int
    act_dim: int
    path: Path

    def __post_init__(self) -> None:
        self.actor.eval().requires_grad_(False)
        self._scale = ((self.action_high - self.action_low) / 2).astype(np.float64)
        self._bias = ((self.action_high + self.action_low) / 2).astype(np.float64)

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic action in [-1, 1]^act_dim for a batch (B, obs_dim) or one observation."""
        obs = np.asarray(obs, dtype=np.float32)
        if obs.shape[-1] != self.obs_dim:
            raise ValueError(f"observation has {obs.shape[-1]} entries, the policy expects {self.obs_dim}")
        with torch.no_grad():
            return self.actor.deterministic(torch.from_numpy(obs)).numpy()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic action in the env's units (wheel speeds, rad/s) for ``obs``."""
        return self.normalised(obs) * self._scale + self._bias

    def gaussian(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The actor's pre-tanh Gaussian for one observation: mean and std, each (act_dim,)."""
        obs = np.asarray(obs, dtype=np.float32)
        if obs.shape != (self.obs_dim,):
            raise ValueError(f"observation has shape {obs.shape}, the policy expects ({self.obs_dim},)")
        with torch.no_grad():
            mean, log_std = self.actor.distribution(torch.from_numpy(obs)[None])
        return mean.numpy()[0].astype(np.float64), log_std.exp().numpy()[0].astype(np.float64)


SEPARATOR = "+"


def member_paths(spec: str | Path) -> list[Path]:
    """The member files named by ``spec`` (``"a.npz+b.npz"``); one path for a single policy."""
    parts = str(spec).split(SEPARATOR)
    if any(not p for p in parts):
        raise ValueError(f"policy {str(spec)!r} has an empty member: join the files with a single "
                         f"{SEPARATOR!r} (a.npz{SEPARATOR}b.npz)")
    return [Path(p) for p in parts]


def _config_differences(a: EnvConfig, b: EnvConfig) -> list[str]:
    """Where two training configs differ in what the deployed policy sees and drives (observation,
    lidar, robot, action, rates); the reward and the world may differ."""
    out = []
    for key in ("observation", "lidar", "robot", "action", "control_hz", "physics_hz"):
        x, y = getattr(a, key), getattr(b, key)
        if x == y:
            continue
        if is_dataclass(x) and is_dataclass(y):
            xd, yd = asdict(x), asdict(y)  # type: ignore[arg-type]
            out += [f"{key}.{k}: {xd[k]!r} vs {yd[k]!r}" for k in xd if xd[k] != yd[k]]
        else:
            out.append(f"{key}: {x!r} vs {y!r}")
    return out


class PolicyEnsemble:
    """The median deterministic action of ``members`` (implements :class:`~sacnav.policy.Policy`).

    Attributes:
        members: the policies, each with the same ``obs_dim``, ``act_dim``, action bounds and
            training env config (observation, lidar, robot, action, rates).
        obs_dim, act_dim: input and output sizes, the members'.
        action_low, action_high: the env's action bounds (rad/s), the members'.
    """

    def __init__(self, members: Sequence[Any]):
        members = list(members)
        if len(members) < 2:
            raise ValueError(f"an ensemble needs at least 2 members, got {len(members)}")
        first = members[0]
        for k, m in enumerate(members[1:], start=1):
            if (m.obs_dim, m.act_dim) != (first.obs_dim, first.act_dim):
                raise ValueError(f"member {k} ({m.path}) takes {m.obs_dim} inputs and gives {m.act_dim} actions, "
                                 f"member 0 ({first.path}) {first.obs_dim} and {first.act_dim}")
            if not (np.allclose(m.action_low, first.action_low) and np.allclose(m.action_high, first.action_high)):
                raise ValueError(f"member {k} ({m.path}) has action bounds [{m.action_low}, {m.action_high}], "
                                 f"member 0 [{first.action_low}, {first.action_high}]")
            if (m.env_config is None) != (first.env_config is None):
                raise ValueError(f"member {k} ({m.path}) and member 0 were trained on different kinds of env")
            if m.env_config is not None:
                diff = _config_differences(first.env_config, m.env_config)
                if diff:
                    raise ValueError(f"member {k} ({m.path}) was trained with another observation or robot than "
                                     f"member 0 ({first.path}): " + "; ".join(diff))
        self.members = members
        self.obs_dim, self.act_dim = first.obs_dim, first.act_dim
        self.action_low = np.asarray(first.action_low, np.float64)
        self.action_high = np.asarray(first.action_high, np.float64)
        self._scale = (self.action_high - self.action_low) / 2
        self._bias = (self.action_high + self.action_low) / 2

    @property
    def path(self) -> Path | None:
        """The members' files joined by ``+`` (the form :func:`~sacnav.policy.load_policy` reads)."""
        paths = [m.path for m in self.members]
        return None if any(p is None for p in paths) else Path(SEPARATOR.join(str(p) for p in paths))

    @property
    def env_config(self) -> EnvConfig | None:
        """The first member's training config (the members' agree where the observation is concerned)."""
        return self.members[0].env_config

    @property
    def env_raw(self) -> dict[str, Any]:
        return self.members[0].env_raw

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """The members' coordinate-wise median ``tanh(mean)`` in [-1, 1]^act_dim, for one
        observation or a batch."""
        return median_action(self.members, obs)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """The median action in env units (wheel speeds, rad/s) for one observation or a batch."""
        return self.normalised(obs) * self._scale + self._bias


POLICY_SUFFIXES = (".pt", ".npz", ".onnx")


def can_sample(policy: Policy) -> bool:
    """Whether :func:`sample_action` can draw from ``policy``: torch checkpoints and ``.npz``
    files carry the actor's log-std; the ONNX export computes the mean only."""
    return callable(getattr(policy, "gaussian", None))


def sample_action(policy: Policy, obs: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """An action drawn as in training, ``tanh(mean + std * z)`` with ``z ~ N(0, 1)``, in the env's
    units (wheel speeds, rad/s) for one observation."""
    if not can_sample(policy):
        raise CheckpointError(f"{policy.path}: sampling actions needs the actor's std, which a .pt checkpoint "
                              "or an .npz file holds; the ONNX export has the mean only")
    mean, std = policy.gaussian(obs)  # type: ignore[attr-defined]
    a = np.tanh(mean + std * rng.standard_normal(mean.shape))
    low, high = np.asarray(policy.action_low, np.float64), np.asarray(policy.action_high, np.float64)
    return a * (high - low) / 2 + (high + low) / 2


def load_policy(path: str | Path) -> Policy:
    """A policy from a training checkpoint (``.pt``) or an exported file (``.npz``, ``.onnx``), or
    an ensemble of such files joined by ``+`` (:class:`PolicyEnsemble`);
    :class:`CheckpointError` if a file is missing, corrupt, of an unknown kind, or holds no actor,
    or if the members of an ensemble do not observe and drive alike."""
    try:
        paths = member_paths(path)
    except ValueError as err:
        raise CheckpointError(str(err)) from err
    if len(paths) > 1:
        try:
            return PolicyEnsemble([_load_one(p) for p in paths])
        except ValueError as err:
            raise CheckpointError(f"ensemble {path}: {err}") from err
    return _load_one(paths[0])


def _load_one(path: Path) -> Policy:
    if path.suffix in (".npz", ".onnx"):
        from sacnav.robot.exported import ExportError, load_exported

        try:
            return load_exported(path)
        except ExportError as err:
            raise CheckpointError(str(err)) from err
    if path.suffix != ".pt":
        raise CheckpointError(f"unknown policy file type {path.suffix!r} ({path}); expected one of "
                              f"{', '.join(POLICY_SUFFIXES)}")
    return load_torch_policy(path)


def load_torch_policy(path: str | Path) -> TorchPolicy:
    """The deployed actor of a sacnav training checkpoint (the weight average of a run trained with
    ``agent.actor_average``, else the actor); :class:`CheckpointError` if the file is missing,
    corrupt, or holds no actor."""
    path = Path(path)
    state = load_checkpoint(path)
    try:
        meta = state["meta"]
        model = state["agent"]["model"]
        config = state["config"]
        obs_dim, act_dim, hidden = int(meta["obs_dim"]), int(meta["act_dim"]), list(meta["hidden"])
    except (KeyError, TypeError) as err:
        raise CheckpointError(f"checkpoint {path} holds no actor and config (missing {err})") from err
    actor = SquashedGaussianActor(obs_dim, act_dim, hidden)
    # A run with agent.actor_average deploys the weight average, not the online actor.
    prefix = "actor_average." if any(k.startswith("actor_average.") for k in model) else "actor."
    actor_state = {k[len(prefix):]: v for k, v in model.items() if k.startswith(prefix)}
    try:
        actor.load_state_dict(actor_state)
    except RuntimeError as err:
        raise CheckpointError(f"checkpoint {path}: actor weights do not fit meta {meta}: {err}") from err
    scale, bias = model["action_scale"].numpy(), model["action_bias"].numpy()
    env_raw = dict(config["env"])
    kind = env_raw.pop("kind", "sacnav")
    env_config = env_config_from_dict(env_raw) if kind == "sacnav" else None
    return TorchPolicy(actor, (bias - scale).astype(np.float32), (bias + scale).astype(np.float32), env_config,
                       env_raw, obs_dim, act_dim, path)
