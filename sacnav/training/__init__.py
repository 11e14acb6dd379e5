"""Training runs: the :class:`Workspace` that owns the loop (:mod:`.workspace`), the run's typed
configuration (:mod:`.config`), its logs (:mod:`.logger`: CSV and TensorBoard), atomic
checkpoints and exact resume (:mod:`.checkpoint`), the safety filter in the loop
(:mod:`.shielded_env`), and the reading of finished runs for
notebooks (:mod:`.analysis`). The command line is ``python -m sacnav.train``; see
``docs/training.md``."""

from sacnav.training.config import (
           GymEnvConfig,
           HeldOutEvalConfig,
           LoggingConfig,
           RunConfig,
           TrainConfig,
           TrainingShieldConfig,
           run_config_from_hydra,
)
from sacnav.training.shielded_env import ShieldedEnv
from sacnav.training.workspace import Workspace, make_env

__all__ = [
           "GymEnvConfig",
           "HeldOutEvalConfig",
           "LoggingConfig",
           "RunConfig",
           "ShieldedEnv",
           "TrainConfig",
           "TrainingShieldConfig",
           "Workspace",
           "make_env",
           "run_config_from_hydra",
]
