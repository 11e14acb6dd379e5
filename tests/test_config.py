"""Configs: validation messages, Hydra composition of conf/, the demo job."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from sacnav.conf_store import register_configs
from sacnav.config import ConfigError, EnvConfig, env_config_from_dict

CONF = Path(__file__).resolve().parents[1] / "conf"


def test_defaults_validate_and_overrides_merge():
    cfg = env_config_from_dict({"world": "two_rooms", "reward": {"mode": "eq4_6"}}, reward={"terminal_reward": 5.0})
    assert cfg.reward.mode == "eq4_6" and cfg.reward.terminal_reward == 5.0
    assert cfg.substeps == 12 and cfg.n_pedestrians == 0
    assert EnvConfig(world="restaurant").n_pedestrians == 5


@pytest.mark.parametrize("bad, match", [
    ({"control_hz": -5}, "control_hz must be a positive number"),
    ({"lidar": {"n_bins": 17}}, "multiple of lidar.n_bins"),
    ({"robot": {"slip_factor": 0.5}}, "slip_factor must be >= 1"),
    ({"task": {"goal_distance": [3.0, 1.0]}}, "goal_distance"),
    ({"pedestrians": {"count": -1}}, "pedestrians.count"),
    ({"reward": {"mode": "eq9"}}, "eq4_6, eq4_7, eq4_8"),
    ({"reward": 3}, "must be a mapping"),
    ({"robot": {"max_wheel_speed": 50.0}}, "raise physics_hz to at least 183"),
])
def test_bad_values_name_the_key(bad, match):
    with pytest.raises(ConfigError, match=match):
        env_config_from_dict(bad)


@pytest.mark.parametrize("world", ["empty", "two_rooms", "restaurant"])
def test_env_group_composes_into_a_valid_config(world):
    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose(config_name="demo", overrides=[f"env={world}", "env.control_hz=20"])
    env_cfg = env_config_from_dict(cfg.env)
    assert env_cfg.world == world and env_cfg.control_hz == 20


def test_hydra_rejects_unknown_keys():
    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        with pytest.raises(Exception, match="control_rate"):
            compose(config_name="demo", overrides=["env.control_rate=20"])


@pytest.mark.parametrize("overrides,frames", [
    ([], 6),  # the default: the shipped 5 Hz policy with A* via-points on two_rooms
    (["env=restaurant", "controller=dwa_astar", "scenario=standard"], 6),
    (["+deploy=hybrid_static"], 6),  # the hybrid presets compose for the demo as for the evaluation
    (["+deploy=hybrid", "env=restaurant", "policy=policies/thesis_5hz_restaurant.npz", "scenario=standard"], 6),
])
def test_demo_job_writes_a_gif(tmp_path, overrides, frames):
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-m", "sacnav.demo", "max_steps=5", f"hydra.run.dir={tmp_path}", *overrides],
        capture_output=True, text=True, cwd=CONF.parent, timeout=120,
    )
    assert out.returncode == 0, out.stderr + out.stdout
    gif = tmp_path / "demo.gif"
    assert gif.exists() and gif.stat().st_size > 1000
    import imageio.v3 as iio

    assert iio.imread(gif).shape[0] == frames  # the first frame plus 5 steps


def test_demo_refuses_a_missing_policy(tmp_path):
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "sacnav.demo", "policy=nope.npz", f"hydra.run.dir={tmp_path}"],
                         capture_output=True, text=True, cwd=CONF.parent, timeout=120)
    assert out.returncode == 2 and "no exported policy at nope.npz" in out.stdout + out.stderr


@pytest.mark.parametrize("values,message", [
    ({"control_hz": "abc"}, r"control_hz must be float, got 'abc' \(str\)"),
    ({"task": {"max_episode_steps": 2.5}}, r"task.max_episode_steps must be int, got 2.5"),
    ({"task": {"goal_distance": [1, "x"]}}, r"task.goal_distance must be tuple\[float, float\]"),
    ({"observation": {"lidar": 1}}, r"observation.lidar must be bool, got 1 \(int\)"),
    ({"pedestrians": {"count": "five"}}, r"pedestrians.count must be int or null, got 'five'"),
])
def test_wrong_types_name_the_key_and_the_type(values, message):
    with pytest.raises(ConfigError, match=message):
        env_config_from_dict({"world": "empty", **values})


def test_right_types_pass_including_ints_for_floats():
    config = env_config_from_dict({"world": "empty", "control_hz": 5, "task": {"goal_distance": [1, 4]},
                                   "pedestrians": {"count": None}})
    assert config.task.goal_distance == (1, 4) and config.control_hz == 5
