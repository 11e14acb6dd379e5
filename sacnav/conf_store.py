"""Registers every typed config schema with Hydra's ConfigStore: the one config layer.

Each Hydra config under ``conf/`` starts from one of these nodes (``defaults: [schema]`` in a
group, ``train_schema`` / ``evaluate_schema`` / ``demo_schema`` for the apps), the dataclasses of
:mod:`sacnav.config`, :mod:`sacnav.agents.sac`, :mod:`sacnav.training.config`, :mod:`sacnav.evaluate`
and :mod:`sacnav.demo`. So every default lives in its dataclass, the YAML files hold only what
differs, and Hydra rejects unknown keys and wrong types (``total_steps=abc``) before a run starts;
the dataclasses' ``validate()`` then checks ranges and choices.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore

from sacnav.agents.sac import SACConfig
from sacnav.config import ActionConfig, EnvConfig, ObservationConfig, RewardConfig
from sacnav.training.config import GymEnvConfig, TrainConfig

CONF = Path(__file__).resolve().parents[1] / "conf"


@dataclass
class TrainSchema(TrainConfig):
    """``conf/config.yaml``: the run's options plus the ``env`` and ``agent`` groups."""

    # OmegaConf has no union types: true, false or "auto", checked by TrainConfig.validate.
    resume: Any = False
    env: Any = None
    agent: Any = None


def register_configs() -> None:
    from sacnav.demo import DemoConfig
    from sacnav.evaluate import EvaluateSchema

    cs = ConfigStore.instance()
    cs.store(name="train_schema", node=TrainSchema)
    cs.store(name="evaluate_schema", node=EvaluateSchema)
    cs.store(name="demo_schema", node=DemoConfig)
    cs.store(group="env", name="schema", node=EnvConfig)
    cs.store(group="env", name="gym_schema", node=GymEnvConfig)
    cs.store(group="agent", name="schema", node=SACConfig)
    cs.store(group="observation", name="schema", node=ObservationConfig)
    cs.store(group="action", name="schema", node=ActionConfig)
    cs.store(group="reward", name="schema", node=RewardConfig)
