"""The three worlds: walls, furniture and the per-episode random layout, start and goal.

Each piece of furniture has two geometries: its *solid* shapes (what the lidar sees and the robot
can hit at lidar height: a table is its four thin legs) and its *footprint* (what a person cannot
walk through and where starts and goals are not placed: a table is its top). All in the world
frame, metres; the map interior spans ``[0, size_x] x [0, size_y]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from sacnav.config import EnvConfig
from sacnav.sim.geometry import Shapes, rasterize

# Reachability grid resolution (m).
_GRID = 0.1


@dataclass
class Layout:
    """One episode's static world."""

    size: tuple[float, float]
    walls: Shapes  # thick boxes around (and inside) the map
    solids: Shapes  # furniture at lidar height, seen and collided with
    footprints: Shapes  # furniture footprints, avoided by pedestrians
    start: np.ndarray = field(default_factory=lambda: np.zeros(3))  # (x, y, heading)
    goal: np.ndarray = field(default_factory=lambda: np.zeros(2))

    @property
    def static_solids(self) -> Shapes:
        """Everything the lidar sees and the robot can hit, pedestrians aside."""
        return Shapes.concat([self.walls, self.solids])

    @property
    def pedestrian_obstacles(self) -> Shapes:
        """Everything a pedestrian must keep out of."""
        return Shapes.concat([self.walls, self.footprints])


def _walls(size: tuple[float, float], t: float) -> Shapes:
    sx, sy = size
    centers = [(sx / 2, -t / 2), (sx / 2, sy + t / 2), (-t / 2, sy / 2), (sx + t / 2, sy / 2)]
    half = [(sx / 2 + t, t / 2), (sx / 2 + t, t / 2), (t / 2, sy / 2 + t), (t / 2, sy / 2 + t)]
    return Shapes.boxes(centers, half)


def _table(center, size, angle, leg_radius=0.025, inset=0.05) -> tuple[Shapes, Shapes]:
    """A table (or chair): four thin legs inside a rectangular top."""
    hx, hy = size[0] / 2, size[1] / 2
    c, s = np.cos(angle), np.sin(angle)
    local = np.array([[hx - inset, hy - inset], [-hx + inset, hy - inset],
                      [-hx + inset, -hy + inset], [hx - inset, -hy + inset]])
    legs = np.asarray(center) + local @ np.array([[c, s], [-s, c]])
    return Shapes.circles(legs, leg_radius), Shapes.boxes([center], [(hx, hy)], [angle])


class WorldGenerator:
    """Samples a :class:`Layout` per episode for one world."""

    def __init__(self, config: EnvConfig):
        self.config = config
        m = config.map
        self.size = {"empty": m.arena_size, "two_rooms": m.two_rooms_size,
                     "restaurant": m.restaurant_size}[config.world]
        self._outer_walls = _walls(self.size, m.wall_thickness)
        self.walls = self._outer_walls
        if config.world == "two_rooms":
            self.walls = Shapes.concat([self._outer_walls, self._dividing_wall()])
        self._robot_r = config.robot.circumscribed_radius

    def _dividing_wall(self, door: float | None = None) -> Shapes:
        """A wall across the middle of two_rooms with a door of ``door`` m (default
        ``map.door_width``) at its centre."""
        sx, sy = self.size
        t = self.config.map.wall_thickness
        door = self.config.map.door_width if door is None else door
        seg = (sy - door) / 2
        return Shapes.boxes([(sx / 2, seg / 2), (sx / 2, sy - seg / 2)], [(t / 2, seg / 2)] * 2)

    # ------------------------------------------------------------------ sampling
    def sample(self, rng: np.random.Generator) -> Layout:
        """A random layout, start and goal with the goal reachable from the start; with
        ``map.tight_fraction`` > 0, that share of them drawn among the tight ones (:meth:`is_tight`)."""
        m = self.config.map
        # Drawn only with the option, so that every other config keeps its random stream.
        if m.tight_fraction and rng.random() < m.tight_fraction:
            for _ in range(m.tight_max_draws):
                layout = self._sample(rng)
                if self.is_tight(layout):
                    return layout
            raise RuntimeError(f"no tight layout in map.tight_max_draws={m.tight_max_draws} draws "
                               f"(map.tight_margin={m.tight_margin} m); raise the draws or lower the margin")
        return self._sample(rng)

    def is_tight(self, layout: Layout) -> bool:
        """Whether the only way from start to goal is a tight passage: open to the robot's
        circumscribed disc, shut to that disc plus ``map.tight_margin``, on a grid of half the
        reachability cell (0.05 m)."""
        res = _GRID / 2
        wider = self._robot_r + self.config.map.tight_margin
        return self.reachable(layout, res) and not self.reachable(layout, res, inflation=wider)

    def _sample(self, rng: np.random.Generator) -> Layout:
        door_range = self.config.map.door_width_range if self.config.world == "two_rooms" else None
        # With drawn doors, reachability at half the cell size, so that a door 0.1 m wider than
        # the robot's disc is not shut by the grid.
        walls, grid = self.walls, _GRID if door_range is None else _GRID / 2
        for _ in range(100):
            if door_range is not None:
                # Drawn only with the option, so that fixed-door layouts keep their random stream.
                walls = Shapes.concat([self._outer_walls, self._dividing_wall(rng.uniform(*door_range))])
            if self.config.world == "restaurant":
                # The restaurant's furniture comes first; start and goal go where it leaves room.
                solids, footprints = self._restaurant(rng)
                try:
                    start, goal = self._start_goal(rng, Shapes.concat([walls, solids]), footprints)
                except RuntimeError:
                    continue
            else:
                # two_rooms: start and goal first, then obstacles placed off them.
                start, goal = self._start_goal(rng, walls, Shapes.empty())
                solids, footprints = (
                    self._scatter(rng, start, goal, walls) if self.config.world == "two_rooms"
                    else (Shapes.empty(), Shapes.empty())
                )
            layout = Layout(self.size, walls, solids, footprints, start, goal)
            if self.reachable(layout, grid):
                return layout
        raise RuntimeError(
            f"could not sample a layout of {self.config.world!r} with a reachable goal at "
            f"task.goal_distance={self.config.task.goal_distance}; lower map.n_obstacles or the distance"
        )

    def free_points(self, points: np.ndarray, solids: Shapes, footprints: Shapes) -> np.ndarray:
        """Which ``points`` (N, 2) may hold a start or a goal: inside the map, and the robot's
        circumscribed disc plus ``task.start_clearance`` clear of ``solids`` and ``footprints``.
        The one free-space test of sacnav: sampling, reset options and test sets all use it."""
        points = np.asarray(points, float).reshape(-1, 2)
        sx, sy = self.size
        clear = self._robot_r + self.config.task.start_clearance
        ok = (points > 0.0).all(1) & (points < (sx, sy)).all(1)
        ok &= solids.signed_distance(points) > clear
        if footprints.n_boxes or footprints.n_circles:
            ok &= footprints.signed_distance(points) > clear
        return ok

    def is_free(self, layout: Layout, point: np.ndarray) -> bool:
        """Whether ``point`` may hold a start or a goal of ``layout`` (see :meth:`free_points`)."""
        return bool(self.free_points(np.asarray(point, float)[None], layout.static_solids, layout.footprints)[0])

    def _start_goal(self, rng, solids: Shapes, footprints: Shapes) -> tuple[np.ndarray, np.ndarray]:
        sx, sy = self.size
        gmin, gmax = self.config.task.goal_distance
        gmax = min(gmax, np.hypot(sx, sy))
        if gmin > gmax:
            raise RuntimeError(
                f"task.goal_distance={self.config.task.goal_distance} asks for goals farther than "
                f"the {self.size} m map allows ({gmax:.1f} m)"
            )
        for _ in range(200):
            start = rng.uniform((0, 0), (sx, sy))
            if not self.free_points(start[None], solids, footprints)[0]:
                continue
            # Goals in a ring around the start, a batch at a time.
            ang = rng.uniform(-np.pi, np.pi, 64)
            dist = rng.uniform(gmin, gmax, 64)
            goals = start + np.stack([np.cos(ang), np.sin(ang)], 1) * dist[:, None]
            inside = (goals > 0).all(1) & (goals < (sx, sy)).all(1)
            goals = goals[inside]
            ok = self.free_points(goals, solids, footprints) if len(goals) else np.zeros(0, bool)
            if ok.any():
                heading = rng.uniform(-np.pi, np.pi)
                return np.array([start[0], start[1], heading]), goals[np.argmax(ok)]
        raise RuntimeError(
            f"no free start and goal with task.goal_distance={self.config.task.goal_distance} "
            f"in {self.config.world!r} of size {self.size}"
        )

    def _scatter(self, rng, start, goal, walls: Shapes) -> tuple[Shapes, Shapes]:
        """two_rooms: ``n_obstacles`` primitives and furniture re-placed at random."""
        sx, sy = self.size
        keep_clear = np.array([start[:2], goal])
        solids: list[Shapes] = []
        footprints: list[Shapes] = []
        centers: list[np.ndarray] = []
        radii: list[float] = []
        n, tries = self.config.map.n_obstacles, 0
        while len(centers) < n and tries < 50 * max(n, 1):
            tries += 1
            kind = rng.choice(["box", "cylinder", "table", "shelf", "chair"])
            center = rng.uniform((0.3, 0.3), (sx - 0.3, sy - 0.3))
            angle = rng.uniform(0, np.pi)
            if kind == "box":
                shape = Shapes.boxes([center], [rng.uniform(0.15, 0.4, 2)], [angle])
                solid, foot = shape, shape
            elif kind == "cylinder":
                shape = Shapes.circles([center], rng.uniform(0.08, 0.3))
                solid, foot = shape, shape
            elif kind == "shelf":
                shape = Shapes.boxes([center], [(rng.uniform(0.4, 0.8), rng.uniform(0.15, 0.25))], [angle])
                solid, foot = shape, shape
            elif kind == "table":
                solid, foot = _table(center, rng.uniform((0.7, 0.6), (1.4, 0.9)), angle)
            else:
                solid, foot = _table(center, (0.45, 0.45), angle, leg_radius=0.018, inset=0.03)
            bound = float(foot.bounding_radii().max())
            # Inside the map and off the walls, the start, the goal and the other obstacles.
            if walls.signed_distance(center[None])[0] < bound + 0.05:
                continue
            if (np.linalg.norm(keep_clear - center, axis=1) < bound + self._robot_r + 0.3).any():
                continue
            if centers and (np.linalg.norm(np.array(centers) - center, axis=1) < np.array(radii) + bound + 0.1).any():
                continue
            solids.append(solid)
            footprints.append(foot)
            centers.append(center)
            radii.append(bound)
        return Shapes.concat(solids), Shapes.concat(footprints)

    def _restaurant(self, rng) -> tuple[Shapes, Shapes]:
        """Tables in a 3 x 2 grid with chairs around them, poles, and plants in the corners."""
        sx, sy = self.size
        jitter = 0.3 if self.config.map.randomize_layout else 0.0
        solids, footprints = [], []
        for i in range(3):
            for j in range(2):
                center = np.array([sx * (i + 1) / 4, sy * (j + 1) / 3]) + rng.uniform(-jitter, jitter, 2)
                angle = rng.uniform(-0.3, 0.3) if jitter else 0.0
                s, f = _table(center, (0.9, 0.9), angle)
                solids.append(s)
                footprints.append(f)
                # Chairs on two to four sides.
                n_chairs = int(rng.integers(2, 5)) if jitter else 4
                sides = rng.permutation(4)[:n_chairs] if jitter else np.arange(4)
                for side in sides:
                    a = angle + side * np.pi / 2
                    chair_c = center + 0.7 * np.array([np.cos(a), np.sin(a)])
                    s, f = _table(chair_c, (0.42, 0.42), a, leg_radius=0.018, inset=0.03)
                    solids.append(s)
                    footprints.append(f)
        poles = Shapes.circles([(sx / 2, sy / 2), (sx / 4 - 0.6, sy / 2)], 0.1)
        plants = Shapes.circles([(0.4, 0.4), (sx - 0.4, 0.4), (0.4, sy - 0.4), (sx - 0.4, sy - 0.4)], 0.25)
        solids += [poles, plants]
        footprints += [poles, plants]
        return Shapes.concat(solids), Shapes.concat(footprints)

    # ------------------------------------------------------------------ reachability
    def occupancy(self, layout: Layout, inflation: float, resolution: float = _GRID) -> np.ndarray:
        """Boolean grid (ny, nx), True where a disc of radius ``inflation`` would hit a solid.

        Cell ``(i, j)`` has its centre at ``((j + 0.5) res, (i + 0.5) res)``.
        """
        return rasterize(layout.static_solids, layout.size, resolution, inflation)

    def reachable(self, layout: Layout, resolution: float = _GRID, inflation: float | None = None) -> bool:
        """Whether a disc of the robot's circumscribed radius (or of radius ``inflation``, m) can
        move from start to goal, on a grid of ``resolution`` m."""
        occ = self.occupancy(layout, self._robot_r if inflation is None else inflation, resolution)
        labels, _ = ndimage.label(~occ)
        (sj, si) = (layout.start[:2] / resolution).astype(int)
        (gj, gi) = (layout.goal / resolution).astype(int)
        ny, nx = occ.shape
        si, gi = min(si, ny - 1), min(gi, ny - 1)
        sj, gj = min(sj, nx - 1), min(gj, nx - 1)
        return bool(labels[si, sj]) and labels[si, sj] == labels[gi, gj]
