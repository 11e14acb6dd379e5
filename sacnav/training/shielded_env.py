"""The safety filter in the training loop (``shield.enabled=true``).

The hybrid navigator sends the policy's wheel command through
:class:`~sacnav.navigation.shield.SafetyShield` on the robot; a policy trained without it learns
caution against contacts that the filter would have prevented, and pays for it in speed. This
wrapper puts the same filter between the agent and the world during training, so that the agent
learns the MDP it is deployed in: an action ``a`` leads to what the filter's command leads to. The
agent's own action is what the replay buffer keeps (the filter is part of the environment, as in
"shielding" for RL, Alshiekh et al. 2018), the world steps with the filtered command, and the
observation's encoder stand-in is the command that drove, as on the robot.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from sacnav.config import ConfigError
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.navigation.shield import SafetyShield, ShieldConfig
from sacnav.navigation.state import NavState, ScanGeometry
from sacnav.sim.kinematics import action_to_wheels, body_velocity, wheels_to_action


class ShieldedEnv(gym.Wrapper):
    """A sacnav world whose actions pass through a :class:`SafetyShield` first.

    ``info["shield_changed"]`` says whether the filter changed this step's command, and
    ``info["shield_interventions"]`` counts the episode's changed steps so far.
    """

    def __init__(self, env: gym.Env, config: ShieldConfig):
        super().__init__(env)
        world = env.unwrapped
        if not isinstance(world, SkidSteerNavEnv):
            raise TypeError(f"the training shield needs a sacnav world (SkidSteerNavEnv), got {world!r}")
        cfg = world.config
        if cfg.action.slow_clearance:
            # The world would slow the filtered command again; the two are not built to stack.
            raise ConfigError(f"shield.enabled=true with action.slow_clearance={cfg.action.slow_clearance!r}: train "
                              "behind one of the two, not both")
        self.world: SkidSteerNavEnv = world
        self.shield = SafetyShield(config, cfg.robot, ScanGeometry.of(cfg.lidar))
        self._pose = np.zeros(3)
        self._goal = np.zeros(2)
        self._time = 0.0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        obs, info = self.env.reset(seed=seed, options=options)
        self.shield.reset()
        self._remember(info)
        return obs, info

    def step(self, action):
        world = self.world
        cfg = world.config
        a = np.asarray(action, dtype=np.float64)
        changed = False
        if a.shape == (2,) and np.all(np.isfinite(a)):  # the world refuses anything else, by name
            limit = cfg.robot.max_wheel_speed
            wheels = action_to_wheels(a, cfg.action.mode, limit)
            previous = np.asarray(world.wheels, dtype=np.float64)
            state = NavState(self._pose, previous, np.array(body_velocity(previous[0], previous[1], cfg.robot)),
                             world.ranges, self._goal, self._time)
            sent = self.shield.filter(state, wheels)
            changed = not np.array_equal(sent, wheels)
            if changed:
                a = wheels_to_action(sent, cfg.action.mode)
        obs, reward, terminated, truncated, info = self.env.step(a if changed else action)
        self._remember(info)
        info["shield_changed"] = changed
        info["shield_interventions"] = self.shield.interventions
        return obs, reward, terminated, truncated, info

    def _remember(self, info: dict[str, Any]) -> None:
        self._pose = np.asarray(info["robot_pose"], dtype=np.float64)
        self._goal = np.asarray(info["goal"], dtype=np.float64)
        self._time = float(info["time"])
