"""A uniform replay buffer in one preallocated tensor that keeps termination and truncation apart.

A transition that ended because the time limit ran out (*truncated*) still has a future: its
target bootstraps from ``Q(s', a')``. Only a real end of the task (*terminated*: goal reached,
collision) cuts the bootstrap. ``next_obs`` is always the observation the step returned, never the
first observation of the next episode.

All fields of a transition sit in one row of a single ``(capacity, width)`` tensor, so a batch is
one gather; the :class:`Batch` fields are views into it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import SupportsFloat

import numpy as np
import numpy.typing as npt
import torch


@dataclass
class Batch:
    obs: torch.Tensor  # (B, obs_dim)
    action: torch.Tensor  # (B, act_dim), in the policy's [-1, 1] units
    reward: torch.Tensor  # (B,)
    next_obs: torch.Tensor  # (B, obs_dim)
    terminated: torch.Tensor  # (B,) 1.0 where the episode really ended: no bootstrap
    truncated: torch.Tensor  # (B,) 1.0 where the time limit cut it: bootstrap as usual


class ReplayBuffer:
    """Ring buffer of ``capacity`` transitions with uniform sampling from its own generator."""

    def __init__(self, capacity: int, obs_dim: int, act_dim: int, seed: int = 0,
                 device: str | torch.device = "cpu"):
        if capacity < 1:
            raise ValueError(f"replay buffer capacity must be >= 1, got {capacity}")
        self.capacity, self.obs_dim, self.act_dim = capacity, obs_dim, act_dim
        # Row layout: obs | next_obs | action | reward | terminated | truncated
        o, a = obs_dim, act_dim
        self._slices: dict[str, slice | int] = {
            "obs": slice(0, o), "next_obs": slice(o, 2 * o), "action": slice(2 * o, 2 * o + a),
            "reward": 2 * o + a, "terminated": 2 * o + a + 1, "truncated": 2 * o + a + 2,
        }
        self.width = 2 * o + a + 3
        self.data = torch.zeros(capacity, self.width)
        self._row = np.zeros(self.width, np.float32)
        self.position = 0  # next slot to write
        self.size = 0
        self.generator = torch.Generator().manual_seed(seed)
        # Storage stays in host memory; batches move to the learner's device.
        self.device = torch.device(device)

    def __len__(self) -> int:
        return self.size

    def add(self, obs: npt.ArrayLike, action: npt.ArrayLike, reward: SupportsFloat, next_obs: npt.ArrayLike,
            terminated: bool, truncated: bool) -> None:
        """Store one transition (``reward`` as Gymnasium's ``step`` returns it)."""
        row, s = self._row, self._slices
        row[s["obs"]] = obs
        row[s["next_obs"]] = next_obs
        row[s["action"]] = action
        row[s["reward"]] = reward
        row[s["terminated"]] = terminated
        row[s["truncated"]] = truncated
        self.data[self.position] = torch.from_numpy(row)
        self.position = (self.position + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, batch_size: int) -> Batch:
        if self.size == 0:
            raise RuntimeError("cannot sample from an empty replay buffer")
        idx = torch.randint(0, self.size, (batch_size,), generator=self.generator)
        rows = self.data.index_select(0, idx)
        if self.device.type != "cpu":
            rows = rows.to(self.device, non_blocking=True)
        s = self._slices
        return Batch(rows[:, s["obs"]], rows[:, s["action"]], rows[:, s["reward"]], rows[:, s["next_obs"]],
                     rows[:, s["terminated"]], rows[:, s["truncated"]])

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        return {
            "capacity": self.capacity, "obs_dim": self.obs_dim, "act_dim": self.act_dim,
            "position": self.position, "size": self.size,
            "data": self.data[: self.size].clone(), "generator": self.generator.get_state(),
        }

    def load_state_dict(self, state: dict) -> None:
        mine = (self.capacity, self.obs_dim, self.act_dim)
        theirs = (state["capacity"], state["obs_dim"], state["act_dim"])
        if mine != theirs:
            raise ValueError(f"replay buffer in the checkpoint (capacity, obs_dim, act_dim) = {theirs} does not "
                             f"match this run's {mine}")
        self.data[: state["size"]] = state["data"]
        self.position, self.size = state["position"], state["size"]
        self.generator.set_state(state["generator"])
