"""Recordings of simulated scans in the RPLIDAR's convention, for the dry run and the tests.

:func:`record_episode` drives one episode of a sacnav env with a controller (through
:func:`sacnav.envs.rollout.rollout`) and keeps, at every control step, the scan as the device
would report it (:func:`~sacnav.robot.lidar.ranges_to_scan`: clockwise degrees from the device's 0
mark, mm, quality; no return where nothing was hit), the pose, and the wheel command that
followed. The metadata's ``outcome`` is one of :data:`~sacnav.envs.rollout.OUTCOMES`, or
``max_steps`` where the recording stopped first. Replayed through :mod:`sacnav.robot.runtime` with
the same policy, the recording gives back the env's observations (up to the device's 1/4 mm
quantisation), which is how the tests check that the robot builds observations like the simulator.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict
from typing import Any

import numpy as np

from sacnav.envs.rollout import rollout
from sacnav.robot.lidar import LidarMount, Recording, ranges_to_scan


def record_episode(env: Any, controller: Callable[[np.ndarray], np.ndarray], seed: int, max_steps: int,
                   mount: LidarMount | None = None, jitter_deg: float = 0.0,
                   metadata: dict[str, Any] | None = None) -> tuple[Recording, list[np.ndarray]]:
    """Run ``controller`` (observation -> env action) in ``env`` (a ``SkidSteerNavEnv``) from
    ``reset(seed=seed)`` for at most ``max_steps`` steps; returns the recording and the env's
    observation at each recorded scan."""
    mount = mount or LidarMount()
    cfg = env.config
    rng = np.random.default_rng(seed)
    scans, poses, wheels, observations = [], [], [], []

    def keep(obs, info: dict, action, _reward: float) -> None:
        # The scan, pose and observation a step acts on, and the wheel command that followed.
        if action is not None:
            wheels.append(np.asarray(env.wheels, dtype=np.float64).copy())
        scans.append(ranges_to_scan(env.ranges, cfg.lidar, mount, rng=rng, jitter_deg=jitter_deg))
        poses.append(np.asarray(info["robot_pose"], dtype=np.float64))
        observations.append(obs)

    episode = rollout(env, lambda obs, _info: controller(obs), seed=seed, max_steps=max_steps, on_step=keep)
    # The state after the last step was acted on by nobody.
    del scans[-1], poses[-1], observations[-1]
    info = episode.info
    outcome = episode.outcome if episode.ended else "max_steps"
    meta = {"world": cfg.world, "seed": seed, "control_hz": cfg.control_hz, "outcome": outcome,
            "lidar": asdict(cfg.lidar), "mount": asdict(mount), "jitter_deg": jitter_deg,
            "note": "simulated scans in the RPLIDAR convention: quality, angle (deg, clockwise from the device's 0 "
                    "mark), distance (mm); no return where the ray hit nothing or was closer than range_min",
            **(metadata or {})}
    recording = Recording(scans, np.array(poses), np.asarray(info["goal"], dtype=np.float64), np.array(wheels), meta)
    return recording, observations
