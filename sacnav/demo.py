"""Demo job: drive one episode with a reactive goal seeker and write a GIF.

    python -m sacnav.demo                         # two_rooms, 5 Hz
    python -m sacnav.demo env=restaurant seed=3   # any env option: env.control_hz=20 ...

The GIF lands in the Hydra run directory (``outputs/demo/<time>/demo.gif``).
"""

from __future__ import annotations

from pathlib import Path

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from sacnav.conf_store import register_configs
from sacnav.config import EnvConfig, env_config_from_dict
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.render import record_episode
from sacnav.sim.kinematics import wheel_speeds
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
        wl, wr = wheel_speeds(v, omega, robot)
        wl, wr = np.clip([wl, wr], -robot.max_wheel_speed, robot.max_wheel_speed)
        if cfg.action.mode == "coupled":
            return np.array([(wl + wr) / 2, (wl - wr) / 2])
        return np.array([wl, wr])


@hydra.main(config_path="../conf", config_name="demo", version_base="1.3")
def main(cfg: DictConfig) -> None:
    env_config = env_config_from_dict(cfg.env)
    env = SkidSteerNavEnv(config=env_config, render_mode="rgb_array")
    path = Path(HydraConfig.get().runtime.output_dir) / cfg.video
    info = record_episode(env, GoalSeeker(env_config), path, seed=cfg.seed, max_steps=cfg.max_steps)
    outcome = "success" if info["is_success"] else ("collision" if info["collision"] else "not reached")
    print(f"{env_config.world}: {outcome} after {info['steps']} steps ({info['time']:.1f} s), "
          f"return {info['return']:.1f}, final distance {info['distance_to_goal']:.2f} m")
    print(f"video: {path}")


if __name__ == "__main__":
    main()
