"""What a picture of an episode shows, as plain data: the renderer's only input.

:meth:`sacnav.envs.nav_env.SkidSteerNavEnv.scene` builds one after each step; a navigator adds its
plan (:func:`dataclasses.replace` with ``path``, ``via_points`` and ``target``). World frame,
metres, radians throughout.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sacnav.sim.geometry import Shapes


@dataclass(frozen=True)
class Scene:
    size: tuple[float, float]  # map interior (m), spanning [0, size_x] x [0, size_y]
    walls: Shapes
    solids: Shapes  # furniture at lidar height (table legs ...)
    footprints: Shapes  # furniture tops, drawn under the solids
    goal: np.ndarray  # (2,)
    goal_tolerance: float  # m
    pose: np.ndarray  # (3,) x, y, heading
    robot_size: tuple[float, float]  # (length, width), m
    trajectory: np.ndarray  # (T, 2) robot centre so far
    ray_angles: np.ndarray  # (R,) world frame, rad
    ranges: np.ndarray  # (R,) m
    pedestrians: np.ndarray  # (N, 2) centres
    pedestrian_radius: float  # m
    target: np.ndarray | None = None  # (2,) the via-point being steered for, if not the goal
    path: np.ndarray | None = None  # (P, 2) the planned path ahead
    via_points: np.ndarray | None = None  # (K, 2) the via-points still ahead
