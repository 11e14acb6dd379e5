"""Several trained actors deployed as one policy: the median of their deterministic actions.

Each member is an independently trained policy of the same configuration (the same observation,
lidar, robot and action settings, so one :class:`~sacnav.envs.observation.ObservationBuilder`
feeds them all). The ensemble's action is the coordinate-wise median of the members'
``tanh(mean)`` in the normalised box [-1, 1]^act_dim, rescaled to the env's bounds (rad/s for the
sacnav worlds). With three members one policy that fails on a state is outvoted there by the two
that agree, however far off it is; a mean would move by a third of its error, and a member that
drives the other way stalls it (docs/training.md, "Three policies as one"). With two members the
median is the mean. It implements :class:`~sacnav.policy.Policy`, so every controller,
``sacnav.evaluate`` and the demo drive it as they drive one actor; it has no single Gaussian, so
the sampled recovery and the critic selection refuse it.

On the command line an ensemble is its members' files joined by ``+``::

    python -m sacnav.evaluate controller=sac_astar checkpoint=a/actor.npz+b/actor.npz+c/actor.npz

:func:`sacnav.policy.load_policy` reads that form; :func:`member_paths` splits it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, is_dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sacnav.config import EnvConfig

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


def median_action(members: Sequence[Any], obs: np.ndarray) -> np.ndarray:
    """The coordinate-wise median of the members' ``normalised(obs)``, in [-1, 1]^act_dim."""
    return np.median([np.asarray(m.normalised(obs), np.float64) for m in members], axis=0)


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
