"""Registers the typed config schemas with Hydra's ConfigStore.

The YAML files under ``conf/`` start from these nodes (``defaults: [schema]``), the dataclasses
of :mod:`sacnav.config`, :mod:`sacnav.agents.sac` and :mod:`sacnav.workspace`, so Hydra rejects
unknown keys and wrong types on the command line and every default lives in one place.
"""

from hydra.core.config_store import ConfigStore

from sacnav.agents.sac import SACConfig
from sacnav.config import ActionConfig, EnvConfig, ObservationConfig, RewardConfig
from sacnav.workspace import GymEnvConfig


def register_configs() -> None:
    cs = ConfigStore.instance()
    cs.store(group="env", name="schema", node=EnvConfig)
    cs.store(group="env", name="gym_schema", node=GymEnvConfig)
    cs.store(group="agent", name="schema", node=SACConfig)
    cs.store(group="observation", name="schema", node=ObservationConfig)
    cs.store(group="action", name="schema", node=ActionConfig)
    cs.store(group="reward", name="schema", node=RewardConfig)
