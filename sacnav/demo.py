"""Demo job: one seeded episode of a navigator, written as a GIF with its plan drawn.

    python -m sacnav.demo                              # the shipped 5 Hz policy with A* via-points
    python -m sacnav.demo controller=dwa_astar         # a classic baseline, no policy needed
    python -m sacnav.demo policy=<run>/checkpoints/best.pt episode=3 scenario=standard
    python -m sacnav.demo env=restaurant policy=policies/<restaurant policy>.npz

The episode is episode ``episode`` of the evaluation's seeded test set (``sacnav.evaluate``'s
``seed`` and ``scenario``), driven through the evaluation's own rollout, so what the GIF shows is
what the benchmark measures. Frames show the map, the robot and its scan, the people, the A* path
ahead (green), the via-points still to come (rings) and the current one (filled). The GIF lands in
the Hydra run directory (``outputs/demo/<time>/demo.gif``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from sacnav.checkpoint import CheckpointError
from sacnav.conf_store import register_configs
from sacnav.config import ConfigError, EnvConfig
from sacnav.sim.kinematics import command_to_wheels
from sacnav.sim.lidar import bin_center_angles

register_configs()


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
    """Run one episode through :func:`sacnav.evaluate.run_episode`, drawing a frame per step with
    the navigator's plan; returns the episode's run and the video path."""
    from sacnav.evaluate import run_episode
    from sacnav.navigation.scenarios import reference_length
    from sacnav.render import Renderer, write_video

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


@hydra.main(config_path="../conf", config_name="demo", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.evaluate import evaluation_env_config
    from sacnav.navigation.controllers import SAC_CONTROLLERS, make_controller
    from sacnav.navigation.scenarios import make_test_set

    try:
        env_raw = OmegaConf.to_container(cfg.env, resolve=True)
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
        controller = make_controller(cfg.controller, env_config, policy)
        spec = make_test_set(env, cfg.scenario, cfg.episode + 1, cfg.seed)[cfg.episode]
    except (ConfigError, CheckpointError, ValueError) as err:
        print(f"sacnav.demo: error: {err}")
        raise SystemExit(2) from None
    path = Path(HydraConfig.get().runtime.output_dir) / cfg.video
    run, path = record(env, controller, spec, cfg.scenario, path)
    r = run.record
    print(f"{env_config.world} {cfg.scenario} episode {cfg.episode} (seed {spec.seed}), {cfg.controller}: "
          f"{r.outcome} after {r.steps} steps ({r.time:.1f} s), path {r.path_length:.1f} m, {r.replans} plans, "
          f"final distance {r.final_distance:.2f} m")
    print(f"video: {path}")


if __name__ == "__main__":
    main()
