"""Staged training: easy episodes first, harder ones once the policy masters them.

As in arena-rosnav's staged training, the run moves to the next stage when the success rate over
the last ``window`` training episodes reaches ``promote_at``; it never goes back. A stage sets the
training env's largest goal distance (m) and, on ``two_rooms``, its obstacle count, through
:meth:`sacnav.envs.nav_env.SkidSteerNavEnv.set_task`. The held-out evaluation always measures the
run's own task (the ``env`` config), so eval.csv is comparable with runs trained without stages.
Stage changes are written to ``curriculum.csv`` (step, episode, stage, the window's success) and
TensorBoard (``curriculum/stage``); the stage and its window are part of the checkpoint.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Any

from sacnav.config import ConfigError, EnvConfig

CURRICULUM_COLUMNS = ("step", "episode", "stage", "window_success")


@dataclass
class CurriculumConfig:
    """The stages, one entry per stage in each list (an empty list leaves that option as the env
    config has it; both empty: no curriculum). The last stage should be the run's own task."""

    goal_distance_max: list[float] = field(default_factory=list)  # m, the goals' largest distance; inf: anywhere
    n_obstacles: list[int] = field(default_factory=list)  # two_rooms obstacles per stage
    promote_at: float = 0.8  # success rate over the window that moves to the next stage
    window: int = 50  # training episodes of the current stage the rate is taken over

    @property
    def enabled(self) -> bool:
        return bool(self.goal_distance_max or self.n_obstacles)

    @property
    def stages(self) -> int:
        return max(len(self.goal_distance_max), len(self.n_obstacles))

    def validate(self, env: Any) -> CurriculumConfig:
        """Check the stages against the run's env config (``env``: an EnvConfig, or another env's)."""
        if not self.enabled:
            return self
        if not isinstance(env, EnvConfig):
            raise ConfigError("curriculum applies to the sacnav worlds only; set curriculum.goal_distance_max and "
                              "curriculum.n_obstacles to [] for a Gymnasium env")
        lengths = {len(v) for v in (self.goal_distance_max, self.n_obstacles) if v}
        if len(lengths) > 1:
            raise ConfigError(f"curriculum.goal_distance_max ({len(self.goal_distance_max)} stages) and "
                              f"curriculum.n_obstacles ({len(self.n_obstacles)} stages) must have the same length")
        low = env.task.goal_distance[0]
        for i, d in enumerate(self.goal_distance_max):
            if not d > low:
                raise ConfigError(f"curriculum.goal_distance_max[{i}] must be > env.task.goal_distance[0] = {low} m, "
                                  f"got {d!r}")
        for i, n in enumerate(self.n_obstacles):
            if n < 0:
                raise ConfigError(f"curriculum.n_obstacles[{i}] must be >= 0, got {n!r}")
        if self.n_obstacles and env.world != "two_rooms":
            raise ConfigError(f"curriculum.n_obstacles needs world two_rooms (the only one with placed obstacles), "
                              f"got {env.world!r}")
        if not 0.0 < self.promote_at <= 1.0:
            raise ConfigError(f"curriculum.promote_at must be in (0, 1], got {self.promote_at!r}")
        if self.window < 1:
            raise ConfigError(f"curriculum.window must be >= 1, got {self.window!r}")
        return self


class Curriculum:
    """The current stage of a run and the successes it is judged on."""

    def __init__(self, config: CurriculumConfig, env: EnvConfig):
        self.config = config
        self.low = env.task.goal_distance[0]
        self.stage = 0
        self.window: deque[float] = deque(maxlen=config.window)

    @property
    def last(self) -> bool:
        return self.stage >= self.config.stages - 1

    def changes(self) -> dict[str, dict[str, Any]]:
        """The ``set_task`` arguments of the current stage."""
        c = self.config
        changes: dict[str, dict[str, Any]] = {}
        if c.goal_distance_max:
            high = c.goal_distance_max[self.stage]
            changes["task"] = {"goal_distance": (self.low, float(high))}
        if c.n_obstacles:
            changes["map"] = {"n_obstacles": int(c.n_obstacles[self.stage])}
        return changes

    def record(self, success: bool) -> float | None:
        """Count one finished training episode; the window's success rate when that moves the run
        to the next stage, else ``None``."""
        self.window.append(float(success))
        if self.last or len(self.window) < self.config.window:
            return None
        rate = sum(self.window) / len(self.window)
        if rate < self.config.promote_at:
            return None
        self.stage += 1
        self.window.clear()
        return rate

    def state_dict(self) -> dict[str, Any]:
        return {"stage": self.stage, "window": list(self.window)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.stage = int(state["stage"])
        self.window = deque((float(x) for x in state["window"]), maxlen=self.config.window)
