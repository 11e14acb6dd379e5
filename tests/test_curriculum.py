"""Staged training: promotion rule, the env's task per stage, checkpoints and config errors."""

import csv
import math

import numpy as np
import pytest
from test_train import compose_run

from sacnav.config import ConfigError, env_config_from_dict
from sacnav.training import Workspace, run_config_from_hydra
from sacnav.training.curriculum import Curriculum, CurriculumConfig

SMALL = ["agent.hidden=[16,16]", "agent.buffer_size=1000", "eval.episodes=1", "logging.progress=false",
         "logging.tensorboard=false", "threads=1"]


def test_promotes_when_the_window_reaches_the_threshold_and_never_past_the_last_stage():
    env = env_config_from_dict({"world": "two_rooms"})
    c = Curriculum(CurriculumConfig(goal_distance_max=[2.0, math.inf], n_obstacles=[1, 10], promote_at=0.6,
                                    window=3).validate(env), env)
    assert c.changes() == {"task": {"goal_distance": (1.0, 2.0)}, "map": {"n_obstacles": 1}}
    assert [c.record(s) for s in (True, False)] == [None, None]  # window not full yet
    assert c.record(False) is None  # 1/3 < 0.6
    assert c.record(True) is None  # the window slides: F, F, T
    assert c.record(True) == pytest.approx(2 / 3)  # F, T, T
    assert c.stage == 1 and len(c.window) == 0
    assert c.changes() == {"task": {"goal_distance": (1.0, math.inf)}, "map": {"n_obstacles": 10}}
    assert [c.record(True) for _ in range(5)] == [None] * 5 and c.stage == 1


@pytest.mark.parametrize(("overrides", "message"), [
    (["curriculum.goal_distance_max=[2,4]", "curriculum.n_obstacles=[1]"], "must have the same length"),
    (["curriculum.goal_distance_max=[0.5]"], r"goal_distance_max\[0\] must be > env.task.goal_distance\[0\]"),
    (["curriculum.goal_distance_max=[2]", "curriculum.window=0"], "curriculum.window must be >= 1"),
    (["curriculum.goal_distance_max=[2]", "curriculum.promote_at=1.5"], r"curriculum.promote_at must be in \(0, 1\]"),
    (["env=empty", "curriculum.n_obstacles=[1, 2]"], "needs world two_rooms"),
    (["env=gym", "curriculum.goal_distance_max=[2]"], "sacnav worlds only"),
])
def test_bad_curriculum_names_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        run_config_from_hydra(compose_run(["env=two_rooms", *overrides]))


def test_wrong_type_names_the_key():
    # The schema is registered, so Hydra refuses it while composing, naming the key.
    from hydra.errors import ConfigCompositionException

    with pytest.raises(ConfigCompositionException, match=r"curriculum\.window") as error:
        run_config_from_hydra(compose_run(["curriculum.window=abc"]))
    assert "abc" in str(error.value)


def test_preset_composes():
    config = run_config_from_hydra(compose_run(["+experiment=nav_curriculum"]))
    assert config.train.curriculum.goal_distance_max == [2.0, 4.0, 8.0, math.inf]
    assert config.train.curriculum.n_obstacles == [2, 5, 8, 10]


def test_workspace_trains_the_stage_evaluates_the_task_and_resumes_the_stage(tmp_path):
    overrides = ["env=two_rooms", *SMALL, "curriculum.goal_distance_max=[2.0,4.0]", "curriculum.n_obstacles=[1,3]",
                 "curriculum.window=2", "curriculum.promote_at=0.5", "total_steps=10"]
    ws = Workspace(run_config_from_hydra(compose_run(overrides)), tmp_path)
    train_env = ws.env.unwrapped
    assert train_env.config.task.goal_distance == (1.0, 2.0) and train_env.config.map.n_obstacles == 1
    assert ws.eval_env.unwrapped.config.map.n_obstacles == 10  # the run's own task
    for seed in range(5):
        train_env.reset(seed=seed)
        layout = train_env.layout
        assert 1.0 <= np.hypot(*(layout.goal - layout.start[:2])) <= 2.0
    # Two finished episodes, one a success: 1/2 >= 0.5 moves to stage 1.
    ws._end_episode(False, True, {"is_success": False}, None, 0.0)
    assert ws.curriculum.stage == 0
    ws.step = 7
    ws._end_episode(True, False, {"is_success": True}, None, 0.0)
    assert ws.curriculum.stage == 1
    assert train_env.config.task.goal_distance == (1.0, 4.0) and train_env.config.map.n_obstacles == 3
    with (tmp_path / "curriculum.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert rows == [{"step": "7", "episode": "2", "stage": "1", "window_success": "0.5"}]
    ws.save("last")
    resumed = Workspace(run_config_from_hydra(compose_run([*overrides, "resume=true"])), tmp_path)
    assert resumed.curriculum.stage == 1 and resumed.env.unwrapped.config.map.n_obstacles == 3


def test_planner_in_the_loop_trains_on_via_points_and_evaluates_the_policy_alone(tmp_path):
    ws = Workspace(run_config_from_hydra(compose_run(["+experiment=nav_planner_in_loop", *SMALL])), tmp_path)
    assert ws.env.unwrapped.config.task.via_point_spacing == 4.0
    assert ws.eval_env.unwrapped.config.task.via_point_spacing == 0.0
    _, info = ws.eval_env.reset(seed=1_000_000)
    assert np.array_equal(info["target"], info["goal"])  # the policy is asked for the goal itself
