"""Networks of SAC: a squashed Gaussian actor and a fused ensemble of Q critics.

The twin critics are one module whose layers hold both critics' weights stacked, ``(E, in, out)``,
and run as one batched matrix multiply per layer: one kernel launch where two separate MLPs need
two, and a single parameter list for the optimiser and the Polyak update.
"""

from __future__ import annotations

import itertools
import math

import torch
from torch import nn
from torch.nn import functional as F

LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0


def mlp(sizes: list[int]) -> nn.Sequential:
    """Linear layers with ReLU between them (none after the last)."""
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(itertools.pairwise(sizes)):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class EnsembleLinear(nn.Module):
    """``E`` independent linear layers applied to ``(E, B, in)`` inputs in one ``baddbmm``."""

    def __init__(self, ensemble: int, in_features: int, out_features: int):
        super().__init__()
        self.weight = nn.Parameter(torch.empty(ensemble, in_features, out_features))
        self.bias = nn.Parameter(torch.empty(ensemble, 1, out_features))
        # The same initialisation as nn.Linear, per member.
        bound = 1.0 / math.sqrt(in_features)
        nn.init.uniform_(self.weight, -bound, bound)
        nn.init.uniform_(self.bias, -bound, bound)

    def forward(self, x: torch.Tensor, detach: bool = False) -> torch.Tensor:
        w, b = (self.weight.detach(), self.bias.detach()) if detach else (self.weight, self.bias)
        return torch.baddbmm(b, x, w)


class EnsembleCritic(nn.Module):
    """``E`` Q networks ``Q_e(s, a)``; returns ``(E, B)``."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: list[int], ensemble: int = 2):
        super().__init__()
        sizes = [obs_dim + act_dim, *hidden, 1]
        self.ensemble = ensemble
        self.in_features = obs_dim + act_dim  # the observation and the action, concatenated
        self.layers = nn.ModuleList(EnsembleLinear(ensemble, a, b) for a, b in itertools.pairwise(sizes))

    def forward(self, obs: torch.Tensor, act: torch.Tensor, detach: bool = False) -> torch.Tensor:
        """With ``detach`` no gradient reaches the critic's weights (for the actor's loss)."""
        x = torch.cat([obs, act], dim=-1).expand(self.ensemble, -1, -1)
        for layer in self.layers[:-1]:
            x = F.relu(layer(x, detach))
        return self.layers[-1](x, detach).squeeze(-1)


class SquashedGaussianActor(nn.Module):
    """Gaussian policy squashed by tanh into [-1, 1]^act_dim.

    The log-std is bounded smoothly to [LOG_STD_MIN, LOG_STD_MAX] = [-5, 2] with a tanh (as in
    CleanRL and the original SAC code) rather than clamped, which keeps its gradient alive.
    """

    def __init__(self, obs_dim: int, act_dim: int, hidden: list[int]):
        super().__init__()
        self.trunk = nn.Sequential(mlp([obs_dim, *hidden]), nn.ReLU())
        self.head = nn.Linear(hidden[-1], 2 * act_dim)

    def distribution(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mean, log_std = self.head(self.trunk(obs)).chunk(2, dim=-1)
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (torch.tanh(log_std) + 1.0)
        return mean, log_std

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Reparameterised sample ``a = tanh(u)`` and its log-probability, shape (B,)."""
        mean, log_std = self.distribution(obs)
        u = mean + log_std.exp() * torch.randn_like(mean)
        return torch.tanh(u), squashed_log_prob(u, mean, log_std)

    def deterministic(self, obs: torch.Tensor) -> torch.Tensor:
        """The evaluation action ``tanh(mean)``."""
        return torch.tanh(self.distribution(obs)[0])


def squashed_log_prob(u: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor) -> torch.Tensor:
    """log pi(tanh(u)) for ``u ~ N(mean, exp(log_std)^2)``, summed over action dimensions.

    The change of variables subtracts ``log(1 - tanh(u)^2)``, computed as
    ``2 (log 2 - u - softplus(-2 u))``, which stays finite where ``tanh(u)`` rounds to +-1.
    """
    gaussian = -0.5 * ((u - mean) / log_std.exp()) ** 2 - log_std - 0.5 * math.log(2 * math.pi)
    correction = 2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))
    return (gaussian - correction).sum(-1)
