"""Action selection by the learned critic: the policy proposes, its twin Q critics choose.

The deterministic policy sends ``tanh(mean)``. Training ran the stochastic policy, and the
critics it learned alongside score any action: ``min_e Q_e(s, a)``, the pessimistic soft return
that the actor's loss maximises. :class:`CriticSelection` draws ``candidates`` actions from the
actor's Gaussian, ``tanh(mean + std * z)``, scores them and the mean action with the critics, and
sends the best: a one-step lookahead of the critic over the policy's own proposals (as in
sample-based Q maximisation, e.g. QT-Opt's cross-entropy method or EMaQ), so no action leaves the
support the critic was trained on. Where the critic ranks the mean highest the command is the
plain policy's; the steps where a drawn action won are counted (``critic_picks`` in the
evaluation's CSV).

The draws come from a generator seeded by the episode's start (pose and goal) and ``seed``, so a
test-set episode draws the same candidates in any order and in any worker.

The critics are read from a training checkpoint (a run's ``checkpoints/best.pt`` or a study's
``weights.pt``): the actor of the evaluated file (``.pt`` or ``.npz``) proposes, and the critics
must be those trained with it, which :func:`load_critic` cannot check beyond the sizes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from sacnav.agents.networks import EnsembleCritic
from sacnav.config import ConfigError
from sacnav.policy import Policy, can_sample
from sacnav.training.checkpoint import CheckpointError, load_checkpoint


@dataclass
class SelectionConfig:
    """Options of :class:`CriticSelection`. ``candidates`` 0 leaves the policy's mean action."""

    candidates: int = 0  # actions drawn from the actor's Gaussian and scored beside its mean; 0: off
    seed: int = 0  # the draws' generator seed, mixed with each episode's start pose and goal
    critic: str | None = None  # a .pt checkpoint holding the critics; None: the evaluated checkpoint

    @property
    def enabled(self) -> bool:
        return self.candidates > 0

    def validate(self) -> SelectionConfig:
        """Check every value; raise :class:`~sacnav.config.ConfigError` naming the first bad one."""
        for key in ("candidates", "seed"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ConfigError(f"selection.{key} must be an integer >= 0, got {value!r}")
        if self.critic is not None and Path(self.critic).suffix != ".pt":
            raise ConfigError(f"selection.critic must be a training checkpoint (.pt) holding the critics, got "
                              f"{self.critic!r}")
        return self


def load_critic(path: str | Path) -> EnsembleCritic:
    """The twin critics of a sacnav training checkpoint (``.pt``), in evaluation mode;
    :class:`CheckpointError` if the file is not one or holds no critics."""
    path = Path(path)
    if path.suffix != ".pt":
        raise CheckpointError(f"{path}: the critics are in training checkpoints (.pt: checkpoints/best.pt or a "
                              f"study's weights.pt); an exported {path.suffix or 'file'} holds the actor only")
    state = load_checkpoint(path)
    try:
        meta, model = state["meta"], state["agent"]["model"]
        obs_dim, act_dim, hidden = int(meta["obs_dim"]), int(meta["act_dim"]), list(meta["hidden"])
    except (KeyError, TypeError) as err:
        raise CheckpointError(f"checkpoint {path} holds no networks and meta (missing {err})") from err
    weights = {k[len("critic."):]: v for k, v in model.items() if k.startswith("critic.")}
    if not weights:
        raise CheckpointError(f"checkpoint {path} holds no critics (no critic.* weights)")
    critic = EnsembleCritic(obs_dim, act_dim, hidden, ensemble=int(weights["layers.0.weight"].shape[0]))
    try:
        critic.load_state_dict({k: v.to(torch.float32) for k, v in weights.items()})
    except RuntimeError as err:
        raise CheckpointError(f"checkpoint {path}: critic weights do not fit meta {meta}: {err}") from err
    return critic.eval().requires_grad_(False)


def require_gaussian(policy: Policy, key: str) -> None:
    """:class:`ConfigError` naming ``key`` where ``policy`` has no Gaussian to draw from: an
    ensemble of actors, or the ONNX export, computes the mean action only."""
    if not can_sample(policy):
        raise ConfigError(f"{key} draws from the actor's Gaussian, which {policy.path} does not hold (an ensemble "
                          "of actors, or the ONNX export, has none): pass one .npz or .pt file")


class CriticSelection:
    """Picks, each step, the best of the policy's mean action and ``candidates`` draws from its
    Gaussian by ``min_e Q_e(s, a)`` (see the module docstring)."""

    def __init__(self, config: SelectionConfig, policy: Policy, critic: EnsembleCritic):
        self.config = config.validate()
        if not config.enabled:
            raise ConfigError("selection.candidates must be > 0 for a critic selection")
        require_gaussian(policy, f"selection.candidates={config.candidates}")
        if critic.in_features != policy.obs_dim + policy.act_dim:
            raise CheckpointError(f"the critics take {critic.in_features} inputs, the policy's observation and action "
                                  f"have {policy.obs_dim} + {policy.act_dim}")
        self.policy, self.critic = policy, critic
        low, high = np.asarray(policy.action_low, np.float64), np.asarray(policy.action_high, np.float64)
        self._scale, self._bias = (high - low) / 2, (high + low) / 2
        self.picks = 0  # steps of this episode where a drawn action beat the mean
        self.reset(np.random.default_rng(config.seed))

    def reset(self, rng: np.random.Generator) -> None:
        """Start an episode, drawing from ``rng``."""
        self.rng, self.picks = rng, 0

    def scores(self, obs: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """``min_e Q_e(obs, a)`` for actions (K, act_dim) in [-1, 1]: (K,)."""
        o = torch.as_tensor(np.asarray(obs, np.float32)).expand(len(actions), -1)
        with torch.no_grad():
            return self.critic(o, torch.as_tensor(np.asarray(actions, np.float32))).min(0).values.numpy()

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """The chosen action in [-1, 1]^act_dim for one observation."""
        mean, std = self.policy.gaussian(obs)  # type: ignore[attr-defined]
        z = self.rng.standard_normal((self.config.candidates, len(mean)))
        actions = np.tanh(np.vstack([mean, mean + std * z]))  # row 0: the deterministic policy's
        best = int(np.argmax(self.scores(obs, actions)))  # the first maximum: the mean on a tie
        self.picks += best != 0
        return actions[best]

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """The chosen action in the env's units (wheel speeds, rad/s)."""
        return self.normalised(obs) * self._scale + self._bias
