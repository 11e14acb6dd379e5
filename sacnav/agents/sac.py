"""Soft Actor-Critic (Haarnoja et al. 2018, with automatic temperature), written to be read.

One gradient step computes three losses from the same parameters:

1. **Critic.** ``y = r + gamma (1 - terminated) (min_e Q'_e(s', a') - alpha log pi(a'|s'))`` with
   ``a' ~ pi(.|s')`` from the *current* policy and ``Q'`` the target critics; the loss is the sum
   over the two critics of the mean squared error to ``y``. Truncated transitions bootstrap like
   any other: only termination stops it.
2. **Actor.** ``mean(alpha log pi(a|s) - min_e Q_e(s, a))`` with ``a ~ pi(.|s)`` reparameterised;
   gradients flow through ``a`` into the policy but not into the critics' weights.
3. **Temperature.** ``-mean(log_alpha (log pi(a|s) + H_target))`` with ``H_target = -dim(A)`` by
   default (the form of SB3 and the SAC authors' code: a gradient on ``log alpha``).

then applies all three gradients in one backward pass and one fused Adam step, and finally
4. **Targets.** Polyak averaging ``theta' <- (1 - tau) theta' + tau theta``, tau = 0.005.
5. **Deployed actor** (``actor_average`` > 0, off by default): the same averaging of the actor's
   weights at that rate, kept beside the online actor. The online actor keeps acting and learning
   (training is unchanged, random number for random number); the average is what the
   deterministic policy, the held-out evaluations and every checkpoint's deployed weights use.

Update order: this is the *simultaneous* update of the SAC authors' softlearning code, where the
actor's loss sees the critics before this step's critic update. CleanRL and SB3 update the critics
first and build the actor's loss on the updated critics. The two differ by one critic step of lag in
the actor's target; we take the simultaneous form because one backward pass and one optimiser step
cost markedly less on the CPU than three (see docs/benchmarks.md). Each loss reaches only its own
parameters (the target is built without gradient, the actor's loss uses the critics' weights
detached, the temperature loss a detached log-probability), so summing them changes no gradient.

Actions live in [-1, 1]^dim(A); :meth:`SAC.act` rescales them to the environment's bounds. Losses
come back as tensors, without ``.item()``, so an update never waits on a host sync.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from sacnav.agents.networks import EnsembleCritic, SquashedGaussianActor
from sacnav.agents.replay import Batch


@dataclass
class SACConfig:
    """Hyperparameters; defaults are the thesis's (section 4.7) where it gives them."""

    hidden: list[int] = field(default_factory=lambda: [512, 256, 128])
    actor_lr: float = 1e-4
    critic_lr: float = 1e-4
    alpha_lr: float = 1e-4
    gamma: float = 0.995
    tau: float = 0.005
    # Rewards enter the TD target multiplied by this (the "reward scale" of the SAC paper). The
    # thesis rewards run to -10^3 per episode and +10^4 at the goal; at lr 1e-4 the critics take
    # a long time to grow outputs of that size, and a scale below 1 brings them into reach.
    reward_scale: float = 1.0
    batch_size: int = 128
    buffer_size: int = 50_000
    learning_starts: int = 1000  # env steps of uniform random actions before the first update
    train_freq: int = 1  # env steps between updates
    gradient_steps: int = 1  # gradient steps per update
    init_alpha: float = 1.0
    target_entropy: float | None = None  # None: -dim(A)
    autotune_alpha: bool = True
    n_critics: int = 2
    # Polyak rate of the deployed actor's weight average (0: deploy the online actor). The online
    # actor's deployed score swings from milestone to milestone (docs/training.md); 2e-4 averages
    # over about 5,000 updates, half a 10,000-step milestone interval.
    actor_average: float = 0.0

    def validate(self) -> SACConfig:
        from sacnav.config import ConfigError

        for key in ("actor_lr", "critic_lr", "alpha_lr", "tau", "init_alpha", "reward_scale"):
            if not getattr(self, key) > 0:
                raise ConfigError(f"agent.{key} must be > 0, got {getattr(self, key)!r}")
        if not 0.0 < self.gamma <= 1.0:
            raise ConfigError(f"agent.gamma must be in (0, 1], got {self.gamma!r}")
        if self.tau > 1.0:
            raise ConfigError(f"agent.tau must be in (0, 1], got {self.tau!r}")
        if not 0.0 <= self.actor_average <= 1.0:
            raise ConfigError(f"agent.actor_average must be in [0, 1] (0: off), got {self.actor_average!r}")
        for key in ("batch_size", "buffer_size", "train_freq", "gradient_steps", "n_critics"):
            if not (isinstance(getattr(self, key), int) and getattr(self, key) >= 1):
                raise ConfigError(f"agent.{key} must be a positive integer, got {getattr(self, key)!r}")
        if self.learning_starts < 0:
            raise ConfigError(f"agent.learning_starts must be >= 0, got {self.learning_starts!r}")
        if self.batch_size > self.buffer_size:
            raise ConfigError(f"agent.batch_size ({self.batch_size}) is larger than agent.buffer_size "
                              f"({self.buffer_size})")
        if not self.hidden or min(self.hidden) < 1:
            raise ConfigError(f"agent.hidden must be a list of positive layer sizes, got {self.hidden!r}")
        return self


class SAC(nn.Module):
    """Actor, twin critics and their targets, temperature, optimisers."""

    def __init__(self, obs_dim: int, act_dim: int, action_low: np.ndarray, action_high: np.ndarray,
                 config: SACConfig, device: str | torch.device = "cpu"):
        super().__init__()
        self.config = config.validate()
        self.obs_dim, self.act_dim = obs_dim, act_dim
        self.device = torch.device(device)
        self.actor = SquashedGaussianActor(obs_dim, act_dim, config.hidden)
        self.critic = EnsembleCritic(obs_dim, act_dim, config.hidden, config.n_critics)
        self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        # Outside the optimiser: moved only by :meth:`average_actor`.
        self.actor_average = copy.deepcopy(self.actor).requires_grad_(False) if config.actor_average > 0 else None
        self._averaged: tuple[list[torch.Tensor], list[torch.Tensor]] | None = None if self.actor_average is None \
            else (list(self.actor_average.parameters()), list(self.actor.parameters()))
        self.log_alpha = nn.Parameter(torch.tensor(float(np.log(config.init_alpha))))
        self.target_entropy = float(-act_dim if config.target_entropy is None else config.target_entropy)
        low = torch.as_tensor(np.asarray(action_low, np.float32))
        high = torch.as_tensor(np.asarray(action_high, np.float32))
        self.register_buffer("action_scale", (high - low) / 2)
        self.register_buffer("action_bias", (high + low) / 2)
        # Host copies for the per-step rescaling, so acting does no device round trip for them.
        self._scale_np = ((high - low) / 2).numpy()
        self._bias_np = ((high + low) / 2).numpy()
        self.to(self.device)
        # One fused Adam over three parameter groups with their own learning rates: one kernel per
        # group instead of a dozen small ops per tensor, which on the CPU is most of Adam's time.
        groups = [{"params": list(self.critic.parameters()), "lr": config.critic_lr, "name": "critic"},
                  {"params": list(self.actor.parameters()), "lr": config.actor_lr, "name": "actor"}]
        if config.autotune_alpha:
            groups.append({"params": [self.log_alpha], "lr": config.alpha_lr, "name": "alpha"})
        else:
            self.log_alpha.requires_grad_(False)
        self.optimizer = torch.optim.Adam(groups, fused=True)

    @property
    def alpha(self) -> torch.Tensor:
        return self.log_alpha.detach().exp()

    @property
    def deployed_actor(self) -> SquashedGaussianActor:
        """The weight average with ``actor_average`` > 0, else the online actor."""
        return self.actor if self.actor_average is None else self.actor_average

    # ------------------------------------------------------------------ acting
    @torch.no_grad()
    def act(self, obs: np.ndarray, deterministic: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(policy action in [-1, 1], the same rescaled to the env's bounds) for one observation:
        a sample of the online actor, or (``deterministic``) the deployed actor's mean."""
        o = torch.as_tensor(np.asarray(obs, np.float32), device=self.device).unsqueeze(0)
        a = self.deployed_actor.deterministic(o) if deterministic else self.actor(o)[0]
        a = a.squeeze(0).cpu().numpy()
        return a, self.to_env(a)

    def to_env(self, action: np.ndarray) -> np.ndarray:
        """Rescale a [-1, 1] action to the environment's bounds."""
        return action * self._scale_np + self._bias_np

    # ------------------------------------------------------------------ learning
    def critic_target_values(self, batch: Batch) -> torch.Tensor:
        """The soft TD target y (B,), without gradient."""
        with torch.no_grad():
            next_action, next_log_prob = self.actor(batch.next_obs)
            q_next = self.critic_target(batch.next_obs, next_action).min(0).values
            soft_value = q_next - self.alpha * next_log_prob
            reward = self.config.reward_scale * batch.reward
            return reward + self.config.gamma * (1.0 - batch.terminated) * soft_value

    def update(self, batch: Batch) -> dict[str, torch.Tensor]:
        """One simultaneous gradient step on critic, actor and temperature, then the Polyak update."""
        target = self.critic_target_values(batch)
        q = self.critic(batch.obs, batch.action)  # (E, B)
        critic_loss = F.mse_loss(q, target.expand_as(q), reduction="none").mean(1).sum()

        action, log_prob = self.actor(batch.obs)
        q_pi = self.critic(batch.obs, action, detach=True).min(0).values
        actor_loss = (self.alpha * log_prob - q_pi).mean()

        alpha_loss = -(self.log_alpha * (log_prob.detach() + self.target_entropy)).mean()

        self.optimizer.zero_grad(set_to_none=True)
        total = critic_loss + actor_loss + (alpha_loss if self.config.autotune_alpha else 0.0)
        total.backward()
        self.optimizer.step()
        self.polyak_update()
        self.average_actor()
        return {
            "critic_loss": critic_loss.detach(), "actor_loss": actor_loss.detach(),
            "alpha_loss": alpha_loss.detach(), "alpha": self.alpha, "entropy": -log_prob.detach().mean(),
            "q_mean": q.detach().mean(),
        }

    @torch.no_grad()
    def polyak_update(self) -> None:
        """theta' <- (1 - tau) theta' + tau theta over all critic parameters at once."""
        target: list[torch.Tensor] = list(self.critic_target.parameters())
        source: list[torch.Tensor] = list(self.critic.parameters())
        torch._foreach_lerp_(target, source, self.config.tau)

    @torch.no_grad()
    def average_actor(self) -> None:
        """theta_avg <- (1 - r) theta_avg + r theta over the actor's parameters (r = actor_average)."""
        if self._averaged is not None:
            torch._foreach_lerp_(*self._averaged, self.config.actor_average)

    # ------------------------------------------------------------------ checkpoints
    def training_state(self) -> dict:
        """Everything needed to continue training exactly: networks, targets, optimisers."""
        return {"model": self.state_dict(), "optimizer": self.optimizer.state_dict()}

    def load_training_state(self, state: dict) -> None:
        self.load_state_dict(state["model"])
        self.optimizer.load_state_dict(state["optimizer"])
