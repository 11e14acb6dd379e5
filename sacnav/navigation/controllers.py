"""The controllers compared by ``python -m sacnav.evaluate``, behind one interface.

A :class:`Controller` gets a :class:`~sacnav.navigation.state.NavState` each control step (pose,
previous wheel command, scan, goal) and returns the (left, right) wheel speeds in rad/s. None of
them sees the map or the people directly: the planners build their map from the scan.

- ``sac``: the trained policy alone, its goal the final goal.
- ``sac_astar``: the thesis's approach: :class:`~sacnav.navigation.navigator.ViaPointNavigator`
  hands the policy the current via-point as its goal.
- ``sac_astar_shield``: ``sac_astar`` with a safety filter
  (:class:`~sacnav.navigation.shield.SafetyShield`): the least change to the policy's wheel
  command that keeps the robot clear of the current scan for a second. A hybrid, reported apart.
  Either SAC controller with a navigator can also take a recovery
  (:class:`~sacnav.navigation.recovery.RecoveryConfig`, off by default): when the path left to the
  goal stops shrinking, DWA drives for a few seconds, or (``recovery.fallback=sample``) the policy
  drives them with actions drawn from its own Gaussian (``fallback_steps`` counts those steps).
  Any SAC controller can also let the policy's own critics choose among actions drawn from its
  Gaussian (:class:`~sacnav.navigation.selection.CriticSelection`, ``selection.candidates``, off
  by default; ``critic_picks`` counts the steps where a drawn action won).
- ``dwa_astar``: the same A* and via-points with a Dynamic Window Approach local controller that
  avoids the obstacles in the current scan.
- ``dwa_astar_shield``: ``dwa_astar`` behind the same safety filter (``shield.*``), so that what
  the filter adds (its prediction of people) can be told from what the policy adds.
- ``pure_pursuit_astar``: the same A* followed by pure pursuit, which ignores anything not yet in
  the map: the lower bound.
"""

from __future__ import annotations

import hashlib
from abc import ABC, abstractmethod

import numpy as np

from sacnav.config import ConfigError, EnvConfig, RobotConfig
from sacnav.envs.observation import ObservationBuilder
from sacnav.navigation.navigator import NavigatorConfig, ViaPointNavigator
from sacnav.navigation.recovery import ProgressMonitor, RecoveryConfig
from sacnav.navigation.selection import CriticSelection, SelectionConfig, load_critic, require_gaussian
from sacnav.navigation.shield import SafetyShield, ShieldConfig
from sacnav.navigation.state import NavState, ScanGeometry
from sacnav.planning import DWAConfig, DWAController, PurePursuit, PurePursuitConfig, scan_to_points
from sacnav.policy import Policy, sample_action
from sacnav.sim.kinematics import action_to_wheels, command_to_wheels
from sacnav.sim.speed_limit import SpeedLimit

CONTROLLERS = ("sac", "sac_astar", "sac_astar_shield", "dwa_astar", "dwa_astar_shield", "pure_pursuit_astar")
SAC_CONTROLLERS = ("sac", "sac_astar", "sac_astar_shield")
RECOVERY_CONTROLLERS = ("sac_astar", "sac_astar_shield")  # those a recovery (recovery.*) applies to


class Controller(ABC):
    """Observation/world state in, wheel speeds (left, right) in rad/s out."""

    name: str
    navigator: ViaPointNavigator | None = None

    @property
    def interventions(self) -> int:
        """Steps of this episode where a safety shield changed the command (none here)."""
        return 0

    @property
    def fallback_steps(self) -> int:
        """Steps of this episode driven by a recovery controller instead (none here)."""
        return 0

    @property
    def critic_picks(self) -> int:
        """Steps of this episode where the critics chose a drawn action over the mean (none here)."""
        return 0

    @abstractmethod
    def reset(self, state: NavState) -> None:
        """Start an episode from ``state``."""

    @abstractmethod
    def act(self, state: NavState) -> np.ndarray:
        """Wheel speeds (left, right), rad/s, for this step."""

    def _target(self, state: NavState, first: bool) -> np.ndarray:
        if self.navigator is None:
            return np.asarray(state.goal, np.float64)
        if first:
            return self.navigator.reset(state.pose, state.goal, state.ranges, state.time)
        return self.navigator.update(state.pose, state.ranges, state.time)


class SACController(Controller):
    """A trained policy; with a navigator its goal is the current via-point.

    The observation is built by the env's own :class:`~sacnav.envs.observation.ObservationBuilder`
    with the policy's observation and lidar settings, from the state's pose, the previous wheel
    command (the thesis's encoder stand-in) and the scan, so with the final goal it is exactly what
    the policy saw in training.

    With a ``recovery`` (a progress monitor and a DWA on the navigator's path), the steps the
    monitor calls stuck are driven by the DWA; the policy's observation stack still takes every
    step, so it resumes from what the robot actually did. With a monitor and no DWA (``None``), the
    policy drives those steps itself with actions sampled from its Gaussian, from a generator
    seeded by the episode's start (pose and goal) and ``sample_seed``, so a test-set episode draws
    the same actions in any order and in any worker.

    With a ``selection``, the policy's command each step (outside a handover) is the one its critics
    choose among its mean and actions drawn from its Gaussian, from a generator seeded the same way
    by the selection's own seed.
    """

    def __init__(self, policy: Policy, navigator: ViaPointNavigator | None = None,
                 shield: SafetyShield | None = None,
                 recovery: tuple[ProgressMonitor, DWAController | None] | None = None, sample_seed: int = 0,
                 selection: CriticSelection | None = None):
        if policy.env_config is None:
            raise ConfigError(f"checkpoint {policy.path} was trained on a Gymnasium env, not a sacnav world")
        if shield is not None and navigator is None:
            raise ConfigError("the safety shield is built for sac_astar (a policy with A* via-points)")
        if recovery is not None and navigator is None:
            raise ConfigError("the recovery follows the A* path: it needs sac_astar or sac_astar_shield, not sac")
        if recovery is not None and recovery[1] is None:
            require_gaussian(policy, "recovery.fallback=sample")
        self.sample_seed = sample_seed
        self._rng = np.random.default_rng(sample_seed)
        cfg = policy.env_config
        self.name = "sac" if navigator is None else "sac_astar_shield" if shield is not None else "sac_astar"
        self.policy, self.navigator, self.shield, self.recovery = policy, navigator, shield, recovery
        self.selection = selection
        limit = cfg.robot.max_wheel_speed
        self.observations = ObservationBuilder.from_env_config(cfg)
        if self.observations.size != policy.obs_dim:
            raise ConfigError(f"the policy takes {policy.obs_dim} inputs but its observation config gives "
                              f"{self.observations.size}")
        if cfg.observation.encoders != "previous_action":
            raise ConfigError("SAC controllers need a policy trained with observation.encoders=previous_action "
                              f"(the planner passes the previous command), got {cfg.observation.encoders!r}")
        self.action_mode, self.limit = cfg.action.mode, limit
        self.robot = cfg.robot
        self.scan = ScanGeometry.of(cfg.lidar)
        # The policy's own actuation (action.slow_clearance), as in its training env.
        self.speed_limit = SpeedLimit(cfg.action, cfg.robot, self.scan.angles)

    def _frame(self, state: NavState, target: np.ndarray) -> np.ndarray:
        return self.observations.frame(state.pose, target, state.wheels, state.ranges, time=float(state.time))

    @property
    def interventions(self) -> int:
        """Steps of this episode where the shield changed the policy's command (0 without one)."""
        return self.shield.interventions if self.shield is not None else 0

    @property
    def fallback_steps(self) -> int:
        """Steps of this episode driven by the recovery, DWA or sampled (0 without one)."""
        return self.recovery[0].fallback_steps if self.recovery is not None else 0

    @property
    def critic_picks(self) -> int:
        """Steps of this episode where the critics chose a drawn action over the mean (0 without a selection)."""
        return self.selection.picks if self.selection is not None else 0

    def reset(self, state: NavState) -> None:
        self.observations.reset(self._frame(state, self._target(state, first=True)))
        if self.shield is not None:
            self.shield.reset()
        if self.recovery is not None:
            assert self.navigator is not None
            self.recovery[0].reset(self.navigator.remaining_length(state.pose), self.navigator.paths_found)
            if self.recovery[1] is None:  # sampled handovers: draws fixed by the episode's start
                self._rng = episode_generator(self.sample_seed, state)
        if self.selection is not None:
            self.selection.reset(episode_generator(self.selection.config.seed, state))
        self._started = True

    def act(self, state: NavState) -> np.ndarray:
        if not self._started:
            self.observations.push(self._frame(state, self._target(state, first=False)))
        self._started = False
        if self.recovery is not None:
            assert self.navigator is not None
            monitor, dwa = self.recovery
            if monitor.step(self.navigator.remaining_length(state.pose), self.navigator.paths_found):
                if dwa is None:  # the policy's own exploration, as in training: still its command
                    action = sample_action(self.policy, self.observations.observation(), self._rng)
                    wheels = self.speed_limit(action_to_wheels(action, self.action_mode, self.limit), state.ranges)
                    return wheels if self.shield is None else self.shield.filter(state, wheels)
                wheels = _dwa_wheels(dwa, self.navigator, state, self.robot, self.scan)
                return wheels if self.shield is None else self.shield.filter(state, wheels, count=False)
        chooser = self.policy if self.selection is None else self.selection
        action = chooser(self.observations.observation())
        wheels = self.speed_limit(action_to_wheels(action, self.action_mode, self.limit), state.ranges)
        # The observation's encoder stand-in is the command actually sent (state.wheels), so the
        # policy sees what the shield did, as it would on the robot.
        return wheels if self.shield is None else self.shield.filter(state, wheels)


class LocalPlannerController(Controller):
    """A* via-points followed by a classic local controller (DWA or pure pursuit)."""

    navigator: ViaPointNavigator

    def __init__(self, name: str, navigator: ViaPointNavigator, robot: RobotConfig, scan: ScanGeometry,
                 local: DWAController | PurePursuit, shield: SafetyShield | None = None):
        self.name, self.navigator, self.robot, self.scan, self.local = name, navigator, robot, scan, local
        self.shield = shield

    @property
    def interventions(self) -> int:
        """Steps of this episode where the safety filter changed the local controller's command."""
        return self.shield.interventions if self.shield is not None else 0

    def reset(self, state: NavState) -> None:
        self._target(state, first=True)
        if self.shield is not None:
            self.shield.reset()
        self._started = True

    def act(self, state: NavState) -> np.ndarray:
        if not self._started:
            self._target(state, first=False)
        self._started = False
        if isinstance(self.local, DWAController):
            wheels = _dwa_wheels(self.local, self.navigator, state, self.robot, self.scan)
            return wheels if self.shield is None else self.shield.filter(state, wheels)
        v, omega = self.local.compute(state.pose, self.navigator.remaining_path(state.pose))
        return np.array(command_to_wheels(v, omega, self.robot), dtype=np.float64)


def episode_generator(seed: int, state: NavState) -> np.random.Generator:
    """A generator fixed by ``seed`` and the episode's start (pose and goal of ``state``): the same
    draws for a test-set episode whatever ran before it and in whichever worker."""
    start = np.concatenate([np.asarray(state.pose, np.float64), np.asarray(state.goal, np.float64)])
    digest = hashlib.blake2b(start.tobytes(), digest_size=8).digest()
    return np.random.default_rng([seed, int.from_bytes(digest, "little")])


def _dwa_wheels(dwa: DWAController, navigator: ViaPointNavigator, state: NavState, robot: RobotConfig,
                scan: ScanGeometry) -> np.ndarray:
    """DWA's wheel speeds (left, right) rad/s along the navigator's path, avoiding the current scan."""
    points = scan_to_points(state.pose, state.ranges, scan.angles, scan.range_max)
    v, omega = dwa.compute(state.pose, state.velocity, navigator.remaining_path(state.pose), points)
    return np.array(command_to_wheels(v, omega, robot), dtype=np.float64)


def make_controller(name: str, env_config: EnvConfig, policy: Policy | None = None,
                    navigator: NavigatorConfig | None = None, dwa: DWAConfig | None = None,
                    pure_pursuit: PurePursuitConfig | None = None, shield: ShieldConfig | None = None,
                    recovery: RecoveryConfig | None = None, selection: SelectionConfig | None = None) -> Controller:
    """The controller called ``name`` (one of :data:`CONTROLLERS`) for the env described by
    ``env_config``; SAC controllers need ``policy``. An enabled ``recovery`` applies to
    ``sac_astar`` and ``sac_astar_shield`` (with ``dwa`` as its fallback), never to the others;
    an enabled ``selection`` to every SAC controller, its critics read from ``selection.critic``
    or else the policy's own file (a ``.pt`` checkpoint)."""
    if name not in CONTROLLERS:
        raise ConfigError(f"unknown controller {name!r}; valid choices: {', '.join(CONTROLLERS)}")
    if recovery is not None:
        recovery.validate()  # before .enabled is read: a bad patience must not turn it off silently
    if selection is not None:
        selection.validate()
    robot, lidar = env_config.robot, env_config.lidar
    scan = ScanGeometry.of(lidar)
    nav = None if name == "sac" else ViaPointNavigator(navigator or NavigatorConfig(), robot, scan)
    if name in SAC_CONTROLLERS:
        if policy is None:
            raise ConfigError(f"controller {name!r} needs a trained policy: pass checkpoint=PATH")
        safety = SafetyShield(shield or ShieldConfig(), robot, scan) if name == "sac_astar_shield" else None
        dt = 1.0 / env_config.control_hz
        rescue = None
        if recovery is not None and recovery.enabled and name in RECOVERY_CONTROLLERS:
            fallback = DWAController(dwa or DWAConfig(), robot, dt) if recovery.fallback == "dwa" else None
            rescue = (ProgressMonitor(recovery, dt), fallback)
        chooser = None
        if selection is not None and selection.enabled:
            # Before the critics are read: an ensemble's joined path is no file.
            require_gaussian(policy, f"selection.candidates={selection.candidates}")
            source = selection.critic or policy.path
            if source is None:
                raise ConfigError("selection.critic=PATH is needed: the policy was not loaded from a file")
            chooser = CriticSelection(selection, policy, load_critic(source))
        return SACController(policy, nav, safety, rescue, sample_seed=recovery.seed if recovery is not None else 0,
                             selection=chooser)
    assert nav is not None  # only "sac" has none
    if name in ("dwa_astar", "dwa_astar_shield"):
        safety = SafetyShield(shield or ShieldConfig(), robot, scan) if name == "dwa_astar_shield" else None
        return LocalPlannerController(name, nav, robot, scan, DWAController(dwa or DWAConfig(), robot,
                                                                           1.0 / env_config.control_hz), safety)
    return LocalPlannerController(name, nav, robot, scan, PurePursuit(pure_pursuit or PurePursuitConfig(), robot))
