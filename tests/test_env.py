"""The Gymnasium API of the three worlds."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sacnav  # noqa: F401
from sacnav.config import ConfigError, EnvConfig
from sacnav.envs import ENV_IDS
from sacnav.envs.nav_env import SkidSteerNavEnv

WORLDS = list(ENV_IDS)


@pytest.mark.parametrize("world", WORLDS)
def test_check_env_passes(world):
    env = gym.make(ENV_IDS[world], render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    messages = [str(w.message) for w in caught]
    # The only remark: the action box is in wheel units (rad/s), not [-1, 1], as in the thesis.
    assert all("symmetric and normalized" in m for m in messages), messages


@pytest.mark.parametrize("world", WORLDS)
def test_identical_seeds_give_identical_trajectories(world):
    def rollout(seed):
        env = gym.make(ENV_IDS[world], task={"terminate_on_collision": False})
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(1)
        out = [obs]
        for _ in range(40):
            obs, reward, *_, info = env.step(rng.uniform(-5, 5, 2))
            out += [obs, np.array([reward]), info["robot_pose"]]
        return np.concatenate(out)

    a, b, c = rollout(7), rollout(7), rollout(8)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_layouts_change_between_episodes():
    env = gym.make("sacnav/TwoRooms-v0")
    env.reset(seed=0)
    first = env.unwrapped.layout.solids.centers().copy()
    env.reset()
    second = env.unwrapped.layout.solids.centers()
    assert first.shape != second.shape or not np.allclose(first, second)


def test_observation_and_info_contents():
    env = gym.make("sacnav/Restaurant-v0")
    obs, info = env.reset(seed=3)
    assert obs.shape == (4 * 26,) and obs.dtype == np.float32
    assert env.observation_space.contains(obs)
    for key in ("distance_to_goal", "is_success", "collision", "collision_with", "min_pedestrian_distance",
                "robot_pose", "goal", "time"):
        assert key in info
    assert np.isfinite(info["min_pedestrian_distance"]) and info["min_pedestrian_distance"] > 0
    assert len(env.unwrapped.pedestrian_positions) == 5
    _, _, _, _, info = env.step(np.zeros(2))
    assert info["time"] == pytest.approx(0.2)
    assert gym.make("sacnav/Empty-v0").reset(seed=0)[1]["min_pedestrian_distance"] == float("inf")


def test_reaching_the_goal_terminates_with_the_terminal_reward():
    env = gym.make("sacnav/Empty-v0", reward={"mode": "eq4_6"})
    env.reset(seed=0, options={"start": (2.0, 2.0, 0.0), "goal": (2.6, 2.0)})
    for step in range(50):  # noqa: B007 (the step count is checked below)
        _, reward, terminated, truncated, info = env.step(np.array([5.0, 0.0]))  # coupled: straight
        if terminated:
            break
    assert terminated and not truncated and info["is_success"]
    assert reward == pytest.approx(10000.0 - info["distance_to_goal"])
    assert info["distance_to_goal"] <= 0.3
    # 0.3 m at 0.275 m/s is 1.09 s: the sixth control step of 0.2 s.
    assert step == 5


def test_collision_terminates_or_only_penalises():
    for terminate in (True, False):
        env = gym.make("sacnav/Empty-v0", task={"terminate_on_collision": terminate})
        env.reset(seed=0, options={"start": (0.5, 4.0, np.pi), "goal": (6.0, 4.0)})
        for _ in range(30):
            _, _, terminated, _, info = env.step(np.array([5.0, 0.0]))
            if info["collision"]:
                break
        assert info["collision"] and info["collision_with"] == "static"
        assert terminated is terminate and not info["is_success"]
        assert (info["reward_terms"]["collision"] == -1000.0) is terminate


def test_truncation_at_max_episode_steps():
    env = gym.make("sacnav/Empty-v0", task={"max_episode_steps": 5})
    env.reset(seed=0, options={"start": (4.0, 4.0, 0.0), "goal": (6.0, 6.0)})
    for i in range(5):
        _, _, terminated, truncated, _ = env.step(np.zeros(2))
        assert not terminated
        assert truncated == (i == 4)


def test_control_rate_sets_the_step_duration():
    for hz in (5, 20):
        env = gym.make("sacnav/Empty-v0", control_hz=hz)
        env.reset(seed=0, options={"start": (2.0, 4.0, 0.0), "goal": (7.0, 4.0)})
        for _ in range(10):
            env.step(np.array([5.0, 0.0]))
        assert env.unwrapped.physics.pose[0] - 2.0 == pytest.approx(0.275 * 10 / hz, abs=0.01)


def test_bad_input_gets_clear_errors():
    with pytest.raises(ConfigError, match="valid choices: empty, two_rooms, restaurant"):
        gym.make("sacnav/Empty-v0", world="moon")
    with pytest.raises(ConfigError, match="random_walk, social_force"):
        gym.make("sacnav/Restaurant-v0", pedestrians={"model": "flocking"})
    with pytest.raises(ConfigError, match="angle, sincos"):
        gym.make("sacnav/Empty-v0", observation={"orientation": "quaternion"})
    with pytest.raises(ConfigError, match=r"unknown option 'robot\.speed'"):
        gym.make("sacnav/Empty-v0", robot={"speed": 3})
    with pytest.raises(ConfigError, match=r"whole multiple of control_hz"):
        gym.make("sacnav/Empty-v0", control_hz=7)
    env = gym.make("sacnav/Empty-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="not in free space"):
        env.reset(options={"goal": (-1.0, 0.0)})
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"pedestrians": 3})


def test_out_of_range_actions_are_clipped():
    env = gym.make("sacnav/Empty-v0", action={"mode": "decoupled"})
    env.reset(seed=0, options={"start": (2.0, 4.0, 0.0), "goal": (7.0, 4.0)})
    env.step(np.array([50.0, 50.0]))
    pose_a = env.unwrapped.physics.pose
    env.reset(seed=0, options={"start": (2.0, 4.0, 0.0), "goal": (7.0, 4.0)})
    env.step(np.array([5.0, 5.0]))
    np.testing.assert_allclose(env.unwrapped.physics.pose, pose_a)


@pytest.mark.parametrize("variant", [
    {"observation": {"orientation": "angle", "lidar": False, "frame_stack": 1}},
    {"observation": {"encoders": "wheel_speed", "goal_frame": "world"}},
    {"action": {"mode": "decoupled"}, "reward": {"mode": "eq4_7"}},
    {"pedestrians": {"model": "social_force", "count": 3}, "control_hz": 20},
])
def test_thesis_variants_run(variant):
    env = gym.make("sacnav/TwoRooms-v0", **variant)
    obs, _ = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    for _ in range(5):
        obs, *_ = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)


def test_config_object_and_render():
    env = SkidSteerNavEnv(config=EnvConfig(world="restaurant"), render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    assert frame.shape[1] > frame.shape[0]  # 10 m x 8 m map
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10


@pytest.mark.parametrize("mode", ["eq4_6", "eq4_7", "eq4_8"])
def test_penalty_only_contact_is_penalised_on_every_contact_step(mode):
    env = gym.make("sacnav/Empty-v0", task={"terminate_on_collision": False}, reward={"mode": mode}).unwrapped
    env.reset(seed=0, options={"start": (0.5, 4.0, np.pi), "goal": (6.0, 4.0)})
    contact = 0
    for _ in range(25):  # into the west wall, then pressing on it
        _, reward, terminated, _, info = env.step(np.array([5.0, 0.0]))
        terms = info["reward_terms"]
        assert not terminated and terms["collision"] == 0.0
        assert terms["contact"] == (-100.0 if info["collision"] else 0.0)
        assert reward == pytest.approx(sum(terms.values()))
        contact += info["collision"]
        assert info["contact_steps"] == contact
    assert contact >= 15 and info["collision_with"] == "static"


def test_default_mode_has_no_contact_term():
    env = gym.make("sacnav/Empty-v0").unwrapped
    env.reset(seed=0, options={"start": (0.5, 4.0, np.pi), "goal": (6.0, 4.0)})
    for _ in range(10):
        _, _, terminated, _, info = env.step(np.array([5.0, 0.0]))
        assert "contact" not in info["reward_terms"]
        if terminated:
            break
    assert terminated and info["collision"] and info["contact_steps"] == 1
    assert info["reward_terms"]["collision"] == -1000.0


@pytest.mark.parametrize("terminate", [True, False])
def test_goal_reached_while_touching(terminate):
    """Sliding along the west wall into the goal's tolerance: in the default mode the first
    contact ends the episode as a collision; in penalty-only mode the step that enters the
    tolerance is a success although it touches the wall, and still pays for the contact."""
    env = gym.make("sacnav/Empty-v0", task={"terminate_on_collision": terminate}).unwrapped
    env.reset(seed=0, options={"start": (1.0, 3.0, 0.0), "goal": (0.4, 5.0)})
    env.physics.set_pose(0.117, 4.3, np.pi / 2 + 0.05)  # facing north, leaning on the wall
    for _ in range(30):
        _, _, terminated, _, info = env.step(np.array([5.0, 0.0]))
        if terminated:
            break
    assert terminated and info["collision"] and info["collision_with"] == "static"
    if terminate:
        assert not info["is_success"] and info["reward_terms"]["collision"] == -1000.0
    else:
        assert info["is_success"] and info["distance_to_goal"] <= 0.3
        assert info["reward_terms"]["terminal"] == 10000.0 and info["reward_terms"]["contact"] == -100.0
        assert info["contact_steps"] > 1


class _Herd:
    """Every person walks straight at the robot at 0.8 m/s (within the crowd's own constraints)."""

    def __init__(self, crowd):
        self.crowd = crowd

    def __call__(self, rng, dt, robot_position):
        c = self.crowd
        to = robot_position - c.position
        c._move(c.position + 0.8 * dt * to / np.linalg.norm(to, axis=1, keepdims=True), dt)


def test_penalty_only_herded_pedestrian_never_pushes_the_robot_into_a_wall():
    """The robot presses on the west wall (turning now and then); a person walks straight at its
    back, re-aimed at every crowd update, for 12 s. With the person stopped short the chassis is
    exactly as deep in the wall as without anyone there (the collision slop); unguarded, the
    person drives it deep into the wall."""
    from sacnav.sim.physics import COLLISION_SLOP

    def run(people: int, hold_back: bool = True):
        env = gym.make("sacnav/Empty-v0", task={"terminate_on_collision": False},
                       pedestrians={"count": people}).unwrapped
        env.reset(seed=0, options={"start": (1.0, 4.0, np.pi), "goal": (6.0, 1.0)})
        env.physics.hold_back = hold_back
        env.physics.set_pose(0.1335, 4.0, np.pi)  # 0.5 mm from the wall, facing it
        if people:
            env.crowd.position[:] = [[0.9, 4.05]]
            env.crowd.update = _Herd(env.crowd)
            env.physics.set_pedestrians(env.crowd.position, np.zeros((1, 2)))
        env.step(np.array([5.0, 0.0]))  # the robot's own impact on the wall
        depth, touched = [], 0
        for k in range(60):
            _, _, terminated, _, info = env.step(np.array([5.0, 0.0]) if k % 20 < 15 else np.array([0.0, 5.0]))
            assert not terminated
            depth.append(info["penetration"])
            touched += info["collision_with"] == "pedestrian"
        return np.array(depth), touched, {**info, "safety_distance": env.physics.safety_distance}

    alone, _, _ = run(0)
    guarded, touched, info = run(1)
    np.testing.assert_allclose(guarded, alone, atol=1e-6)
    assert guarded.max() <= COLLISION_SLOP + 2e-4 and not touched
    # The person stopped right behind the robot: within one step (0.8 m/s / 60 Hz) of the safety distance.
    safety = info["safety_distance"]
    assert safety <= info["min_pedestrian_distance"] < safety + 0.8 / 60
    unguarded, touched, _ = run(1, hold_back=False)
    assert unguarded.max() > 0.05 and touched
