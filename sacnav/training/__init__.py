"""Training runs: the :class:`Workspace` that owns the loop (:mod:`.workspace`), the run's typed
configuration (:mod:`.config`), its logs (:mod:`.logger`: CSV and TensorBoard), atomic
checkpoints and exact resume (:mod:`.checkpoint`), and the reading of finished runs for
notebooks (:mod:`.analysis`). The command line is ``python -m sacnav.train``; see
``docs/training.md``."""

from sacnav.training.config import (
           GymEnvConfig,
           HeldOutEvalConfig,
           LoggingConfig,
           RunConfig,
           TrainConfig,
           run_config_from_hydra,
)
from sacnav.training.workspace import Workspace, make_env

__all__ = [
           "GymEnvConfig",
           "HeldOutEvalConfig",
           "LoggingConfig",
           "RunConfig",
           "TrainConfig",
           "Workspace",
           "make_env",
           "run_config_from_hydra",
]
