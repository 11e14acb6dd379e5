"""sacnav: Soft Actor-Critic navigation for a skid-steer wheeled robot.

Importing the package registers the Gymnasium environments ``sacnav/Empty-v0``,
``sacnav/TwoRooms-v0`` and ``sacnav/Restaurant-v0``. The environment class itself (and with it
the physics) is imported on first use, so that the robot runtime loads light.
"""

from __future__ import annotations

import importlib.abc
import sys
from typing import Any

from sacnav.config import EnvConfig, env_config_from_dict
from sacnav.envs import register_envs

__version__ = "0.1.0"
__all__ = ["EnvConfig", "SkidSteerNavEnv", "__version__", "env_config_from_dict", "register_envs"]

register_envs()

# Modules that moved when the package was grouped by concern (docs/architecture.md): importing an
# old name says where it went instead of failing without a hint.
MOVED_MODULES = {
    "sacnav.workspace": "sacnav.training (Workspace, TrainConfig, run_config_from_hydra)",
    "sacnav.logger": "sacnav.training.logger",
    "sacnav.checkpoint": "sacnav.training.checkpoint",
    "sacnav.analysis": "sacnav.training.analysis",
    "sacnav.metrics": "sacnav.navigation.metrics",
    "sacnav.render": "sacnav.envs.render",
}


class _MovedModuleFinder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> None:
        if fullname in MOVED_MODULES:
            raise ModuleNotFoundError(f"{fullname} has moved: import from {MOVED_MODULES[fullname]}", name=fullname)
        return None


if not any(isinstance(f, _MovedModuleFinder) for f in sys.meta_path):
    sys.meta_path.append(_MovedModuleFinder())


def __getattr__(name: str) -> Any:
    if name == "SkidSteerNavEnv":
        from sacnav.envs.nav_env import SkidSteerNavEnv

        return SkidSteerNavEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
