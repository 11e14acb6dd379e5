"""Demo job: one seeded episode of a navigator, written as a GIF with its plan drawn.

    python -m sacnav.demo                              # the shipped 5 Hz policy with A* via-points
    python -m sacnav.demo controller=dwa_astar         # a classic baseline, no policy needed
    python -m sacnav.demo policy=<run>/checkpoints/best.pt episode=3 scenario=standard
    python -m sacnav.demo env=restaurant policy=policies/<restaurant policy>.npz
    python -m sacnav.demo navigator.via_spacing=1.0  # via-points 1 m apart instead of the thesis's 4 m
    python -m sacnav.demo +deploy=hybrid_static      # the policy behind the filter, with the DWA recovery

The episode is episode ``episode`` of the evaluation's seeded test set (``sacnav.evaluate``'s
``seed`` and ``scenario``), driven through the evaluation's own rollout, so what the GIF shows is
what the benchmark measures. Frames show the map, the robot and its scan, the people, the A* path
ahead (green), the via-points still to come (rings) and the current one (filled). The GIF lands in
the Hydra run directory (``outputs/demo/<time>/demo.gif``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from sacnav.config import ConfigError, EnvConfig, from_dict, plain_dict
from sacnav.navigation.navigator import NavigatorConfig
from sacnav.navigation.recovery import RecoveryConfig
from sacnav.navigation.shield import ShieldConfig
from sacnav.planning.dwa import DWAConfig
from sacnav.sim.kinematics import command_to_wheels
from sacnav.sim.lidar import bin_center_angles


@dataclass
class DemoConfig:
    """Options of ``python -m sacnav.demo`` (``conf/demo.yaml``)."""

    controller: str = "sac_astar"  # sac | sac_astar | sac_astar_shield | dwa_astar | pure_pursuit_astar
    policy: str | None = "policies/thesis_5hz_two_rooms.npz"  # for sac and sac_astar: .pt, .npz or .onnx
    scenario: str = "long_range"  # standard | same_room | long_range
    seed: int = 2_000_000  # the evaluation's test set: episode k resets with the k-th seed from here
    episode: int = 5  # long_range episode 5: one the shipped policy reaches (docs: README, policies/README.md)
    max_steps: int | None = None  # cut the episode short (env.task.max_episode_steps)
    video: str = "demo.gif"
    # map, A* and via-points of the *_astar controllers (navigator.via_spacing=1.0: docs/training.md)
    navigator: NavigatorConfig = field(default_factory=NavigatorConfig)
    shield: ShieldConfig = field(default_factory=ShieldConfig)  # sac_astar_shield's safety filter
    recovery: RecoveryConfig = field(default_factory=RecoveryConfig)  # DWA when the policy is stuck
    dwa: DWAConfig = field(default_factory=DWAConfig)  # dwa_astar's, and the recovery's fallback
    env: Any = None  # the world's group


class GoalSeeker:
    """A potential-field controller on the policy's own observation (no learning).

    Steers towards the goal bearing, pushed away from lidar bins closer than ``influence`` (m),
    and slows down when the heading error is large. Not a baseline: a stand-in to show the world.
    """

    def __init__(self, config: EnvConfig, influence: float = 0.7, gain: float = 1.5):
        if config.observation.orientation != "sincos" or not config.observation.lidar:
            raise ValueError("GoalSeeker needs observation.orientation=sincos and observation.lidar=true")
        self.config = config
        self.influence = influence
        self.gain = gain
        self.directions = np.stack([np.cos(bin_center_angles(config.lidar.n_bins)),
                                    np.sin(bin_center_angles(config.lidar.n_bins))], 1)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        cfg = self.config
        n_bins = cfg.lidar.n_bins
        frame = obs[: 8 + n_bins]  # newest frame first
        sin_a, cos_a = frame[2], frame[3]
        bins = frame[8:]
        push = np.clip((self.influence - bins) / self.influence, 0.0, 1.0) ** 2
        desired = np.array([cos_a, sin_a]) - 1.5 * (push[:, None] * self.directions).sum(0)
        error = float(np.arctan2(desired[1], desired[0]))
        robot = cfg.robot
        v = robot.max_speed * max(0.0, np.cos(error)) * min(1.0, float(bins.min()) / self.influence)
        omega = self.gain * error
        wl, wr = command_to_wheels(v, omega, robot)
        if cfg.action.mode == "coupled":
            return np.array([(wl + wr) / 2, (wl - wr) / 2])
        return np.array([wl, wr])


def record(env, controller, spec, scenario: str, path: Path) -> tuple:
    """Run one episode through :func:`sacnav.navigation.evaluation.run_episode`, drawing a frame per step with
    the navigator's plan; returns the episode's run and the video path."""
    from sacnav.envs.render import Renderer, write_video
    from sacnav.navigation.evaluation import run_episode
    from sacnav.navigation.scenarios import reference_length

    renderer, frames = Renderer(), []

    def draw(env, controller) -> None:
        scene = env.scene()
        nav = controller.navigator
        if nav is not None and nav.grid is not None:
            scene = dataclasses.replace(scene, path=nav.remaining_path(scene.pose), via_points=nav.vias.copy(),
                                        target=nav.target.copy())
        frames.append(renderer.draw(scene))

    env.reset(seed=spec.seed, options=spec.options or None)
    ref = reference_length(env.layout, env.config.robot.circumscribed_radius)[0]
    run = run_episode(env, controller, spec, scenario, ref, on_step=draw)
    return run, write_video(frames, path, env.config.control_hz)


def demo(cfg: DictConfig) -> None:
    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import RECOVERY_CONTROLLERS, SAC_CONTROLLERS, make_controller
    from sacnav.navigation.evaluation import evaluation_env_config
    from sacnav.navigation.scenarios import make_test_set

    env_raw: dict[str, Any] = OmegaConf.to_container(cfg.env, resolve=True)  # type: ignore[assignment]
    if cfg.max_steps:
        env_raw.setdefault("task", {})["max_episode_steps"] = int(cfg.max_steps)
    policy = None
    if cfg.controller in SAC_CONTROLLERS:
        from sacnav.policy import load_policy

        if not cfg.policy:
            raise ConfigError(f"controller={cfg.controller} needs policy=PATH (a .pt, .npz or .onnx policy)")
        policy = load_policy(cfg.policy)
    env_config = evaluation_env_config(env_raw, policy)
    env = SkidSteerNavEnv(config=env_config, render_mode="rgb_array")
    navigator = from_dict(NavigatorConfig, plain_dict(cfg.navigator))
    recovery = from_dict(RecoveryConfig, plain_dict(cfg.recovery)).validate()
    if recovery.enabled and cfg.controller not in RECOVERY_CONTROLLERS:
        raise ConfigError(f"recovery.patience={recovery.patience} turns on the recovery of "
                          f"{' and '.join(RECOVERY_CONTROLLERS)}; controller={cfg.controller} has none "
                          "(set recovery.patience=0)")
    controller = make_controller(cfg.controller, env_config, policy, navigator,
                                 dwa=from_dict(DWAConfig, plain_dict(cfg.dwa)),
                                 shield=from_dict(ShieldConfig, plain_dict(cfg.shield)), recovery=recovery)
    if cfg.episode < 0:
        raise ConfigError(f"episode must be >= 0, got {cfg.episode}")
    spec = make_test_set(env, cfg.scenario, cfg.episode + 1, cfg.seed)[cfg.episode]
    path = Path(HydraConfig.get().runtime.output_dir) / cfg.video
    run, path = record(env, controller, spec, cfg.scenario, path)
    r = run.record
    print(f"{env_config.world} {cfg.scenario} episode {cfg.episode} (seed {spec.seed}), {cfg.controller}: "
          f"{r.outcome} after {r.steps} steps ({r.time:.1f} s), path {r.path_length:.1f} m, {r.replans} plans, "
          f"final distance {r.final_distance:.2f} m")
    print(f"video: {path}")


def main() -> None:
    from sacnav.errors import run_hydra_app

    run_hydra_app("sacnav.demo", "demo", demo)


if __name__ == "__main__":
    main()
