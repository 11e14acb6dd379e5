"""Registers the typed config schemas with Hydra's ConfigStore.

``conf/env/*.yaml`` start from the ``env/schema`` node, the :class:`~sacnav.config.EnvConfig`
dataclass, so Hydra rejects unknown keys and wrong types on the command line, and every default
lives in one place: the dataclasses.
"""

from hydra.core.config_store import ConfigStore

from sacnav.config import EnvConfig


def register_configs() -> None:
    ConfigStore.instance().store(group="env", name="schema", node=EnvConfig)
