"""Evaluate controllers on a fixed, seeded test set: ``python -m sacnav.evaluate``.

    python -m sacnav.evaluate controller=dwa_astar env=restaurant episodes=500 out=DIR
    python -m sacnav.evaluate controller=[sac,sac_astar,dwa_astar,pure_pursuit_astar] \\
        checkpoint=outputs/train/.../checkpoints/best.pt env=two_rooms scenario=long_range
    python -m sacnav.evaluate controller=all checkpoint=PATH env=restaurant

The options are :class:`~sacnav.navigation.evaluation.EvaluateConfig` (``conf/evaluate.yaml``);
what is written to ``out`` is described in :mod:`sacnav.navigation.evaluation`, which does the work.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sacnav.config import from_dict, plain_dict
from sacnav.navigation.evaluation import EvaluateConfig, evaluate


def config_from_hydra(cfg) -> tuple[EvaluateConfig, dict[str, Any]]:
    raw = plain_dict(cfg)
    raw.pop("hydra", None)
    env_raw = raw.pop("env", {})
    return from_dict(EvaluateConfig, raw), env_raw


def _main(cfg) -> None:
    config, env_raw = config_from_hydra(cfg)
    evaluate(config, env_raw)
    print(f"results in {config.out}")


@dataclass
class EvaluateSchema(EvaluateConfig):
    """The Hydra schema of ``conf/evaluate.yaml``: the options plus the world's ``env`` group."""

    env: Any = None


def main() -> None:
    from sacnav.errors import run_hydra_app

    run_hydra_app("sacnav.evaluate", "evaluate", _main)


if __name__ == "__main__":
    main()
