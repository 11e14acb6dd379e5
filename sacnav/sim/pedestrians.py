"""Walking people, vectorised over the crowd: the thesis's random walk and a social force model.

State is positions (N, 2) and velocities (N, 2) in the world frame (m, m/s). Both models end each
update with the same hard constraint: a person whose next position would overlap a wall, a
furniture footprint or another person stays where they are this update, so nobody ever leaves
the map or walks through furniture, whatever the forces say. Where contact does not end the
episode, the physics also stops people short of the robot (:meth:`Crowd.stop`). Clearance from walls and furniture
comes from a :class:`~sacnav.sim.distance_field.DistanceField` of their footprints, taken as a
safe lower bound.
"""

from __future__ import annotations

import numpy as np

from sacnav.config import PedestrianConfig
from sacnav.sim.distance_field import DistanceField


class Crowd:
    """Base: sampling free positions and the shared non-overlap constraint.

    ``obstacles`` may be ``None`` for an empty crowd (``count == 0``), which never queries it.
    """

    def __init__(
        self,
        config: PedestrianConfig,
        count: int,
        obstacles: DistanceField | None,
        size: tuple[float, float],
        robot_radius: float,
    ):
        self.config = config
        self.robot_radius = robot_radius
        self.count = count
        self.obstacles = obstacles
        self.size = size
        self.radius = config.radius
        self.position = np.zeros((count, 2))
        self.velocity = np.zeros((count, 2))

    @property
    def field(self) -> DistanceField:
        """The distance field of walls and furniture; only an empty crowd may lack one."""
        if self.obstacles is None:
            raise RuntimeError(f"a crowd of {self.count} pedestrians needs the obstacles' distance field")
        return self.obstacles

    def _clear(self, points: np.ndarray) -> np.ndarray:
        """Safe lower bound on the clearance (m) of pedestrian discs at ``points`` (N, 2)."""
        return self.field.lower_bound(points) - self.radius

    def sample_free(self, rng: np.random.Generator, n: int, avoid: np.ndarray, avoid_dist: float) -> np.ndarray:
        """``n`` free positions, apart from each other and ``avoid_dist`` from the points ``avoid``."""
        sx, sy = self.size
        out: list[np.ndarray] = []
        for _ in range(200):
            cand = rng.uniform((0, 0), (sx, sy), size=(64, 2))
            ok = self._clear(cand) > 0.05
            if len(avoid):
                ok &= (np.linalg.norm(cand[:, None] - avoid[None], axis=-1) > avoid_dist).all(1)
            for p in cand[ok]:
                if all(np.linalg.norm(p - q) > 2 * self.radius + 0.1 for q in out):
                    out.append(p)
                    if len(out) == n:
                        return np.array(out)
        raise RuntimeError(f"could not place {n} pedestrians of radius {self.radius} m in the free space")

    def reset(self, rng: np.random.Generator, avoid: np.ndarray) -> None:
        """Place the crowd, at least 1 m from each point of ``avoid`` (robot start, goal)."""
        self.position = self.sample_free(rng, self.count, avoid, 1.0) if self.count else np.zeros((0, 2))
        self.velocity = np.zeros((self.count, 2))

    def _constrain(self, proposed: np.ndarray) -> np.ndarray:
        """Mask of people whose move to ``proposed`` keeps them clear of everything."""
        ok = self._clear(proposed) > 0.0
        if self.count > 1:
            # Against where the others will be whether or not they move: their proposed and their
            # current positions. Each person's own zero distance is not a conflict.
            others = np.concatenate([proposed, self.position])
            rel = proposed[:, None] - others[None]
            clear = np.einsum("ijk,ijk->ij", rel, rel) > (2 * self.radius) ** 2
            idx = np.arange(self.count)
            clear[idx, idx] = clear[idx, idx + self.count] = True
            ok &= clear.all(1)
        return ok

    def _move(self, proposed: np.ndarray, dt: float) -> np.ndarray:
        ok = self._constrain(proposed)
        new = np.where(ok[:, None], proposed, self.position)
        self.velocity = (new - self.position) / dt
        self.position = new
        return ok

    def stop(self, rng: np.random.Generator, positions: np.ndarray, who: np.ndarray) -> None:
        """People in mask ``who`` were stopped short of the robot by the physics, at ``positions``
        (N, 2) m: they stand there, at rest (see :class:`~sacnav.sim.physics.PhysicsWorld`)."""
        self.position[who] = positions[who]
        self.velocity[who] = 0.0

    def update(self, rng: np.random.Generator, dt: float, robot_position: np.ndarray) -> None:
        raise NotImplementedError


class RandomWalkCrowd(Crowd):
    """Thesis pedestrians: random heading and speed, held for an exponential time; no avoidance."""

    def reset(self, rng, avoid):
        super().reset(rng, avoid)
        self.walk = np.zeros((self.count, 2))  # m/s, the held walking velocity
        self.hold = np.zeros(self.count)  # s left before a new heading and speed
        self._renew(rng, np.ones(self.count, bool))

    def _renew(self, rng, who: np.ndarray) -> None:
        """New heading, speed and hold time for the people in mask ``who``."""
        n = int(who.sum())
        heading = rng.uniform(-np.pi, np.pi, n)
        speed = rng.uniform(*self.config.speed_range, n)
        self.walk[who] = speed[:, None] * np.stack([np.cos(heading), np.sin(heading)], 1)
        self.hold[who] = rng.exponential(self.config.mean_hold_time, n)

    def stop(self, rng, positions, who):
        super().stop(rng, positions, who)
        # As when blocked by a wall: a new random heading at once.
        self._renew(rng, who)

    def update(self, rng, dt, robot_position):
        if not self.count:
            return
        self.hold -= dt
        renew = self.hold <= 0
        if renew.any():
            self._renew(rng, renew)
        ok = self._move(self.position + self.walk * dt, dt)
        if not ok.all():
            # Blocked people turn to a new random heading at once.
            self._renew(rng, ~ok)


class SocialForceCrowd(Crowd):
    """Helbing and Molnar (1995) social force model with circular potentials.

    Acceleration ``(v0 e - v) / tau`` towards each person's goal, plus repulsion
    ``(V0 / sigma) exp(-b / sigma)`` from other people (and the robot) and
    ``(U0 / R) exp(-d / R)`` from the nearest wall or footprint, where ``b`` and ``d`` are surface distances;
    forces from outside a 200 degree field of view are weighted by ``fov_weight``. Speeds are capped
    at 1.3 v0. A person picks a new free goal on reaching the current one or after 30 s.
    """

    goal_timeout = 30.0  # s

    def reset(self, rng, avoid):
        super().reset(rng, avoid)
        self.v0 = rng.uniform(*self.config.speed_range, self.count)
        self.goal = self._new_goals(rng, self.count)
        self.goal_age = np.zeros(self.count)

    def _new_goals(self, rng, n: int) -> np.ndarray:
        return self.sample_free(rng, n, np.zeros((0, 2)), 0.0) if n else np.zeros((0, 2))

    def update(self, rng, dt, robot_position):
        if not self.count:
            return
        cfg = self.config
        self.goal_age += dt
        to_goal = self.goal - self.position
        dist_goal = np.linalg.norm(to_goal, axis=1)
        renew = (dist_goal < 0.5) | (self.goal_age > self.goal_timeout)
        if renew.any():
            self.goal[renew] = self._new_goals(rng, int(renew.sum()))
            self.goal_age[renew] = 0.0
            to_goal = self.goal - self.position
            dist_goal = np.linalg.norm(to_goal, axis=1)
        e = to_goal / np.maximum(dist_goal, 1e-9)[:, None]
        force = (self.v0[:, None] * e - self.velocity) / cfg.relaxation_time

        # Other people (and the robot) as discs.
        others = self.position
        other_r = np.full(self.count, self.radius)
        if cfg.avoid_robot:
            others = np.vstack([others, robot_position[None]])
            other_r = np.append(other_r, self.robot_radius)
        rel = self.position[:, None] - others[None]
        dist = np.linalg.norm(rel, axis=-1)
        n = rel / np.maximum(dist, 1e-9)[..., None]
        b = np.maximum(dist - self.radius - other_r[None], 0.0)
        mag = cfg.ped_strength / cfg.ped_range * np.exp(-b / cfg.ped_range)
        mag[np.arange(self.count), np.arange(self.count)] = 0.0
        # Field of view: weaker reaction to what is behind (angle between e and -n over 100 deg).
        in_view = (-n * e[:, None]).sum(-1) >= np.cos(np.deg2rad(100.0))
        mag *= np.where(in_view, 1.0, cfg.fov_weight)
        force += (mag[..., None] * n).sum(1)

        # Nearest wall or furniture footprint.
        d = np.maximum(self.field.distance(self.position) - self.radius, 0.0)
        mag = cfg.obstacle_strength / cfg.obstacle_range * np.exp(-d / cfg.obstacle_range)
        force += mag[:, None] * self.field.gradient(self.position)

        velocity = self.velocity + force * dt
        speed = np.linalg.norm(velocity, axis=1)
        cap = 1.3 * self.v0
        velocity *= np.minimum(1.0, cap / np.maximum(speed, 1e-9))[:, None]
        self._move(self.position + velocity * dt, dt)


def make_crowd(
    config: PedestrianConfig,
    count: int,
    obstacles: DistanceField | None,
    size: tuple[float, float],
    robot_radius: float,
) -> Crowd:
    """The crowd model named by ``config.model`` (``obstacles`` may be ``None`` when ``count`` is 0)."""
    models = {"random_walk": RandomWalkCrowd, "social_force": SocialForceCrowd}
    if config.model not in models:
        raise ValueError(f"unknown pedestrians.model {config.model!r}; valid choices: {', '.join(models)}")
    return models[config.model](config, count, obstacles, size, robot_radius)
