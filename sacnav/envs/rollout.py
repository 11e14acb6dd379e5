"""The one episode loop: reset, act, step until the episode ends, and how it ended.

Every consumer that drives whole episodes goes through :func:`rollout`: the training run's
held-out evaluation (:class:`~sacnav.training.workspace.Workspace`), the navigation benchmark
(:func:`sacnav.navigation.evaluation.run_episode`, and through it the demo) and the recordings the
robot runtime replays (:func:`sacnav.robot.record.record_episode`). They differ only in what acts
and what they keep per step, so the outcome of an episode is decided once, here
(:func:`outcome_of`), from the env's last ``info``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

OUTCOMES = ("success", "collision_static", "collision_pedestrian", "timeout")


def outcome_of(info: dict, terminated: bool, truncated: bool) -> str:
    """The outcome of a sacnav episode whose last step returned ``info``, ``terminated``, ``truncated``.

    ``success`` where the goal was reached; ``collision_static`` / ``collision_pedestrian`` where
    a contact ended the episode (where contact ends episodes the env never reports a success on
    the same step; where it does not, a goal reached while touching is still reached); else
    ``timeout``: the step limit (truncation), or an episode stopped before it ended."""
    if info.get("is_success", False):
        return "success"
    if info.get("collision", False) and terminated:
        return "collision_pedestrian" if info.get("collision_with") == "pedestrian" else "collision_static"
    if truncated or not terminated:
        return "timeout"
    raise ValueError(f"an episode terminated without success or collision: info={info}")


def touched(info: dict) -> bool:
    """Whether the episode ending with ``info`` had contact: its last step where contact ends
    episodes, any step (``contact_steps``) where it is only penalised."""
    return bool(info.get("collision", False)) or info.get("contact_steps", 0) > 0


@dataclass
class Rollout:
    """One episode as :func:`rollout` ran it."""

    steps: int
    total_reward: float  # undiscounted sum of the env's rewards
    terminated: bool
    truncated: bool
    info: dict[str, Any] = field(default_factory=dict)  # the last step's (the reset's if no step ran)

    @property
    def ended(self) -> bool:
        """Whether the env ended the episode (``False``: stopped at ``max_steps``)."""
        return self.terminated or self.truncated

    @property
    def outcome(self) -> str:
        """One of :data:`OUTCOMES` (sacnav envs only: read from their ``info``)."""
        return outcome_of(self.info, self.terminated, self.truncated)

    @property
    def touched(self) -> bool:
        return touched(self.info)


Act = Callable[[Any, dict], Any]
OnStep = Callable[[Any, dict, Any, float], None]


def rollout(env: Any, act: Act, seed: int | None = None, options: dict | None = None,
            max_steps: int | None = None, on_step: OnStep | None = None) -> Rollout:
    """Run one episode of ``env`` from ``reset(seed=seed, options=options)``.

    ``act(obs, info)`` gives the env action for the latest observation and info (the reset's
    first). ``on_step(obs, info, action, reward)`` is called after the reset (with ``action``
    ``None`` and ``reward`` 0) and after every step (with the action taken). The episode runs
    until the env terminates or truncates it, or for at most ``max_steps`` steps."""
    obs, info = env.reset(seed=seed, options=options or None)
    if on_step is not None:
        on_step(obs, info, None, 0.0)
    total, steps = 0.0, 0
    terminated = truncated = False
    while not (terminated or truncated) and (max_steps is None or steps < max_steps):
        action = act(obs, info)
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        steps += 1
        if on_step is not None:
            on_step(obs, info, action, float(reward))
    return Rollout(steps, total, bool(terminated), bool(truncated), info)


__all__ = ["OUTCOMES", "Rollout", "outcome_of", "rollout", "touched"]
