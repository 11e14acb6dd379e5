"""Train SAC: ``python -m sacnav.train +experiment=action_freq_5hz``.

Hydra app over ``conf/config.yaml``; any option can be overridden on the command line
(``env=restaurant agent.batch_size=256 seed=3``), swept with ``-m`` (``-m seed=0,1,2``), and a run
continued after a crash with ``hydra.run.dir=<run dir> resume=true``. See ``sacnav.training.workspace`` for
what the run directory holds.
"""

from __future__ import annotations

from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from sacnav.training import Workspace, run_config_from_hydra


def train(cfg: DictConfig) -> float:
    config = run_config_from_hydra(cfg)  # fails here, before any training, on a bad value
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    result = Workspace(config, run_dir).train()
    print(f"run directory: {run_dir}")
    if result:
        print("final evaluation: " + ", ".join(f"{k} {v:.3g}" for k, v in result.items()))
    # Hydra sweepers (e.g. Optuna) read the return value.
    return float(result.get("success_rate", result.get("return", 0.0))) if result else 0.0


def main() -> None:
    from sacnav.errors import run_hydra_app

    run_hydra_app("sacnav.train", "config", train)


if __name__ == "__main__":
    main()
