"""Gymnasium environments of sacnav."""

import gymnasium as gym

from sacnav.envs.nav_env import SkidSteerNavEnv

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


__all__ = ["ENV_IDS", "SkidSteerNavEnv", "register_envs"]
