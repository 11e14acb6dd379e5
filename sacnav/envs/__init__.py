"""Gymnasium environments of sacnav.

:class:`SkidSteerNavEnv` is imported on first use, so that the observation code
(:mod:`sacnav.envs.observation`), which the robot runtime shares, loads without the physics.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

ENV_IDS = {
    "empty": "sacnav/Empty-v0",
    "two_rooms": "sacnav/TwoRooms-v0",
    "restaurant": "sacnav/Restaurant-v0",
}


def register_envs() -> None:
    """Register the sacnav worlds with Gymnasium (idempotent)."""
    for world, env_id in ENV_IDS.items():
        if env_id not in gym.registry:
            # Episode length is enforced by the env itself (task.max_episode_steps), so that it
            # follows the config; no TimeLimit wrapper is added.
            gym.register(id=env_id, entry_point="sacnav.envs.nav_env:SkidSteerNavEnv", kwargs={"world": world})


def __getattr__(name: str) -> Any:
    if name == "SkidSteerNavEnv":
        from sacnav.envs.nav_env import SkidSteerNavEnv

        return SkidSteerNavEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["ENV_IDS", "SkidSteerNavEnv", "register_envs"]
