"""Gymnasium environment: the thesis's skid-steer robot navigating to a goal in a 2D world.

Each :meth:`SkidSteerNavEnv.step` holds the wheel speeds for one control period (``1 /
control_hz`` s) while the physics runs at ``physics_hz`` and the pedestrians at their own rate.
The episode *terminates* on reaching the goal (centre within ``task.goal_tolerance``) or on a
collision (``task.terminate_on_collision``), and is *truncated* after ``task.max_episode_steps``.
With collisions ending episodes (the default), a step that both touches an obstacle and reaches
the goal counts as a collision: collision takes precedence over success.

Penalty-only mode (``task.terminate_on_collision=false``, the thesis's variant): contact never
ends an episode; every step with contact costs ``reward.contact_reward``, in every reward mode;
reaching the goal is a success whether or not the robot touches something on that step (the
contact is still penalised and reported); and pedestrians are stopped short of the robot instead
of pushing it (:class:`~sacnav.sim.physics.PhysicsWorld`), so they cannot squeeze it into a wall.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sacnav.config import EnvConfig, env_config_from_dict
from sacnav.envs.observation import ObservationBuilder
from sacnav.envs.reward import Reward
from sacnav.envs.scene import Scene
from sacnav.errors import reset_first
from sacnav.sim.distance_field import DistanceField
from sacnav.sim.kinematics import action_to_wheels, body_velocity, wheel_speeds
from sacnav.sim.layouts import Layout, WorldGenerator
from sacnav.sim.lidar import Lidar
from sacnav.sim.pedestrians import Crowd, make_crowd
from sacnav.sim.physics import PhysicsWorld
from sacnav.sim.speed_limit import SpeedLimit

if TYPE_CHECKING:
    from sacnav.envs.render import Renderer


class SkidSteerNavEnv(gym.Env):
    """Goal-reaching with a skid-steer robot and a 360 degree lidar.

    Args:
        world: ``empty``, ``two_rooms`` or ``restaurant``.
        render_mode: ``None`` or ``"rgb_array"``.
        config: a full :class:`~sacnav.config.EnvConfig`; other keyword arguments override its
            fields, nested groups as mappings, e.g.
            ``gymnasium.make("sacnav/TwoRooms-v0", control_hz=20, reward={"mode": "eq4_6"})``.

    Action: two wheel speeds in rad/s, ``Box(-h, h, (2,))`` with ``h = max_wheel_speed *
    action.headroom`` (1 by default), ``decoupled`` (left, right) or ``coupled`` (A1, A2) as
    configured; each value is clipped to ``+-max_wheel_speed`` before the mapping to wheel speeds
    (so actions beyond it, inside the box, act as the limit); NaN or a wrong shape raise
    ``ValueError``.

    ``info`` keys: ``distance_to_goal`` (m), ``is_success``, ``collision`` (contact during this
    step, in either mode), ``collision_with`` (``"none"``, ``"static"`` or ``"pedestrian"``),
    ``min_pedestrian_distance`` (m, from the chassis outline to the nearest person's edge; inf
    with nobody around), ``robot_pose`` (x m, y m, heading rad, world frame), ``goal`` (x, y),
    ``reward_terms``, ``time`` (s), ``contact_steps`` (steps with contact so far this episode) and
    ``penetration`` (m, the deepest overlap of the chassis with a wall or furniture solid during
    this step, as Pymunk's collision detection found it; 0 without contact).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 5}  # noqa: RUF012

    def __init__(self, world: str | None = None, render_mode: str | None = None,
                 config: EnvConfig | None = None, **overrides: Any):
        if config is not None and not isinstance(config, EnvConfig):
            raise TypeError(f"config must be an EnvConfig, got {type(config).__name__}")
        base: dict[str, Any] = {}
        if config is not None:
            base = {f: getattr(config, f) for f in config.__dataclass_fields__}
        if world is not None:
            overrides["world"] = world
        self.config = cfg = env_config_from_dict(base, **overrides)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"unknown render_mode {render_mode!r}; valid choices: None, 'rgb_array'")
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": cfg.control_hz}

        box = cfg.robot.max_wheel_speed * cfg.action.headroom
        self.action_space = spaces.Box(-box, box, shape=(2,), dtype=np.float32)
        self.generator = WorldGenerator(cfg)
        self.observations = ObservationBuilder.from_env_config(cfg, goal_bound=float(np.hypot(*self.generator.size)))
        self.observation_space = self.observations.space()

        self.lidar = Lidar(cfg.lidar)
        self.speed_limit = SpeedLimit(cfg.action, cfg.robot, self.lidar.ray_angles())
        self.reward_fn = Reward(cfg.reward, cfg.lidar.n_bins, per_step_contact=not cfg.task.terminate_on_collision)
        self._ped_every = round(cfg.physics_hz / cfg.pedestrians.update_hz)
        self.layout: Layout | None = None
        self.physics: PhysicsWorld | None = None
        self.crowd: Crowd | None = None
        self.trajectory: list[np.ndarray] = []
        self._renderer: Renderer | None = None

    # ------------------------------------------------------------------ episode
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        cfg = self.config
        rng = self.np_random
        self.layout = layout = self.generator.sample(rng)
        self._apply_options(layout, options or {})
        self.lidar.set_static(layout.static_solids)
        # A fresh space per episode, so that a seed alone fixes the trajectory.
        self.physics = PhysicsWorld(cfg.robot, layout.static_solids, cfg.physics_hz,
                                    hold_back_pedestrians=not cfg.task.terminate_on_collision)
        self.physics.set_pose(*layout.start)
        field = DistanceField(layout.pedestrian_obstacles, layout.size) if cfg.n_pedestrians else None
        self.crowd = make_crowd(cfg.pedestrians, cfg.n_pedestrians, field, layout.size,
                                cfg.robot.circumscribed_radius)
        self.crowd.reset(rng, np.array([layout.start[:2], layout.goal]))
        if self.crowd.count:
            self.physics.add_pedestrians(self.crowd.position, cfg.pedestrians.radius)
        self._ped_radii = np.full(self.crowd.count, cfg.pedestrians.radius)
        self._substep = 0
        self.steps = 0
        self.contact_steps = 0
        self.prev_action = np.zeros(2)
        self.wheels = np.zeros(2)
        self.trajectory = [layout.start.copy()]
        self.via_points = self._plan_via_points(layout)
        # m, added to the distance to each via-point by the reward: with task.via_point_distance
        # "path" the plan's length beyond it (straight segments), else nothing.
        segments = np.hypot(*np.diff(self.via_points, axis=0).T)
        if cfg.task.via_point_distance != "path":
            segments[:] = 0.0
        self._beyond = np.append(np.cumsum(segments[::-1])[::-1], 0.0)
        self._via_index = 0
        pose = self.physics.pose
        self.ranges = self._scan(pose)
        obs = self.observations.reset(self._frame(pose))
        return obs, self._info(pose, collided=None, reached=False, terms={})

    def step(self, action):
        if self.physics is None:
            raise RuntimeError("call reset() before step()")
        action = np.asarray(action, dtype=np.float64)
        if action.shape != (2,):
            raise ValueError(f"action must have shape (2,), got {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action must be finite, got {action.tolist()}")
        cfg = self.config
        limit = cfg.robot.max_wheel_speed
        # Clipped to the wheel limit, not to the box: with action.headroom > 1 an action beyond
        # the limit drives (and costs in the reward) as the limit does.
        action = np.minimum(np.maximum(action, -limit), limit)
        # action.slow_clearance: slowed by the scan the policy acted on (the observation's).
        self.wheels = self.speed_limit(action_to_wheels(action, cfg.action.mode, limit), self.ranges)
        v, omega = body_velocity(self.wheels[0], self.wheels[1], cfg.robot)
        v, omega = float(v), float(omega)

        physics, crowd = self.physics, self._crowd()
        physics.clear_contacts()
        ped_dt = 1.0 / cfg.pedestrians.update_hz
        for _ in range(cfg.substeps):
            if crowd.count and self._substep % self._ped_every == 0:
                if physics.hold_back:
                    stopped = physics.take_stopped()
                    if stopped.any():
                        crowd.stop(self.np_random, physics.pedestrian_positions(), stopped)
                crowd.update(self.np_random, ped_dt, physics.pose[:2])
                physics.set_pedestrians(crowd.position - crowd.velocity * ped_dt, crowd.velocity, ped_dt)
            physics.step(v, omega)
            self._substep += 1
        self.steps += 1

        pose = physics.pose
        self.trajectory.append(pose)
        self.ranges = self._scan(pose)
        # The reward measures the distance to what the policy steers for: the goal, or with the
        # planner in the loop the current via-point (task.via_point_distance "path": plus the plan
        # beyond it).
        distance = float(np.hypot(*(self.target - pose[:2])))
        collided = "pedestrian" if physics.contact_pedestrian else ("static" if physics.contact_static else None)
        self.contact_steps += collided is not None
        final = self._via_index == len(self.via_points) - 1
        tolerance = cfg.task.goal_tolerance if final else cfg.task.via_point_reach
        if cfg.task.terminate_on_collision:
            arrived = distance <= tolerance and collided is None
            ends_in_collision = collided is not None
        else:
            # Contact is only penalised here, so it cannot take a reached goal away.
            arrived, ends_in_collision = distance <= tolerance, False
        reached = arrived and final
        via_reached = arrived and not final
        charged = distance + self._beyond[self._via_index]
        if via_reached:
            self._via_index += 1  # the observation of this step already shows the next via-point
        obs = self.observations.push(self._frame(pose))
        bins = self.observations.pool(self.ranges) if not cfg.observation.lidar else self.observations.last_bins
        reward, terms = self.reward_fn(charged, action, self.prev_action, bins, reached, ends_in_collision,
                                       contact=collided is not None, via_point=via_reached, wheels=self.wheels)
        terminated = bool(reached or ends_in_collision)
        truncated = bool(not terminated and self.steps >= cfg.task.max_episode_steps)
        self.prev_action = action
        return obs, reward, terminated, truncated, self._info(pose, collided, reached, terms)

    def _apply_options(self, layout: Layout, options: dict[str, Any]) -> None:
        """``options``: ``start`` (x, y, heading) and ``goal`` (x, y) in the world frame replace the
        sampled ones; they must lie in free space."""
        unknown = set(options) - {"start", "goal"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; valid: start, goal")
        for key, size in (("start", 3), ("goal", 2)):
            if key not in options:
                continue
            value = np.asarray(options[key], dtype=np.float64)
            if value.shape != (size,) or not np.all(np.isfinite(value)):
                raise ValueError(f"reset option {key!r} must be {size} finite numbers, got {options[key]!r}")
            if not self.generator.is_free(layout, value[:2]):
                raise ValueError(f"reset option {key!r} at {value[:2].tolist()} is not in free space")
            setattr(layout, key, value)

    @property
    def target(self) -> np.ndarray:
        """What the policy steers for (x, y), world frame: the goal, or with
        ``task.via_point_spacing`` the current via-point of the true-map plan."""
        return self.via_points[self._via_index]

    def _plan_via_points(self, layout: Layout) -> np.ndarray:
        """Via-points (K, 2) from start to goal, the goal last; just the goal unless the planner is
        in the loop. Without a path on the true map (cannot happen for sampled layouts, which are
        checked reachable at 0.1 m), the goal alone."""
        spacing = self.config.task.via_point_spacing
        if not spacing:
            return layout.goal[None].copy()
        from sacnav.navigation.scenarios import true_map_path
        from sacnav.planning import via_points

        path = true_map_path(layout, self.config.robot.circumscribed_radius)
        if path is None:
            return layout.goal[None].copy()
        vias = np.asarray(via_points(path, spacing), dtype=np.float64).reshape(-1, 2)
        vias[-1] = layout.goal  # the plan ends in the goal's cell; the goal is exact
        return vias

    def set_task(self, **changes: Any) -> None:
        """Change task or map options between episodes (a curriculum raising the goal distance or
        the obstacle count), e.g. ``set_task(task={"goal_distance": (1, 3)}, map={"n_obstacles": 4})``;
        from the next reset on. Options that would change the observation or action space are
        refused."""
        allowed = {"task", "map", "pedestrians"}
        bad = set(changes) - allowed
        if bad:
            raise ValueError(f"set_task changes only {sorted(allowed)}, got {sorted(bad)}")
        config = env_config_from_dict(dataclasses.asdict(self.config), **changes)
        generator = WorldGenerator(config)
        if generator.size != self.generator.size:
            raise ValueError(f"set_task cannot resize the map ({self.generator.size} -> {generator.size}): the "
                             f"observation space is bounded by its diagonal")
        self.config, self.generator = config, generator

    # ------------------------------------------------------------------ pieces
    def _layout(self) -> Layout:
        return reset_first(self.layout)

    def _physics(self) -> PhysicsWorld:
        return reset_first(self.physics)

    def _crowd(self) -> Crowd:
        return reset_first(self.crowd)

    def _scan(self, pose: np.ndarray) -> np.ndarray:
        circles = None
        self._ped_positions = self._physics().pedestrian_positions()
        if self._crowd().count:
            circles = (self._ped_positions, self._ped_radii)
        return self.lidar.scan(pose[:2], pose[2], circles, self.np_random)

    def _frame(self, pose: np.ndarray) -> np.ndarray:
        cfg = self.config
        if cfg.observation.encoders == "previous_action":
            # The wheel command of the previous step stands in for encoders (thesis eq. 4.3).
            wheels = self.wheels
        else:
            wheels = np.array(wheel_speeds(*self._physics().body_velocity(), cfg.robot))
        return self.observations.frame(pose, self.target, wheels, self.ranges, time=self.steps / cfg.control_hz)

    def _info(self, pose: np.ndarray, collided: str | None, reached: bool, terms: dict[str, float]) -> dict[str, Any]:
        goal = self._layout().goal
        return {
            "distance_to_goal": float(np.hypot(*(goal - pose[:2]))),
            "is_success": bool(reached),
            "collision": collided is not None,
            "collision_with": collided or "none",
            "min_pedestrian_distance": self.min_pedestrian_distance(pose),
            "robot_pose": pose.copy(),
            "goal": goal.copy(),
            "reward_terms": terms,
            "time": self.steps / self.config.control_hz,
            "contact_steps": self.contact_steps,
            "penetration": self._physics().static_penetration,
            "target": self.target.copy(),
            "via_points_reached": self._via_index,
        }

    def min_pedestrian_distance(self, pose: np.ndarray) -> float:
        """Distance (m) from the chassis outline at ``pose`` to the nearest pedestrian's edge."""
        if not self._crowd().count:
            return float("inf")
        r = self.config.robot
        rel = self._ped_positions - pose[:2]
        c, s = np.cos(pose[2]), np.sin(pose[2])
        # Into the robot frame, then the distance from the chassis rectangle.
        dx = np.abs(c * rel[:, 0] + s * rel[:, 1]) - 0.5 * r.length
        dy = np.abs(-s * rel[:, 0] + c * rel[:, 1]) - 0.5 * r.width
        d = np.hypot(np.maximum(dx, 0.0), np.maximum(dy, 0.0)) + np.minimum(np.maximum(dx, dy), 0.0)
        return float(d.min() - self.config.pedestrians.radius)

    # ------------------------------------------------------------------ rendering
    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called with render_mode=None; pass render_mode='rgb_array'")
            return None
        if self.layout is None:
            raise RuntimeError("call reset() before render()")
        from sacnav.envs.render import Renderer

        if self._renderer is None:
            self._renderer = Renderer()
        return self._renderer.draw(self.scene())

    def scene(self) -> Scene:
        """The current state as a :class:`~sacnav.envs.scene.Scene` (what frames draw)."""
        if self.layout is None:
            raise RuntimeError("call reset() before scene()")
        layout, pose, cfg = self.layout, self._physics().pose, self.config
        final = self._via_index == len(self.via_points) - 1
        return Scene(size=layout.size, walls=layout.walls, solids=layout.solids, footprints=layout.footprints,
                     goal=layout.goal.copy(), goal_tolerance=cfg.task.goal_tolerance, pose=pose,
                     robot_size=(cfg.robot.length, cfg.robot.width), trajectory=np.asarray(self.trajectory)[:, :2],
                     ray_angles=pose[2] + self.lidar.ray_angles(), ranges=self.ranges.copy(),
                     pedestrians=self.pedestrian_positions.copy(), pedestrian_radius=cfg.pedestrians.radius,
                     target=None if final else self.target.copy(),
                     via_points=None if final else self.via_points[self._via_index:].copy())

    @property
    def pedestrian_positions(self) -> np.ndarray:
        """Pedestrian centres (N, 2), world frame (m), as of the last scan."""
        return self._ped_positions if self.physics else np.zeros((0, 2))
