"""The progress monitor behind the recovery of sac_astar(_shield), step by step."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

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
    stalled = drive(monitor, [6.0] * 9)
    assert not any(stalled)  # 9 steps without progress: still the policy's
    assert drive(monitor, [6.0] * 5) == [True] * 5  # the 10th calls it stuck; 5 steps of fallback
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
    assert drive(monitor, [5.5, 6.0, 6.5]) == [False, False, True]


@pytest.mark.parametrize("key,value", [("patience", -1.0), ("min_progress", 0.0), ("handover", -0.1)])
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


def test_the_recovery_drives_dwa_when_the_policy_stalls():
    """With a policy that never moves (a stall by construction), sac_astar with a recovery sends
    DWA's command once patience has run out, and counts it; without one it never does."""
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
    controller = make_controller("sac_astar", cfg, policy, recovery=rescue)
    controller.policy = lambda obs: np.zeros(2, np.float32)  # (A1, A2) = 0: both wheels still
    _, info = env.reset(seed=3)
    state = NavState(info["robot_pose"], np.zeros(2), np.zeros(2), env.ranges.copy(), info["goal"])
    controller.reset(state)
    patience = round(rescue.patience * cfg.control_hz)
    sent = []
    for _ in range(patience + 3):
        wheels = controller.act(state)
        sent.append(wheels)
        _, _, terminated, truncated, info = env.step(wheels.astype(np.float32))
        state = NavState(info["robot_pose"], env.wheels.copy(), np.zeros(2), env.ranges.copy(), info["goal"])
        assert not (terminated or truncated)
    assert all(np.array_equal(w, [0.0, 0.0]) for w in sent[: patience - 1])
    assert controller.fallback_steps == 4
    assert any(np.abs(w).max() > 0 for w in sent[patience - 1:])  # DWA moves the robot
    assert make_controller("sac_astar", cfg, policy).fallback_steps == 0


@pytest.mark.parametrize("preset,claim", [("hybrid", "bench_thesis_hybrid_via05"),
                                          ("hybrid_static", "bench_thesis_shield_recovery_via05")])
def test_the_deployment_presets_compose_into_the_benchmarked_options(preset, claim):
    """+deploy=<preset> sets exactly what its benchmark claim passes as overrides, and leaves the
    rest of the filter and the recovery at their defaults."""
    from hydra import compose, initialize_config_dir

    from sacnav.conf_store import register_configs
    from sacnav.evaluate import config_from_hydra
    from sacnav.navigation.evaluation import EvaluateConfig
    from sacnav.study.spec import load_study

    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="evaluate", overrides=[f"+deploy={preset}", "checkpoint=x.npz"])
    config, env_raw = config_from_hydra(cfg)
    config.validate()
    assert config.controller == ["sac_astar_shield"] and env_raw["world"] == "two_rooms"
    spec = load_study("navigator", ROOT / "conf").claims[claim]
    expected = {"navigator.via_spacing": 0.5, "navigator.reach_radius": 0.25}
    for override in [*spec.overrides, *spec.controller_overrides]:
        key, value = override.split("=")
        if key not in ("env", "episodes"):
            expected[key] = True if value == "true" else float(value)
    default = EvaluateConfig()
    for section in ("navigator", "shield", "recovery"):
        for name, value in vars(getattr(config, section)).items():
            want = expected.get(f"{section}.{name}", getattr(getattr(default, section), name))
            assert value == want, f"{section}.{name}"
