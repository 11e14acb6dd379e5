"""sacnav: Soft Actor-Critic navigation for a skid-steer wheeled robot.

Importing the package registers the Gymnasium environments ``sacnav/Empty-v0``,
``sacnav/TwoRooms-v0`` and ``sacnav/Restaurant-v0``. The environment class itself (and with it
the physics) is imported on first use, so that the robot runtime loads light.
"""

from __future__ import annotations

from typing import Any

from sacnav.config import EnvConfig, env_config_from_dict
from sacnav.envs import register_envs

__version__ = "0.1.0"
__all__ = ["EnvConfig", "SkidSteerNavEnv", "__version__", "env_config_from_dict", "register_envs"]

register_envs()


def __getattr__(name: str) -> Any:
    if name == "SkidSteerNavEnv":
        from sacnav.envs.nav_env import SkidSteerNavEnv

        return SkidSteerNavEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
