"""The configuration of a training run: the options of ``python -m sacnav.train`` (:class:`TrainConfig`,
top-level keys of ``conf/config.yaml``), a Gymnasium env as an alternative to the sacnav worlds
(:class:`GymEnvConfig`), and :func:`run_config_from_hydra`, which turns Hydra's composed config into
the typed, validated :class:`RunConfig` the :class:`~sacnav.training.workspace.Workspace` takes."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import torch

from sacnav.agents.sac import SACConfig
from sacnav.config import ConfigError, EnvConfig, env_config_from_dict, from_dict, plain_dict
from sacnav.navigation.shield import ShieldConfig
from sacnav.training.curriculum import CurriculumConfig


@dataclass
class HeldOutEvalConfig:
    """The run's own evaluation (``eval.*``): the deterministic policy on fixed held-out seeds,
    written to eval.csv. The navigation benchmark's options are
    :class:`~sacnav.navigation.evaluation.EvaluateConfig`."""

    every: int = 5000  # env steps between evaluations (0: only at the end)
    episodes: int = 20  # held-out episodes, seeds seed .. seed + episodes - 1
    seed: int = 1_000_000
    # m, (min, max) distance of the held-out goals from the start (inf: anywhere); None: the
    # training env's task.goal_distance. Set it when training goals differ from the task that the
    # learning curve should measure (e.g. nav_goal_4m trains on 1-4 m, evaluates anywhere).
    goal_distance: list[float] | None = None
    # true: every evaluation also writes checkpoints/eval_<step>.pt, the networks alone (4.4 MB
    # at the thesis's sizes), so that a checkpoint can be chosen afterwards by another measure than this one
    # (e.g. sac_astar on validation episodes: the held-out policy-alone score does not rank
    # deployed policies, docs/training.md).
    keep_weights: bool = False


@dataclass
class TrainingShieldConfig(ShieldConfig):
    """The safety filter in the training loop (``shield.*``; :mod:`sacnav.training.shielded_env`):
    off unless ``enabled``; the other keys are the evaluation's ``shield.*``
    (:class:`~sacnav.navigation.shield.ShieldConfig`), so a policy can be trained behind the filter
    it is deployed behind. The held-out evaluation (eval.csv) measures the policy alone."""

    enabled: bool = False

    def validate(self) -> TrainingShieldConfig:
        if not isinstance(self.enabled, bool):
            raise ConfigError(f"shield.enabled must be true or false, got {self.enabled!r}")
        super().validate()
        return self


@dataclass
class LoggingConfig:
    tensorboard: bool = True
    progress: bool = True  # tqdm bar in the terminal
    log_every: int = 1000  # env steps between loss scalars


@dataclass
class GymEnvConfig:
    """Any Gymnasium env with a continuous (Box) action space."""

    id: str = "Pendulum-v1"
    kwargs: dict = field(default_factory=dict)
    # Filled by the observation, action and reward config groups, which shape the sacnav worlds
    # only; unused here.
    observation: Any = None
    action: Any = None
    reward: Any = None


@dataclass
class TrainConfig:
    seed: int = 0
    total_steps: int = 100_000
    device: str = "cpu"
    threads: int | None = 2  # torch intra-op threads; None leaves torch's default
    # true: continue from checkpoints/last.pt of the run directory (an error if there is none);
    # "auto": continue if it exists, else start afresh (dropping logs of an interrupted start),
    # the mode for preemptible jobs and studies that re-launch whatever is unfinished.
    resume: bool | str = False
    init_from: str | None = None  # load network weights from another run's checkpoint
    deterministic: bool = False  # torch.use_deterministic_algorithms
    # torch.set_float32_matmul_precision: "highest" (fp32), or "medium": fp32 tensors whose
    # matrix products take bfloat16 inputs with fp32 accumulation, several times faster on CPUs
    # with AMX or AVX512-BF16 (the CPU analogue of TF32).
    matmul_precision: str = "highest"
    checkpoint_every: int = 5000  # env steps; written at the next episode end
    eval: HeldOutEvalConfig = field(default_factory=HeldOutEvalConfig)
    logging: LoggingConfig = field(default_factory=LoggingConfig)
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)  # off unless stages are given
    shield: TrainingShieldConfig = field(default_factory=TrainingShieldConfig)  # off unless enabled

    def validate(self) -> TrainConfig:
        if self.total_steps < 1:
            raise ConfigError(f"total_steps must be >= 1, got {self.total_steps!r}")
        if self.checkpoint_every < 1:
            raise ConfigError(f"checkpoint_every must be >= 1, got {self.checkpoint_every!r}")
        if self.eval.every < 0 or self.eval.episodes < 0:
            raise ConfigError(f"eval.every and eval.episodes must be >= 0, got {self.eval.every}, {self.eval.episodes}")
        gd = self.eval.goal_distance
        if gd is not None and not (len(gd) == 2 and 0 <= gd[0] <= gd[1]):
            raise ConfigError(f"eval.goal_distance must be [min, max] in m with 0 <= min <= max (or null: the "
                              f"training env's), got {gd!r}")
        if self.resume not in (True, False, "auto"):
            raise ConfigError(f"resume must be true, false or auto, got {self.resume!r}")
        if self.matmul_precision not in ("highest", "high", "medium"):
            raise ConfigError(f"unknown matmul_precision {self.matmul_precision!r}; valid choices: highest, high, "
                              f"medium")
        if self.threads is not None and self.threads < 1:
            raise ConfigError(f"threads must be >= 1 or null, got {self.threads!r}")
        if self.device != "cpu" and not self.device.startswith("cuda"):
            raise ConfigError(f"device must be 'cpu' or 'cuda[:N]', got {self.device!r}")
        if self.device.startswith("cuda") and not torch.cuda.is_available():
            raise ConfigError(f"device {self.device!r} asked for but CUDA is not available")
        self.shield.validate()
        return self


@dataclass
class RunConfig:
    train: TrainConfig
    env: EnvConfig | GymEnvConfig
    agent: SACConfig


TRAIN_KEYS = {f for f in TrainConfig.__dataclass_fields__}
ENV_GROUPS = ("observation", "action", "reward")


def run_config_from_hydra(cfg: Any) -> RunConfig:
    """Typed, validated configs from the composed Hydra config (see ``conf/config.yaml``)."""
    raw = plain_dict(cfg)
    raw.pop("hydra", None)
    train = from_dict(TrainConfig, {k: raw[k] for k in TRAIN_KEYS if k in raw}).validate()
    agent = from_dict(SACConfig, raw.get("agent", {}), "agent.").validate()
    env_raw = dict(raw.get("env", {}))
    if "id" in env_raw:
        env_raw = {k: v for k, v in env_raw.items() if k not in ENV_GROUPS}
        env: EnvConfig | GymEnvConfig = from_dict(GymEnvConfig, env_raw, "env.")
    else:
        env = env_config_from_dict(env_raw)
    train.curriculum.validate(env)
    if train.shield.enabled and not isinstance(env, EnvConfig):
        raise ConfigError("shield.enabled applies to the sacnav worlds only (the filter reads their lidar)")
    if train.eval.goal_distance is not None and not isinstance(env, EnvConfig):
        raise ConfigError("eval.goal_distance applies to the sacnav worlds only; leave it null for a Gymnasium env")
    unknown = set(raw) - TRAIN_KEYS - {"agent", "env"}
    if unknown:
        raise ConfigError(f"unknown top-level config keys {sorted(unknown)}")
    return RunConfig(train, env, agent)
