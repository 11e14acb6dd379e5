"""sacnav: Soft Actor-Critic navigation for a skid-steer wheeled robot.

Importing the package registers the Gymnasium environments ``sacnav/Empty-v0``,
``sacnav/TwoRooms-v0`` and ``sacnav/Restaurant-v0``.
"""

from sacnav.config import EnvConfig, env_config_from_dict
from sacnav.envs import SkidSteerNavEnv, register_envs

__version__ = "0.1.0"
__all__ = ["EnvConfig", "SkidSteerNavEnv", "__version__", "env_config_from_dict", "register_envs"]

register_envs()
