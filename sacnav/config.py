"""Typed configuration of the sacnav environments.

Every option of the environments lives in one of these dataclasses. Hydra YAML files under
``conf/env`` and keyword arguments of ``gymnasium.make`` are both turned into an
:class:`EnvConfig` by :func:`env_config_from_dict`, which rejects unknown keys and bad values
with a message that names them.

Units: metres, seconds, radians, rad/s. Wheel speeds are wheel joint angular velocities in
rad/s (the thesis calls its [-5, 5] range "RPS"; in its V-REP set-up these are joint velocities,
and the 0.1 to 0.25 m/s travel speeds it reports fit rad/s with 55 mm wheels).
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from sacnav.errors import SacnavError

WORLDS = ("empty", "two_rooms", "restaurant")
ORIENTATIONS = ("angle", "sincos")
ENCODER_SOURCES = ("previous_action", "wheel_speed")
GOAL_FRAMES = ("robot", "world")
ACTION_MODES = ("decoupled", "coupled")
SLOW_MODES = ("both", "forward")
REWARD_MODES = ("eq4_6", "eq4_7", "eq4_8", "eq4_8_smooth")
COLLISION_MODES = ("fixed", "discounted")
PEDESTRIAN_MODELS = ("random_walk", "social_force")


# Largest distance (m) the robot may move in one physics step: under half the 36 mm table and
# chair legs, the thinnest obstacles of the worlds, so that contacts are always caught.
MAX_PHYSICS_STEP = 0.015


class ConfigError(SacnavError, ValueError):
    """A configuration value is unknown, of the wrong type or out of range (exit status 2)."""


@dataclass
class RobotConfig:
    """The thesis robot: a 4-wheel skid-steer chassis (chapter 5)."""

    length: float = 0.266  # m, along the robot's x (forward) axis
    width: float = 0.230  # m, along the robot's y (left) axis
    wheel_radius: float = 0.055  # m (110 mm wheels)
    track_width: float = 0.230  # m, lateral distance between left and right wheel contacts
    slip_factor: float = 1.5  # chi >= 1, ICR expansion: yaw rate = r (wR - wL) / (chi B)
    max_wheel_speed: float = 5.0  # rad/s, wheel joint angular velocity limit
    mass: float = 3.0  # kg (thesis: 4 kg maximum load)
    # Traction limits of the force-limited joints that pull the chassis towards the target
    # motion: 4 motors x 0.294 N m stall torque / 0.055 m wheel radius ~ 21 N.
    max_traction_force: float = 20.0  # N
    max_traction_torque: float = 2.0  # N m

    @property
    def circumscribed_radius(self) -> float:
        """Radius (m) of the smallest circle around the chassis centre holding the footprint."""
        return 0.5 * math.hypot(self.length, self.width)

    @property
    def max_speed(self) -> float:
        """Top straight-line speed (m/s) at the wheel speed limit."""
        return self.wheel_radius * self.max_wheel_speed


@dataclass
class LidarConfig:
    """A 2D 360 degree lidar at the chassis centre (RPLIDAR A1 defaults).

    Angle convention: robot frame, 0 = forward (+x), counter-clockwise positive; ray ``i`` points
    at ``i * 360 / n_rays`` degrees. Bin ``k`` of the ``n_bins`` pooled readings covers
    ``[k w - w/2, k w + w/2)`` with ``w = 360 / n_bins`` degrees, so bin 0 is centred straight ahead
    and, for 18 bins, bin 9 straight behind, bins 4 and 5 to the left, 13 and 14 to the right.
    """

    n_rays: int = 360
    range_min: float = 0.15  # m; closer hits are reported as range_min
    range_max: float = 8.0  # m; rays that hit nothing report range_max
    n_bins: int = 18
    noise_std: float = 0.0  # m, Gaussian range noise on hits
    dropout_prob: float = 0.0  # probability that a ray returns nothing (reported as range_max)


@dataclass
class ObservationConfig:
    """What the policy sees at each control step (thesis eqs. 4.1 to 4.3 and section 4.5.1).

    One frame is ``(x, y, orientation..., e1..e4, lidar bins...)``: ``x, y`` the goal position
    relative to the robot (m), in the robot frame by default; orientation either the bearing of the
    goal ``alpha`` in [0, 2 pi) (``angle``, eq. 4.1, with its wrap-around discontinuity) or
    ``(sin alpha, cos alpha)`` (``sincos``, eq. 4.2); four encoder values (rad/s) for the wheels
    front-left, rear-left, front-right, rear-right, either the previous command (eq. 4.3) or the
    wheel speeds implied by the chassis's measured motion; then the pooled lidar bins (m), and
    with ``motion`` (ours) one closing speed (m/s) per bin. The last ``frame_stack`` frames are
    concatenated newest first.
    """

    orientation: str = "sincos"
    encoders: str = "previous_action"
    goal_frame: str = "robot"
    lidar: bool = True
    frame_stack: int = 4
    # Divide the metre- and rad/s-valued entries (goal offset and lidar bins by lidar.range_max,
    # encoders by robot.max_wheel_speed, motion by the tracker's 2 m/s) so that every input is of
    # order one, next to sin and cos.
    scale: bool = False
    # Ours: after the bins, one closing speed (m/s) per bin, of the nearest moving thing the scan
    # tracker finds there (sacnav.envs.motion; 0 where none).
    motion: bool = False


@dataclass
class ActionConfig:
    """How the two policy outputs become wheel speeds (thesis section 4.3.2).

    ``decoupled``: (left, right) wheel speeds. ``coupled``: left = A1 + A2, right = A1 - A2. The
    action space is [-h, h]^2 x ``max_wheel_speed`` with ``h = headroom``; each action is clipped
    to ``+-max_wheel_speed``, and coupled sums to the same limit.

    ``headroom`` (ours, >= 1; the thesis's is 1): with ``h > 1`` the top wheel speed lies inside
    the box, at ``1 / h`` of the squashed Gaussian's range instead of at its edge, where
    ``tanh``'s log-Jacobian makes a policy pay entropy for staying (docs/training.md). The mapping
    to wheel speeds is the thesis's for every action within the limit; beyond it an action drives,
    and costs in the reward, as the limit does.

    ``slow_clearance`` (ours, m; 0, the thesis's, turns it off): where the chassis outline is
    closer than this to anything the lidar sees, both wheel speeds are scaled down together (the
    path's curvature kept), linearly from 1 at ``slow_clearance`` to ``slow_min_scale`` at
    contact (:mod:`sacnav.sim.speed_limit`). Part of the policy's actuation: the training env, the
    SAC controllers and the robot loop apply it to the policy's command from the scan it acted on.
    ``slow_mode``: ``both`` scales both wheel speeds (the arc kept, the turn rate slowed with the
    forward speed); ``forward`` scales only their mean (the forward speed, A1 in coupled terms) and
    keeps their half-difference (the turn), so the robot can still turn away at full rate.
    """

    mode: str = "coupled"
    headroom: float = 1.0
    slow_clearance: float = 0.0
    slow_min_scale: float = 0.25
    slow_mode: str = "both"


@dataclass
class RewardConfig:
    """Reward functions of the thesis, with all weights exposed.

    ``eq4_6``: ``-w_d d + r_terminal``. ``eq4_7``: adds ``-w_a sum|A| - w_s sum (A - A_prev)^2``
    (the thesis writes the action penalty as sum(A); we penalise magnitudes, since a signed sum
    would reward driving backwards). ``eq4_8``: ``-alpha1 d + alpha2 r_c + r_terminal`` with the
    sigmoid collision penalty ``r_c = -sum_i a_i / (1 + exp(b_i X_i))`` over the lidar bins (eq.
    4.10), ``a > b`` for the front and back bins and ``a < b`` for the side bins, so that obstacles
    ahead and behind cost more, and from further away, than obstacles beside the robot.
    ``eq4_8_smooth`` (ours): eq. 4.8 with eq. 4.7's action and smoothness penalties added, the
    reward of the mission statement (``conf/reward/eq4_8_smooth.yaml`` sets their weights).
    ``turn_weight`` (ours, any mode): ``-w_t |omega_L - omega_R| / 2`` on the wheel speeds that
    drove (rad/s), the turn half of the coupled mapping (``|A2|`` where nothing clips), so that
    turning costs while driving straight does not.
    ``collision_reward`` is added once when contact ends an episode; where it does not
    (``task.terminate_on_collision=false``), ``contact_reward`` is added on every step with contact.
    """

    mode: str = "eq4_8"
    distance_weight: float = 1.0  # w_d / alpha1, per m
    terminal_reward: float = 10000.0  # r_terminal when the goal is reached
    action_weight: float = 1.0  # w_a (eq4_7)
    smoothness_weight: float = 1.0  # w_s (eq4_7)
    turn_weight: float = 0.0  # w_t, per rad/s of turn command; 0: no turn term
    collision_weight: float = 1.0  # alpha2 (eq4_8)
    front_back_a: float = 5.0
    front_back_b: float = 4.0  # 1/m
    side_a: float = 2.0
    side_b: float = 8.0  # 1/m
    # Bins whose centre lies within this angle of straight ahead or straight behind use the
    # front/back constants; the others the side constants.
    front_back_half_angle_deg: float = 30.0
    # Added once when an episode ends in a collision. Not in the thesis, which does not end
    # episodes on contact; without it, ending an episode early would dodge the remaining
    # negative distance rewards and crashing would pay.
    collision_reward: float = -1000.0
    # How a collision that ends the episode is charged. "fixed": collision_reward. "discounted":
    # collision_reward - distance_weight * d / (1 - discount), with d the distance to the goal
    # (m) when it happens: what staying at distance d for ever would cost under the agent's
    # discount, so that ending an episode in a crash never beats hovering, however far the goal.
    collision_mode: str = "fixed"
    discount: float = 0.995  # the agent's gamma (presets set it to ${agent.gamma})
    # Reaching an intermediate via-point (task.via_point_spacing > 0) pays this; the episode goes
    # on towards the next one. None: terminal_reward.
    via_point_reward: float | None = None
    # Added on every control step with contact when contact does not end the episode
    # (task.terminate_on_collision=false), in every mode: without it eq4_6 and eq4_7 would let the
    # robot lean on walls for free. Ten contact steps cost one collision_reward.
    contact_reward: float = -100.0


@dataclass
class PedestrianConfig:
    """Walking people: discs that the lidar sees and the robot can hit.

    ``random_walk`` (thesis): random headings and speeds held for a random time, no social rules,
    no avoidance of the robot. ``social_force``: Helbing and Molnar (1995) with circular
    potentials, each person walking to random goals. Both keep people inside the map and out of
    furniture footprints and other people.
    """

    count: int | None = None  # None: the world's default (5 in the restaurant, 0 elsewhere)
    model: str = "random_walk"
    radius: float = 0.2  # m
    speed_range: tuple[float, float] = (0.2, 0.8)  # m/s
    update_hz: float = 10.0  # Hz, rate of the pedestrian model
    mean_hold_time: float = 2.0  # s, random walk: mean time before a new heading and speed
    # Social force constants (Helbing and Molnar 1995).
    relaxation_time: float = 0.5  # s, tau
    ped_strength: float = 2.1  # m^2/s^2, V0
    ped_range: float = 0.3  # m, sigma
    obstacle_strength: float = 10.0  # m^2/s^2, U0
    obstacle_range: float = 0.2  # m, R
    fov_weight: float = 0.5  # c, weight of forces from behind (outside a 200 degree view)
    avoid_robot: bool = True  # social force: treat the robot as another person to avoid


@dataclass
class TaskConfig:
    """Start, goal and episode end."""

    goal_tolerance: float = 0.3  # m, th_d: success when the centre is this close to the goal
    goal_distance: tuple[float, float] = (1.0, math.inf)  # m, (min, max); inf: anywhere
    start_clearance: float = 0.15  # m, free space around the robot's circle at start and goal
    max_episode_steps: int = 800
    terminate_on_collision: bool = True
    # Planner in the loop (0: off): at reset, A* on the true map (walls and furniture inflated by
    # the robot's circumscribed radius) from start to goal is cut into via-points this far apart
    # along the path (m), as the navigator does on the robot; the policy observes, and the
    # distance reward measures, the current via-point, which advances when the robot comes within
    # via_point_reach. Only the last one ends the episode.
    via_point_spacing: float = 0.0
    via_point_reach: float = 0.5  # m, as navigator.reach_radius
    # The distance that the reward charges with the planner in the loop. "target": to the current
    # via-point, which jumps up by about the spacing at every switch (reward.via_point_reward pays
    # for the jump). "path": to the current via-point plus the plan's remaining straight segments
    # beyond it, the distance left along the plan, which changes by at most twice via_point_reach
    # at a switch, so no via-point reward is needed (docs/training.md).
    via_point_distance: str = "target"


@dataclass
class WorldConfig:
    """Sizes and obstacle counts of the maps (m)."""

    arena_size: tuple[float, float] = (8.0, 8.0)  # empty: interior (x, y)
    two_rooms_size: tuple[float, float] = (12.0, 6.0)  # two_rooms: interior, split along x
    door_width: float = 0.8
    # two_rooms: (min, max) m, a door width drawn per layout instead of door_width; null: fixed.
    # A training option (the held-out evaluation during training keeps door_width): a door of
    # 0.40-0.50 m is the tight passage, 0.05-0.15 m wider than the robot's circumscribed disc, that
    # the fixed 0.8 m door and uniform furniture make in under 1 % of layouts (docs/training.md).
    door_width_range: tuple[float, float] | None = None
    # two_rooms: the share of layouts drawn among the tight ones, where the only way to the goal is
    # open to the robot's circumscribed disc and shut to that disc plus tight_margin (the
    # navigator's 5 cm): the passages the deployed policies fail at, which the fixed door and
    # uniform furniture make in under 1 % of layouts. A training option (the held-out evaluation
    # during training keeps 0); drawn by rejection, at most tight_max_draws layouts per reset.
    tight_fraction: float = 0.0
    tight_margin: float = 0.05  # m
    tight_max_draws: int = 5000
    n_obstacles: int = 10  # two_rooms: re-placed each episode
    restaurant_size: tuple[float, float] = (10.0, 8.0)
    randomize_layout: bool = True  # restaurant: jitter tables and chairs each episode
    wall_thickness: float = 0.2


@dataclass
class EnvConfig:
    """Everything that defines a sacnav environment."""

    world: str = "empty"
    control_hz: float = 5.0  # Hz, policy steps per simulated second
    physics_hz: float = 60.0  # Hz, fixed physics rate; a multiple of control_hz and update_hz
    robot: RobotConfig = field(default_factory=RobotConfig)
    lidar: LidarConfig = field(default_factory=LidarConfig)
    observation: ObservationConfig = field(default_factory=ObservationConfig)
    action: ActionConfig = field(default_factory=ActionConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    pedestrians: PedestrianConfig = field(default_factory=PedestrianConfig)
    task: TaskConfig = field(default_factory=TaskConfig)
    map: WorldConfig = field(default_factory=WorldConfig)

    @property
    def substeps(self) -> int:
        """Physics steps per control step."""
        return round(self.physics_hz / self.control_hz)

    @property
    def n_pedestrians(self) -> int:
        if self.pedestrians.count is not None:
            return self.pedestrians.count
        return 5 if self.world == "restaurant" else 0

    def validate(self) -> EnvConfig:
        """Check every value; raise :class:`ConfigError` naming the first bad one."""
        _choice("world", self.world, WORLDS)
        _choice("observation.orientation", self.observation.orientation, ORIENTATIONS)
        _choice("observation.encoders", self.observation.encoders, ENCODER_SOURCES)
        _choice("observation.goal_frame", self.observation.goal_frame, GOAL_FRAMES)
        if self.observation.motion and not self.observation.lidar:
            raise ConfigError("observation.motion=true needs observation.lidar=true: the motion entries come from the "
                              "scan")
        _choice("action.mode", self.action.mode, ACTION_MODES)
        if not (isinstance(self.action.headroom, (int, float)) and 1.0 <= self.action.headroom < float("inf")):
            raise ConfigError(f"action.headroom must be a finite number >= 1 (the action box over the wheel "
                              f"speed limit), got {self.action.headroom!r}")
        if not (isinstance(self.action.slow_clearance, (int, float)) and 0.0 <= self.action.slow_clearance < 8.0):
            raise ConfigError(f"action.slow_clearance must be a clearance in m, >= 0 (0: off) and below the lidar's "
                              f"reach, got {self.action.slow_clearance!r}")
        if not (isinstance(self.action.slow_min_scale, (int, float)) and 0.0 < self.action.slow_min_scale <= 1.0):
            raise ConfigError(f"action.slow_min_scale must be in (0, 1] (the wheel-speed scale at contact), got "
                              f"{self.action.slow_min_scale!r}")
        _choice("action.slow_mode", self.action.slow_mode, SLOW_MODES)
        _choice("reward.mode", self.reward.mode, REWARD_MODES)
        _choice("reward.collision_mode", self.reward.collision_mode, COLLISION_MODES)
        check_non_negative("reward.turn_weight", self.reward.turn_weight)
        if not 0.0 < self.reward.discount < 1.0:
            raise ConfigError(f"reward.discount must be in (0, 1), got {self.reward.discount!r}")
        _choice("pedestrians.model", self.pedestrians.model, PEDESTRIAN_MODELS)
        for key in ("control_hz", "physics_hz"):
            check_positive(key, getattr(self, key))
        _multiple("physics_hz", self.physics_hz, "control_hz", self.control_hz)
        check_positive("pedestrians.update_hz", self.pedestrians.update_hz)
        _multiple("physics_hz", self.physics_hz, "pedestrians.update_hz", self.pedestrians.update_hz)
        r = self.robot
        for key in ("length", "width", "wheel_radius", "track_width", "max_wheel_speed", "mass",
                    "max_traction_force", "max_traction_torque"):
            check_positive(f"robot.{key}", getattr(r, key))
        step = r.max_speed / self.physics_hz
        if step > MAX_PHYSICS_STEP:
            raise ConfigError(
                f"robot.max_wheel_speed {r.max_wheel_speed} rad/s moves the robot {step * 1000:.0f} mm per physics "
                f"step; at most {MAX_PHYSICS_STEP * 1000:.0f} mm keeps it from tunnelling through thin "
                f"obstacles: raise physics_hz to at least {r.max_speed / MAX_PHYSICS_STEP:.0f}"
            )
        if r.slip_factor < 1.0:
            raise ConfigError(f"robot.slip_factor must be >= 1 (ICR expansion), got {r.slip_factor!r}")
        lid = self.lidar
        if lid.n_rays < 1 or lid.n_bins < 1 or lid.n_rays % lid.n_bins:
            raise ConfigError(
                f"lidar.n_rays ({lid.n_rays}) must be a positive multiple of lidar.n_bins ({lid.n_bins})"
            )
        if not 0.0 <= lid.range_min < lid.range_max:
            raise ConfigError(
                f"lidar range must satisfy 0 <= range_min < range_max, got {lid.range_min!r}, {lid.range_max!r}"
            )
        if lid.noise_std < 0:
            raise ConfigError(f"lidar.noise_std must be >= 0, got {lid.noise_std!r}")
        if not 0.0 <= lid.dropout_prob <= 1.0:
            raise ConfigError(f"lidar.dropout_prob must be in [0, 1], got {lid.dropout_prob!r}")
        if self.observation.frame_stack < 1:
            raise ConfigError(f"observation.frame_stack must be >= 1, got {self.observation.frame_stack!r}")
        p = self.pedestrians
        if p.count is not None and p.count < 0:
            raise ConfigError(f"pedestrians.count must be >= 0 or null, got {p.count!r}")
        check_positive("pedestrians.radius", p.radius)
        lo, hi = p.speed_range
        if not 0.0 <= lo <= hi:
            raise ConfigError(f"pedestrians.speed_range must be (min, max) with 0 <= min <= max, got {p.speed_range!r}")
        t = self.task
        check_positive("task.goal_tolerance", t.goal_tolerance)
        if t.max_episode_steps < 1:
            raise ConfigError(f"task.max_episode_steps must be >= 1, got {t.max_episode_steps!r}")
        if not (isinstance(t.via_point_spacing, (int, float)) and t.via_point_spacing >= 0):
            raise ConfigError(f"task.via_point_spacing must be >= 0 (0: off), got {t.via_point_spacing!r}")
        if t.via_point_spacing:
            check_positive("task.via_point_reach", t.via_point_reach)
        if t.via_point_distance not in ("target", "path"):
            raise ConfigError(f"unknown task.via_point_distance {t.via_point_distance!r}; valid choices: target, path")
        gmin, gmax = t.goal_distance
        if not 0 <= gmin <= gmax:
            raise ConfigError(f"task.goal_distance must be (min, max) with 0 <= min <= max, got {t.goal_distance!r}")
        m = self.map
        for key in ("arena_size", "two_rooms_size", "restaurant_size"):
            size = getattr(m, key)
            if len(size) != 2 or min(size) <= 1.0:
                raise ConfigError(f"map.{key} must be two sizes above 1 m, got {size!r}")
        check_positive("map.door_width", m.door_width)
        check_positive("map.wall_thickness", m.wall_thickness)
        if m.door_width_range is not None:
            lo, hi = m.door_width_range
            if not 0 < lo <= hi < min(m.two_rooms_size):
                raise ConfigError(f"map.door_width_range must be (min, max) m with 0 < min <= max < the room's "
                                  f"width {min(m.two_rooms_size)}, got {m.door_width_range!r}")
        if not 0.0 <= m.tight_fraction <= 1.0:
            raise ConfigError(f"map.tight_fraction must be in [0, 1] (0: off), got {m.tight_fraction!r}")
        if m.tight_fraction and self.world != "two_rooms":
            raise ConfigError(f"map.tight_fraction={m.tight_fraction!r} draws two_rooms layouts; world is "
                              f"{self.world!r} (set it to 0)")
        check_positive("map.tight_margin", m.tight_margin)
        if m.tight_max_draws < 1:
            raise ConfigError(f"map.tight_max_draws must be >= 1, got {m.tight_max_draws!r}")
        if m.n_obstacles < 0:
            raise ConfigError(f"map.n_obstacles must be >= 0, got {m.n_obstacles!r}")
        return self


def _choice(key: str, value: Any, valid: tuple[str, ...]) -> None:
    if value not in valid:
        raise ConfigError(f"unknown {key} {value!r}; valid choices: {', '.join(valid)}")


def check_positive(key: str, value: float) -> None:
    """:class:`ConfigError` naming ``key`` unless ``value`` is a finite number > 0."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ConfigError(f"{key} must be a positive number, got {value!r}")


def check_probability(key: str, value: float, lo: float = 0.0, hi: float = 1.0) -> None:
    """:class:`ConfigError` naming ``key`` unless ``value`` is a number strictly between ``lo`` and ``hi``."""
    if not (isinstance(value, (int, float)) and lo < value < hi):
        raise ConfigError(f"{key} must be a probability in ({lo:g}, {hi:g}), got {value!r}")


def check_non_negative(key: str, value: float) -> None:
    """:class:`ConfigError` naming ``key`` unless ``value`` is a finite number >= 0."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise ConfigError(f"{key} must be a number >= 0, got {value!r}")


def _multiple(key: str, value: float, of_key: str, of: float) -> None:
    ratio = value / of
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ConfigError(f"{key} ({value}) must be a whole multiple of {of_key} ({of})")


def from_dict(cls: type, values: Mapping[str, Any], prefix: str = "") -> Any:
    """Build dataclass ``cls`` from a (possibly OmegaConf) mapping, recursing into nested
    dataclasses; unknown keys raise :class:`ConfigError` naming them with ``prefix``."""
    return _build(cls, _plain(values), prefix)


def _build(cls: type, values: Mapping[str, Any], prefix: str) -> Any:
    """Build dataclass ``cls`` from a mapping, recursing into nested dataclasses; every value is
    checked against its field's annotation (:func:`check_type`)."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    hints = typing.get_type_hints(cls)
    kwargs: dict[str, Any] = {}
    for key, value in values.items():
        if key not in fields:
            raise ConfigError(
                f"unknown option {prefix + key!r} for {cls.__name__}; valid options: {', '.join(fields)}"
            )
        default = getattr(cls(), key)
        if dataclasses.is_dataclass(default):
            if isinstance(value, type(default)):
                kwargs[key] = value
            elif isinstance(value, Mapping):
                kwargs[key] = _build(type(default), value, f"{prefix}{key}.")
            else:
                raise ConfigError(f"option {prefix}{key} must be a mapping, got {value!r}")
            continue
        check_type(prefix + key, value, hints[key])
        as_tuple = value is not None and (isinstance(default, tuple) or _tuple_hint(hints[key]))
        kwargs[key] = tuple(value) if as_tuple else value
    return cls(**kwargs)


def _tuple_hint(hint: Any) -> bool:
    """Whether ``hint`` is a tuple or ``tuple | None`` (YAML hands tuples over as lists)."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        return any(typing.get_origin(a) is tuple for a in typing.get_args(hint))
    return typing.get_origin(hint) is tuple


def _type_name(hint: Any) -> str:
    if hint is type(None):
        return "null"
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        return " or ".join(_type_name(h) for h in typing.get_args(hint))
    origin = typing.get_origin(hint)
    if origin is not None:
        args = ", ".join(_type_name(a) for a in typing.get_args(hint) if a is not Ellipsis)
        return f"{origin.__name__}[{args}]"
    return getattr(hint, "__name__", str(hint))


def _matches(value: Any, hint: Any) -> bool:
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any:
        return True
    if hint is type(None):
        return value is None
    if origin in (typing.Union, types.UnionType):
        return any(_matches(value, h) for h in args)
    if hint is bool:
        return isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if hint is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if hint is str:
        return isinstance(value, str)
    if origin in (tuple, list):
        if not isinstance(value, (tuple, list)):
            return False
        if origin is tuple and args and Ellipsis not in args:
            return len(value) == len(args) and all(_matches(v, h) for v, h in zip(value, args, strict=True))
        return all(_matches(v, args[0]) for v in value) if args else True
    if origin is dict or hint is dict:
        return isinstance(value, Mapping)
    return True  # annotations this check does not know are left to the dataclass's own validation


def check_type(key: str, value: Any, hint: Any) -> None:
    """:class:`ConfigError` naming ``key`` and the expected type unless ``value`` fits ``hint``
    (a field annotation: int, float (ints accepted), str, bool, tuples, lists, ``X | None``)."""
    if not _matches(value, hint):
        raise ConfigError(f"{key} must be {_type_name(hint)}, got {value!r} ({type(value).__name__})")


def env_config_from_dict(values: Mapping[str, Any] | None = None, **overrides: Any) -> EnvConfig:
    """Make a validated :class:`EnvConfig` from nested mappings (YAML, OmegaConf or kwargs).

    ``overrides`` are merged over ``values`` one level deep for nested groups, so
    ``env_config_from_dict(cfg, reward={"mode": "eq4_6"})`` keeps the other reward options.
    """
    merged: dict[str, Any] = {k: _plain(v) for k, v in dict(values or {}).items()}
    for key, value in overrides.items():
        value = _plain(value)
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = {**merged[key], **value}
        else:
            merged[key] = value
    return _build(EnvConfig, merged, "").validate()


def plain_dict(cfg: Any) -> dict[str, Any]:
    """A composed Hydra / OmegaConf config (or any mapping) as a plain, resolved dict."""
    value = _plain(cfg)
    if not isinstance(value, Mapping):
        raise ConfigError(f"expected a mapping of options, got {type(value).__name__}")
    return dict(value)


def _plain(value: Any) -> Any:
    """Turn OmegaConf containers into plain Python, leave everything else alone."""
    from omegaconf import DictConfig, ListConfig, OmegaConf

    if isinstance(value, (DictConfig, ListConfig)):
        return OmegaConf.to_container(value, resolve=True)
    return value
