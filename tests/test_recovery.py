"""The progress monitor behind the recovery of sac_astar(_shield), step by step."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

from sacnav.config import ConfigError, RobotConfig
from sacnav.navigation.controllers import make_controller
from sacnav.navigation.navigator import NavigatorConfig, ViaPointNavigator
from sacnav.navigation.recovery import ProgressMonitor, RecoveryConfig
from sacnav.navigation.state import NavState, ScanGeometry

ROOT = Path(__file__).resolve().parents[1]


def drive(monitor: ProgressMonitor, lengths) -> list[bool]:
    return [monitor.step(length) for length in lengths]


def test_steady_progress_never_hands_over():
    # 5 Hz, 2 s patience: 0.1 m per step is a 0.5 m drop every 5 steps, well inside 10 steps.
    monitor = ProgressMonitor(RecoveryConfig(patience=2.0, min_progress=0.5, handover=1.0), dt=0.2)
    monitor.reset(10.0)
    assert not any(drive(monitor, 10.0 - 0.1 * np.arange(1, 90)))
    assert monitor.fallback_steps == 0


def test_a_stall_hands_over_after_patience_for_handover_then_gives_back():
    # patience 2 s = 10 steps at 5 Hz, handover 1 s = 5 steps.
    monitor = ProgressMonitor(RecoveryConfig(patience=2.0, min_progress=0.5, handover=1.0), dt=0.2)
    monitor.reset(6.0)
    # The first step is the reset's own moment (t = 0); the next 9 (to t = 1.8 s) stay the policy's.
    stalled = drive(monitor, [6.0] * 10)
    assert not any(stalled)
    assert drive(monitor, [6.0] * 5) == [True] * 5  # at t = 2 s it is stuck; 5 steps of fallback
    assert monitor.fallback_steps == 5
    # The policy drives again with a fresh allowance from where the handover left the robot.
    assert not any(drive(monitor, [5.9] * 9))
    assert drive(monitor, [5.9]) == [True]
    monitor.reset(6.0)
    assert monitor.fallback_steps == 0


def test_progress_just_short_of_min_progress_does_not_count():
    monitor = ProgressMonitor(RecoveryConfig(patience=1.0, min_progress=0.5, handover=0.2), dt=0.2)
    monitor.reset(4.0)
    # 0.49 m less, then 0.51 m less than the start: only the second resets the clock.
    assert drive(monitor, [3.51, 3.51, 3.51, 3.51, 3.49]) == [False] * 5
    assert drive(monitor, [3.49] * 4) == [False] * 4
    assert drive(monitor, [3.49]) == [True]


def test_a_detour_that_lengthens_the_path_is_not_progress():
    monitor = ProgressMonitor(RecoveryConfig(patience=0.6, min_progress=0.5, handover=0.2), dt=0.2)
    monitor.reset(5.0)
    assert drive(monitor, [5.5, 6.0, 6.5, 7.0]) == [False, False, False, True]


@pytest.mark.parametrize("key,value", [("patience", -1.0), ("min_progress", 0.0), ("handover", -0.1),
                                       ("fallback", "classic"), ("seed", -1), ("seed", 1.5)])
def test_bad_values_name_the_key(key, value):
    with pytest.raises(ConfigError, match=f"recovery.{key}"):
        RecoveryConfig(**{key: value}).validate()


def test_off_by_default():
    assert not RecoveryConfig().enabled


def test_remaining_length_follows_the_path_not_the_straight_line():
    robot = RobotConfig()
    scan = ScanGeometry.uniform(36, 0.12, 8.0)
    nav = ViaPointNavigator(NavigatorConfig(), robot, scan)
    nav.reset(np.zeros(3), np.array([2.0, 0.0]), np.full(36, 8.0))
    nav._take_path(np.array([[0.0, 0.0], [0.0, 3.0], [2.0, 3.0], [2.0, 0.0]]))  # a U, 8 m long
    assert nav.remaining_length(np.zeros(3)) == pytest.approx(8.0)
    # 0.5 m off the first leg, halfway up it: 0.5 back to the path, then 1.5 + 2 + 3 along it.
    assert nav.remaining_length(np.array([0.5, 1.5, 0.0])) == pytest.approx(7.0)


def test_remaining_length_does_not_jump_to_a_leg_that_folds_back():
    """Round a wall end the path comes back 0.6 m from where it left: a robot nudged 0.31 m sideways
    near the start is nearer the return leg, but has made no progress along the path."""
    nav = ViaPointNavigator(NavigatorConfig(), RobotConfig(), ScanGeometry.uniform(36, 0.12, 8.0))
    nav.reset(np.zeros(3), np.array([0.6, 0.0]), np.full(36, 8.0))
    nav._take_path(np.array([[0.0, 0.0], [0.0, 3.0], [0.6, 3.0], [0.6, 0.0]]))  # a hairpin, 6.6 m
    assert nav.remaining_length(np.array([0.29, 0.1, 0.0])) == pytest.approx(6.6 - 0.1 + 0.29)
    assert nav.remaining_length(np.array([0.31, 0.1, 0.0])) == pytest.approx(6.6 - 0.1 + 0.31)
    # Driven up the first leg and round the end, progress is read along the path as it goes.
    for y in np.arange(0.5, 3.0, 0.5):
        assert nav.remaining_length(np.array([0.0, y, 0.0])) == pytest.approx(6.6 - y)
    assert nav.remaining_length(np.array([0.3, 3.0, 0.0])) == pytest.approx(3.3)
    assert nav.remaining_length(np.array([0.6, 1.0, 0.0])) == pytest.approx(1.0)


def drive_episode(env, controller, steps: int) -> list[np.ndarray]:
    """The wheel commands ``controller`` sends over the first ``steps`` of seed 3's episode."""
    _, info = env.reset(seed=3)
    state = NavState(info["robot_pose"], np.zeros(2), np.zeros(2), env.ranges.copy(), info["goal"])
    controller.reset(state)
    sent = []
    for _ in range(steps):
        wheels = controller.act(state)
        sent.append(wheels)
        _, _, terminated, truncated, info = env.step(wheels.astype(np.float32))
        state = NavState(info["robot_pose"], env.wheels.copy(), np.zeros(2), env.ranges.copy(), info["goal"])
        assert not (terminated or truncated)
    return sent


def test_the_recovery_drives_dwa_when_the_policy_stalls():
    """With a policy that never moves (a stall by construction), sac_astar with a recovery sends
    DWA's command once patience has run out (at t = patience, the step after the reset's being
    t = 0), and counts it; without one the robot stays still; a reset in the middle of the
    handover gives the next step back to the policy."""
    from sacnav.envs import SkidSteerNavEnv
    from sacnav.policy import load_policy

    policy = load_policy(ROOT / "policies" / "thesis_5hz_two_rooms.npz")
    cfg = policy.env_config
    env = SkidSteerNavEnv(config=dataclasses.replace(cfg, action=dataclasses.replace(cfg.action, mode="decoupled")))
    rescue = RecoveryConfig(patience=1.0, min_progress=0.5, handover=1.0)
    with pytest.raises(ConfigError, match="recovery"):
        from sacnav.navigation.controllers import SACController
        from sacnav.planning import DWAConfig, DWAController

        SACController(policy, None, None, (ProgressMonitor(rescue, 0.2), DWAController(DWAConfig(), cfg.robot, 0.2)))
    patience = round(rescue.patience * cfg.control_hz)

    def run(controller, steps: int) -> list[np.ndarray]:
        controller.policy = lambda obs: np.zeros(2, np.float32)  # (A1, A2) = 0: both wheels still
        return drive_episode(env, controller, steps)

    controller = make_controller("sac_astar", cfg, policy, recovery=rescue)
    sent = run(controller, patience + 3)
    assert all(np.array_equal(w, [0.0, 0.0]) for w in sent[:patience])  # t = 0 to 0.8 s
    assert controller.fallback_steps == 3
    assert any(np.abs(w).max() > 0 for w in sent[patience:])  # DWA moves the robot
    # Reset mid-handover: a new episode starts with the policy and a count of 0.
    assert np.array_equal(run(controller, 1)[0], [0.0, 0.0]) and controller.fallback_steps == 0
    without = make_controller("sac_astar", cfg, policy)
    assert all(np.array_equal(w, [0.0, 0.0]) for w in run(without, patience + 3))
    assert without.fallback_steps == 0


@pytest.mark.parametrize("preset,claim,controller", [
    ("hybrid", "bench_thesis_hybrid_via05", "sac_astar_shield"),
    ("hybrid_static", "bench_thesis_shield_recovery_via05", "sac_astar_shield"),
    ("plain_two_rooms", "bench_smooth_select_via05_mapped", "sac_astar"),
    ("hybrid_two_rooms", "bench_smooth_select_hybrid_via05_mapped", "sac_astar_shield")])
def test_the_deployment_presets_compose_into_the_benchmarked_options(preset, claim, controller):
    """+deploy=<preset> sets exactly what its benchmark claim passes as overrides, and leaves the
    rest of the filter and the recovery at their defaults."""
    from hydra import compose, initialize_config_dir

    from sacnav.cliargs import UsageError
    from sacnav.conf_store import register_configs
    from sacnav.evaluate import config_from_hydra
    from sacnav.navigation.evaluation import EvaluateConfig, deploy_preset
    from sacnav.study.spec import load_study

    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="evaluate", overrides=[f"+deploy={preset}", "checkpoint=x.npz"])
    config, env_raw = config_from_hydra(cfg)
    config.validate()
    assert config.controller == [controller] and env_raw["world"] == "two_rooms"
    spec = load_study("navigator", ROOT / "conf").claims[claim]
    expected = {"navigator.via_spacing": 0.5, "navigator.reach_radius": 0.25}
    for override in [*spec.overrides, *spec.controller_overrides]:
        key, value = override.split("=")
        if key not in ("env", "episodes"):
            parsed = yaml.safe_load(value)  # numbers, true, and lists such as navigator.bounds
            expected[key] = tuple(float(v) for v in parsed) if isinstance(parsed, list) else parsed
    default = EvaluateConfig()
    for section in ("navigator", "shield", "recovery"):
        for name, value in vars(getattr(config, section)).items():
            want = expected.get(f"{section}.{name}", getattr(getattr(default, section), name))
            assert (tuple(value) if isinstance(value, list) else value) == want, f"{section}.{name}"
    # The benchmark scripts read the preset without Hydra (deploy_preset): the same options.
    read = deploy_preset(preset)
    assert read.controller == controller
    for section in ("navigator", "dwa", "shield", "recovery"):
        assert getattr(read, section) == getattr(config, section), section
    with pytest.raises(ConfigError, match=r"unknown deploy preset 'hybird'; valid choices: hybrid, hybrid_static, "
                                          r"hybrid_two_rooms, plain_two_rooms"):
        deploy_preset("hybird")
    # Overrides over the preset, as a script's --set passes them; bad ones name the key.
    berth = deploy_preset(preset, ["shield.moving_margin=0.45", "recovery.patience=4"])
    assert berth.shield == dataclasses.replace(read.shield, moving_margin=0.45)
    assert berth.recovery.patience == 4.0 and berth.navigator == read.navigator
    with pytest.raises(UsageError, match=r"'shield.moving_margin' is not of the form key=value"):
        deploy_preset(preset, ["shield.moving_margin"])
    with pytest.raises(ConfigError, match=r"unknown option 'deploy.shield.berth'"):
        deploy_preset(preset, ["shield.berth=0.4"])
    with pytest.raises(ConfigError, match=r"shield\.moving_margin"):
        deploy_preset(preset, ["shield.moving_margin=-1"])


def test_make_controller_refuses_a_bad_recovery_instead_of_turning_it_off():
    from sacnav.policy import load_policy

    policy = load_policy(ROOT / "policies" / "thesis_5hz_two_rooms.npz")
    with pytest.raises(ConfigError, match=r"recovery\.patience"):
        make_controller("sac_astar", policy.env_config, policy, recovery=RecoveryConfig(patience=-1.0))


def test_the_sample_fallback_lets_a_parked_policy_drive_itself_out():
    """A policy whose mean command is zero everywhere (a park by construction) but whose Gaussian
    is the shipped policy's: sac_astar with recovery.fallback=sample stays still for patience, then
    sends the policy's sampled commands, the same ones each time the episode is replayed, other
    ones with another recovery.seed."""
    from sacnav.envs import SkidSteerNavEnv
    from sacnav.policy import load_policy

    policy = load_policy(ROOT / "policies" / "thesis_5hz_two_rooms.npz")
    w, b = policy.head
    policy.head = (np.concatenate([np.zeros_like(w[:2]), w[2:]]), np.concatenate([np.zeros(2, b.dtype), b[2:]]))
    cfg = policy.env_config
    env = SkidSteerNavEnv(config=dataclasses.replace(cfg, action=dataclasses.replace(cfg.action, mode="decoupled")))
    rescue = RecoveryConfig(patience=1.0, min_progress=0.5, handover=1.0, fallback="sample")
    patience = round(rescue.patience * cfg.control_hz)

    def run(controller, steps: int) -> list[np.ndarray]:
        return drive_episode(env, controller, steps)

    controller = make_controller("sac_astar", cfg, policy, recovery=rescue)
    sent = run(controller, patience + 3)
    assert all(np.allclose(w, 0.0, atol=1e-6) for w in sent[:patience])
    assert controller.fallback_steps == 3 and all(np.abs(w).max() > 1e-3 for w in sent[patience:])
    again = run(controller, patience + 3)
    assert all(np.array_equal(x, y) for x, y in zip(sent, again, strict=True))
    other = run(make_controller("sac_astar", cfg, policy, recovery=dataclasses.replace(rescue, seed=1)), patience + 3)
    assert not np.allclose(other[patience], sent[patience])
