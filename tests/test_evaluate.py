"""The navigation benchmark: controllers, test sets, and the evaluation CLI end to end."""

import csv
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from sacnav.conf_store import register_configs
from sacnav.config import ConfigError, env_config_from_dict
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.navigation.controllers import CONTROLLERS, Controller, SACController, make_controller
from sacnav.navigation.evaluation import EvaluateConfig, evaluate, run_episode
from sacnav.navigation.scenarios import EpisodeSpec, long_range_pair, make_test_set, reference_length
from sacnav.navigation.shield import SafetyShield, ShieldConfig
from sacnav.navigation.state import NavState
from sacnav.policy import load_policy
from sacnav.training import Workspace, run_config_from_hydra
from sacnav.training.checkpoint import CheckpointError

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory) -> Path:
    """A tiny SAC trained for a few steps on two_rooms with the thesis observation."""
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[
            "+experiment=action_freq_5hz", "agent.hidden=[16,16]", "agent.learning_starts=40", "agent.batch_size=16",
            "agent.buffer_size=400", "total_steps=80", "eval.episodes=1", "logging.progress=false",
            "logging.tensorboard=false", "threads=1", "env.task.max_episode_steps=40"])
    run = tmp_path_factory.mktemp("run")
    Workspace(run_config_from_hydra(cfg), run).train()
    return run / "checkpoints" / "last.pt"


def test_sac_controller_builds_the_env_observation(checkpoint):
    """With the final goal, the controller's own observation is exactly the env's."""
    policy = load_policy(checkpoint)
    env = SkidSteerNavEnv(config=policy.env_config)
    controller = SACController(policy)
    obs, info = env.reset(seed=3)
    state = NavState(info["robot_pose"], np.zeros(2), np.zeros(2), env.ranges.copy(), info["goal"])
    controller.reset(state)
    for _ in range(15):
        wheels = controller.act(state)
        np.testing.assert_array_equal(controller.observations.observation(), obs)
        obs, _, terminated, truncated, info = env.step(policy(obs))
        # The env's coupled mapping and the controller's agree on the wheel speeds.
        np.testing.assert_allclose(env.wheels, wheels)
        state = NavState(info["robot_pose"], env.wheels.copy(), np.zeros(2), env.ranges.copy(), info["goal"])
        if terminated or truncated:
            break


def test_sac_controller_builds_the_env_observation_with_motion_and_headroom(tmp_path):
    """The same with people's closing speeds in the observation (their tracker runs on the
    state's scan and time) and a wider action box, in the restaurant."""
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[
            "+experiment=nav_restaurant_motion", "env.action.headroom=1.5", "agent.hidden=[16,16]",
            "agent.learning_starts=40", "agent.batch_size=16", "agent.buffer_size=400", "total_steps=60",
            "eval.episodes=1", "eval.every=0", "logging.progress=false", "logging.tensorboard=false", "threads=1",
            "env.task.max_episode_steps=30"])
    Workspace(run_config_from_hydra(cfg), tmp_path).train()
    policy = load_policy(tmp_path / "checkpoints" / "last.pt")
    assert policy.env_config.observation.motion and policy.action_high.tolist() == [7.5, 7.5]
    env = SkidSteerNavEnv(config=policy.env_config)
    controller = SACController(policy)
    obs, info = env.reset(seed=2)
    state = NavState(info["robot_pose"], np.zeros(2), np.zeros(2), env.ranges.copy(), info["goal"], info["time"])
    controller.reset(state)
    n = env.observations.frame_size
    seen = 0
    for _ in range(25):
        wheels = controller.act(state)
        np.testing.assert_array_equal(controller.observations.observation(), obs)
        seen += np.count_nonzero(obs[n - 18:n])
        obs, _, terminated, truncated, info = env.step(policy(obs))
        np.testing.assert_allclose(env.wheels, wheels)
        state = NavState(info["robot_pose"], env.wheels.copy(), np.zeros(2), env.ranges.copy(), info["goal"],
                         info["time"])
        if terminated or truncated:
            break
    assert seen > 0  # people were seen moving


def drive_beside(env, plain, shielded, seed: int, steps: int, after_step=None) -> tuple[int, int]:
    """Drive ``env`` from ``reset(seed)`` with ``shielded``'s commands, asking ``plain`` (the same
    controller without the filter) for its command on the same states: wherever the filter counts
    no intervention the two agree, wherever it counts one they differ. Steps driven and changes."""
    _, info = env.reset(seed=seed)
    state = NavState(info["robot_pose"], np.zeros(2), np.zeros(2), env.ranges.copy(), info["goal"], info["time"])
    plain.reset(state)
    shielded.reset(state)
    driven = changed = 0
    for _ in range(steps):
        before = shielded.interventions
        want, got = plain.act(state), shielded.act(state)
        if shielded.interventions == before:
            np.testing.assert_array_equal(got, want)
        else:
            changed += 1
            assert not np.array_equal(got, want)
        _, _, terminated, truncated, info = env.step(got.astype(np.float32))
        if after_step is not None:
            after_step()
        state = NavState(info["robot_pose"], env.wheels.copy(), np.zeros(2), env.ranges.copy(), info["goal"],
                         info["time"])
        driven += 1
        if terminated or truncated:
            break
    assert changed == shielded.interventions
    return driven, changed


def test_the_shield_changes_sac_astar_only_where_it_intervenes(checkpoint):
    """sac_astar_shield sends sac_astar's command on every step where its filter lets it pass, and
    the policy sees the command actually sent; a shield without via-points is refused."""
    policy = load_policy(checkpoint)
    cfg = policy.env_config
    env = SkidSteerNavEnv(config=dataclasses.replace(cfg, action=dataclasses.replace(cfg.action, mode="decoupled")))
    plain = make_controller("sac_astar", policy.env_config, policy)
    shielded = make_controller("sac_astar_shield", policy.env_config, policy)
    assert shielded.name == "sac_astar_shield" and plain.interventions == 0

    def same_history():
        # Both drive the shielded command, so both policies see the same history.
        np.testing.assert_array_equal(plain.observations.observation(), shielded.observations.observation())
    driven, _ = drive_beside(env, plain, shielded, seed=5, steps=40, after_step=same_history)
    assert driven >= 5
    with pytest.raises(ConfigError, match="safety shield is built for sac_astar"):
        SACController(policy, None, SafetyShield(ShieldConfig(), cfg.robot, shielded.shield.scan))


def test_dwa_behind_the_filter_sends_dwas_command_wherever_the_filter_lets_it_pass():
    """dwa_astar_shield, the classic baseline behind the hybrid's filter: DWA's own command on
    every step the filter passes it, a counted intervention on every other."""
    cfg = env_config_from_dict(world="restaurant")
    cfg = dataclasses.replace(cfg, action=dataclasses.replace(cfg.action, mode="decoupled"))
    env = SkidSteerNavEnv(config=cfg)
    shield = ShieldConfig(predict_moving=True, horizon=2.0, moving_margin=0.45)
    plain = make_controller("dwa_astar", cfg)
    shielded = make_controller("dwa_astar_shield", cfg, shield=shield)
    assert shielded.name == "dwa_astar_shield" and plain.interventions == 0
    _, changed = drive_beside(env, plain, shielded, seed=3, steps=60)
    assert changed > 0  # people in the way: the filter did act
    shielded.reset(NavState(np.zeros(3), np.zeros(2), np.zeros(2), env.ranges.copy(), np.zeros(2)))
    assert shielded.interventions == 0  # a new episode counts afresh


def test_test_sets_are_fixed_and_long_range_crosses_the_door():
    env = SkidSteerNavEnv(world="two_rooms")
    a = make_test_set(env, "long_range", 4, seed=77)
    b = make_test_set(env, "long_range", 4, seed=77)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.options["start"], y.options["start"])
    half = env.generator.size[0] / 2
    for spec in a:
        start, goal = spec.options["start"], spec.options["goal"]
        assert np.hypot(*(goal - start[:2])) > 8.0
        assert (start[0] < half) != (goal[0] < half)
        env.reset(seed=spec.seed, options=spec.options)
        np.testing.assert_array_equal(env.layout.goal, goal)
    with pytest.raises(ConfigError, match="episodes must be >= 1"):
        make_test_set(env, "standard", 0, seed=0)


def test_long_range_skips_layouts_with_the_door_closed():
    """Obstacles may close the door of a two_rooms layout; such seeds are skipped, the rest kept
    in order."""
    env = SkidSteerNavEnv(world="two_rooms")
    specs = make_test_set(env, "long_range", 20, seed=2_000_000)
    seeds = [s.seed for s in specs]
    assert seeds == sorted(set(seeds)) and [s.index for s in specs] == list(range(20))
    skipped = sorted(set(range(2_000_000, seeds[-1])) - set(seeds))
    assert skipped, "expected at least one layout with the door blocked in this range"
    for seed in skipped:
        env.reset(seed=seed)
        assert long_range_pair(env, env.layout, np.random.default_rng(seed), 8.0) is None
    for spec in specs[:5]:
        env.reset(seed=spec.seed, options=spec.options)
        assert reference_length(env.layout, env.config.robot.circumscribed_radius)[1]
    with pytest.raises(ConfigError, match="unknown scenario"):
        make_test_set(env, "marathon", 3, seed=0)


def test_reference_length_straight_line_in_the_empty_world():
    env = SkidSteerNavEnv(world="empty")
    env.reset(seed=0, options={"start": [1.0, 1.0, 0.0], "goal": [7.0, 5.0]})
    length, found = reference_length(env.layout, env.config.robot.circumscribed_radius)
    assert found
    # 8-connected moves on a 0.05 m grid: between the straight line and its octile bound.
    straight = np.hypot(6.0, 4.0)
    assert straight - 0.1 <= length <= (4.0 * np.sqrt(2) + 2.0) + 0.1


def test_reference_length_goes_round_the_dividing_wall():
    env = SkidSteerNavEnv(world="two_rooms", map={"n_obstacles": 0})
    # Start and goal level with each other, 1 m either side of the wall, 2 m from the door's axis.
    env.reset(seed=0, options={"start": [5.0, 1.0, 0.0], "goal": [7.0, 1.0]})
    length, found = reference_length(env.layout, env.config.robot.circumscribed_radius)
    assert found
    # Through the door at y = 3: at least the two straight legs to the door's centre line.
    assert length >= 2 * np.hypot(1.0, 2.0 - 0.4 + env.config.robot.circumscribed_radius) - 0.2
    assert length > 2.5


def test_pure_pursuit_with_astar_crosses_the_door():
    """A* with unknown-as-free, replanning as the map fills in, gets through the door."""
    env = SkidSteerNavEnv(world="two_rooms", map={"n_obstacles": 0}, action={"mode": "decoupled"},
                          task={"max_episode_steps": 400})
    controller = make_controller("pure_pursuit_astar", env.config)
    spec = EpisodeSpec(0, 5, {"start": np.array([3.0, 1.5, 0.0]), "goal": np.array([9.0, 4.5])})
    run = run_episode(env, controller, spec, "standard", 7.0)
    assert run.record.outcome == "success", run.record
    assert run.record.replans >= 2
    assert np.allclose(run.via_points[-1], spec.options["goal"])


def test_dwa_with_astar_reaches_goals_in_two_rooms():
    env = SkidSteerNavEnv(world="two_rooms", action={"mode": "decoupled"},
                          task={"max_episode_steps": 400, "goal_distance": [2.0, 4.0]})
    controller = make_controller("dwa_astar", env.config)
    outcomes = [run_episode(env, controller, EpisodeSpec(k, 100 + k), "standard", 1.0).record.outcome
                for k in range(4)]
    assert outcomes.count("success") >= 3, outcomes
    assert "collision_static" not in outcomes, outcomes


def evaluate_cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "sacnav.evaluate", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


def test_cli_end_to_end_every_controller(checkpoint, tmp_path):
    out = tmp_path / "eval"
    proc = evaluate_cli("controller=all", f"checkpoint={checkpoint}", "env=two_rooms", "episodes=2",
                        "env.task.max_episode_steps=30", f"out={out}", "figure_episodes=1")
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = list(csv.DictReader((out / "episodes.csv").open()))
    assert sorted({r["controller"] for r in rows}) == sorted(CONTROLLERS)
    assert len(rows) == 2 * len(CONTROLLERS)
    # Paired: every controller saw the same seeds, and the same reference paths.
    for k in range(2):
        same = [r for r in rows if r["episode"] == str(k)]
        assert len({r["seed"] for r in same}) == 1 and len({r["reference_length"] for r in same}) == 1
    summary = json.loads((out / "summary.json").read_text())
    assert {e["controller"] for e in summary} == set(CONTROLLERS)
    for e in summary:
        m = e["metrics"]
        total = sum(m[k]["value"] for k in ("success_rate", "collision_static_rate", "collision_pedestrian_rate",
                                            "timeout_rate"))
        assert total == pytest.approx(1.0)
        assert e["code"]["commit"] and e["machine"]["cpu"]  # which code on which machine
        # The time its episodes took, for later plans (python -m sacnav.study --dry-run).
        steps = sum(int(r["steps"]) for r in rows if r["controller"] == e["controller"])
        assert e["compute"]["steps"] == steps and e["compute"]["seconds"] > 0
    assert (out / "figures" / "trajectories_two_rooms_standard_ep0.png").stat().st_size > 1000
    assert (out / "figures" / "summary_two_rooms_standard.png").stat().st_size > 1000
    assert "| sac_astar |" in proc.stdout
    pairs = json.loads((out / "comparisons.json").read_text())
    assert len(pairs) == len(CONTROLLERS) * (len(CONTROLLERS) - 1) // 2
    assert all(p["both"] + p["only_a"] + p["only_b"] + p["neither"] == 2 for p in pairs)

    # A second world into the same directory adds to the files.
    proc = evaluate_cli("controller=dwa_astar", "env=restaurant", "episodes=1", "env.task.max_episode_steps=20",
                        f"out={out}", "figures=false")
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert {(e["controller"], e["world"]) for e in summary} >= {("dwa_astar", "restaurant"), ("sac", "two_rooms")}


@pytest.mark.parametrize("args, message", [
    (["controller=teleport"], "unknown controller 'teleport'"),
    (["controller=sac"], "needs a trained policy: pass checkpoint=PATH"),
    (["controller=sac", "checkpoint=/no/such/file.pt"], "no checkpoint at /no/such/file.pt"),
    (["controller=dwa_astar", "episodes=0"], "episodes must be >= 1"),
    (["controller=dwa_astar", "scenario=marathon"], "unknown scenario 'marathon'"),
    (["controller=sac_astar_shield"], "controller 'sac_astar_shield' needs a trained policy"),
    (["controller=dwa_astar", "shield.horizon=0"], "shield.horizon"),
    (["controller=dwa_astar", "shield.footprint=square"], "unknown shield.footprint 'square'"),
])
def test_cli_bad_input_is_named(args, message, tmp_path):
    proc = evaluate_cli(*args, f"out={tmp_path}")
    assert proc.returncode != 0
    assert message in proc.stderr, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr


def test_cli_unknown_world(tmp_path):
    proc = evaluate_cli("controller=dwa_astar", "env=mars", f"out={tmp_path}")
    assert proc.returncode != 0 and "env/mars" in proc.stderr


def test_incompatible_checkpoint_is_named(checkpoint, tmp_path):
    config = EvaluateConfig(controller=["sac"], episodes=1, checkpoint=str(checkpoint), out=str(tmp_path))
    with pytest.raises(CheckpointError, match="does not fit this evaluation env: control_hz"):
        evaluate(config, {"world": "two_rooms", "control_hz": 20.0}, progress=False)


def test_a_policy_with_its_own_lidar_bins_drives_the_same_episodes(tmp_path):
    """The SAC controllers pool the raw rays into the policy's own bins, so a policy trained on 36
    bins evaluates on the world's default (18-bin) config; another lidar (its rays) is refused."""
    from dataclasses import replace

    from sacnav.navigation.evaluation import evaluation_env_config
    from sacnav.policy import load_policy

    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[
            "+experiment=action_freq_5hz", "env.lidar.n_bins=36", "agent.hidden=[16,16]", "agent.learning_starts=40",
            "agent.batch_size=16", "agent.buffer_size=400", "total_steps=60", "eval.episodes=0", "eval.every=0",
            "logging.progress=false", "logging.tensorboard=false", "threads=1", "env.task.max_episode_steps=40"])
    run = tmp_path / "run"
    Workspace(run_config_from_hydra(cfg), run).train()
    policy = load_policy(run / "checkpoints" / "last.pt")
    assert policy.env_config.lidar.n_bins == 36 and policy.obs_dim == 4 * (2 + 2 + 4 + 36)
    env = {"world": "two_rooms", "task": {"max_episode_steps": 30}}
    assert evaluation_env_config(env, policy).lidar.n_bins == 18
    checkpoint = str(run / "checkpoints" / "last.pt")
    result = evaluate(EvaluateConfig(controller=["sac_astar"], episodes=2, checkpoint=checkpoint,
                                     out=str(tmp_path / "eval"), figures=False), env, progress=False)
    assert [r.row()["steps"] for r in result["records"]] and all(r.row()["steps"] > 0 for r in result["records"])
    policy.env_config = replace(policy.env_config, lidar=replace(policy.env_config.lidar, n_rays=720))
    with pytest.raises(CheckpointError, match="does not fit this evaluation env: lidar"):
        evaluation_env_config(env, policy)


def test_parallel_workers_give_the_same_episodes(checkpoint, tmp_path):
    env = {"world": "two_rooms", "task": {"max_episode_steps": 40}}
    results = [evaluate(EvaluateConfig(controller=["sac_astar", "dwa_astar"], episodes=4, checkpoint=str(checkpoint),
                                       out=str(tmp_path / f"w{w}"), figures=False, workers=w), env, progress=False)
               for w in (1, 2)]
    one, two = ([r.row() for r in res["records"]] for res in results)
    assert one == two


def test_only_runs_those_episodes_of_the_same_test_set(checkpoint, tmp_path):
    """``only`` re-runs chosen episodes of a test set: each row is the one the full set gives
    (the same episode index, seed, start and goal), long range included."""
    env = {"world": "two_rooms", "task": {"max_episode_steps": 40}}
    def run(**kw):
        config = EvaluateConfig(controller=["sac_astar", "dwa_astar"], scenario="long_range", episodes=4,
                                checkpoint=str(checkpoint), figures=False, **kw)
        return {(r.controller, r.episode): r.row() for r in evaluate(config, env, progress=False)["records"]}
    full = run(out=str(tmp_path / "full"))
    part = run(out=str(tmp_path / "part"), only=[3, 1])
    assert sorted(part) == [("dwa_astar", 1), ("dwa_astar", 3), ("sac_astar", 1), ("sac_astar", 3)]
    assert all(part[key] == full[key] for key in part)
    for only in ([4], [], [1, 1], [-1]):
        with pytest.raises(ConfigError, match=r"only must list distinct episode indices in \[0, 3\]"):
            EvaluateConfig(controller=["dwa_astar"], episodes=4, only=only).validate()


def test_evaluation_env_uses_wheel_speed_actions():
    from sacnav.navigation.evaluation import evaluation_env_config

    assert evaluation_env_config({"world": "empty"}).action.mode == "decoupled"
    assert env_config_from_dict({"world": "empty"}).action.mode == "coupled"


class _Wheels(Controller):
    """A controller that sends the same wheel speeds (rad/s) every step (the base class's
    counters: no shield, recovery or selection)."""

    name = "fixed"

    def __init__(self, wheels):
        self.wheels = np.asarray(wheels, np.float64)

    def reset(self, state: NavState) -> None:
        pass

    def act(self, state: NavState) -> np.ndarray:
        return self.wheels


@pytest.mark.parametrize(("wheels", "walk", "active"), [
    (5.0, 0.0, True),  # the robot drives at a person standing 0.5 m ahead
    (0.0, -0.8, False),  # the robot stands still and the person walks straight at it
    (5.0, -0.8, True),  # both close in: the robot's doing too, though the person pushes it back
    (-5.0, -0.8, False),  # the robot backs away from a person walking at it faster
])
def test_a_pedestrian_collision_is_active_only_when_the_robot_drives_into_the_person(wheels, walk, active):
    """Each ends in a pedestrian collision; only those the robot drove into are active."""
    env = SkidSteerNavEnv(world="empty", pedestrians={"count": 1}, action={"mode": "decoupled"})
    spec = EpisodeSpec(0, seed=0, options={"start": (2.0, 4.0, 0.0), "goal": (6.0, 1.0)})

    def place_person(env, _controller):
        if env.steps == 0:
            env.crowd.position[:] = [[2.0 + 0.133 + 0.5 + env.config.pedestrians.radius, 4.0]]

            def update(_rng, dt, _robot_position):  # walk m/s along x
                env.crowd._move(env.crowd.position + np.array([walk * dt, 0.0]), dt)

            env.crowd.update = update
            env.physics.set_pedestrians(env.crowd.position, np.zeros((1, 2)))

    record = run_episode(env, _Wheels([wheels, wheels]), spec, "standard", 5.0, on_step=place_person).record
    assert record.outcome == "collision_pedestrian"
    assert record.active_pedestrian_collision is active
    assert record.pedestrian_contacts_active == int(active)
