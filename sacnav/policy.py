"""A trained policy for deployment: the actor and the environment config it was trained with.

:func:`load_policy` reads a training checkpoint (``checkpoints/best.pt`` or ``last.pt`` of a run)
and returns a :class:`Policy` that maps one observation to the deterministic action
``tanh(mean)`` rescaled to the environment's action bounds, i.e. wheel speeds in rad/s for the
sacnav worlds. The evaluation CLI, the exporter and the robot runtime all load policies this way,
so they use the same weights, bounds and observation settings.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sacnav.agents.networks import SquashedGaussianActor
from sacnav.checkpoint import CheckpointError, load_checkpoint
from sacnav.config import EnvConfig, env_config_from_dict


@dataclass
class Policy:
    """Deterministic actor with its action bounds and the config of the env it learned in.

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


def load_policy(path: str | Path) -> Policy:
    """Load the actor of a sacnav training checkpoint; :class:`CheckpointError` if the file is
    missing, corrupt, or holds no actor."""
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
    actor_state = {k[len("actor."):]: v for k, v in model.items() if k.startswith("actor.")}
    try:
        actor.load_state_dict(actor_state)
    except RuntimeError as err:
        raise CheckpointError(f"checkpoint {path}: actor weights do not fit meta {meta}: {err}") from err
    scale, bias = model["action_scale"].numpy(), model["action_bias"].numpy()
    env_raw = dict(config["env"])
    kind = env_raw.pop("kind", "sacnav")
    env_config = env_config_from_dict(env_raw) if kind == "sacnav" else None
    return Policy(actor, (bias - scale).astype(np.float32), (bias + scale).astype(np.float32), env_config,
                  env_raw, obs_dim, act_dim, path)
