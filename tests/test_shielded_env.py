"""The safety filter in the training loop (shield.enabled): the world steps with the filtered
command, the agent's own action is what the replay buffer keeps."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sacnav.config import env_config_from_dict
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.navigation.shield import SafetyShield
from sacnav.navigation.state import NavState, ScanGeometry
from sacnav.sim.kinematics import action_to_wheels, wheels_to_action
from sacnav.training.config import TrainingShieldConfig
from sacnav.training.shielded_env import ShieldedEnv

HYBRID = TrainingShieldConfig(enabled=True, predict_moving=True, horizon=2.0)


def world(name, **extra):
    return SkidSteerNavEnv(config=env_config_from_dict({"world": name, "control_hz": 5, **extra}))


@pytest.mark.filterwarnings("ignore:.*different from the unwrapped version")
def test_a_shielded_world_is_the_plain_world_stepped_with_the_filtered_command():
    # A SafetyShield of its own, fed the plain world's pose, scan and time, says what the wrapper
    # should have sent; the plain world stepped with that must give the same steps.
    shielded, plain = ShieldedEnv(world("restaurant"), HYBRID), world("restaurant")
    check_env(shielded, skip_render_check=True)
    cfg = plain.config
    own = SafetyShield(HYBRID, cfg.robot, ScanGeometry.of(cfg.lidar))
    changed = 0
    for seed in (0, 1, 2):
        obs_s, _ = shielded.reset(seed=seed)
        obs_p, info_p = plain.reset(seed=seed)
        own.reset()
        for _ in range(120):
            action = np.array([5.0, 0.0])  # full ahead, whatever is in the way
            state = NavState(info_p["robot_pose"], plain.wheels, np.zeros(2), plain.ranges, info_p["goal"],
                             info_p["time"])
            wheels = action_to_wheels(action, "coupled", cfg.robot.max_wheel_speed)
            expected = own.filter(state, wheels)
            change = not np.array_equal(expected, wheels)
            obs_s, r_s, term_s, trunc_s, info = shielded.step(action)
            sent = wheels_to_action(expected, "coupled") if change else action
            obs_p, r_p, term_p, trunc_p, info_p = plain.step(sent)
            assert info["shield_changed"] == change
            np.testing.assert_array_equal(shielded.unwrapped.wheels, plain.wheels)
            np.testing.assert_array_equal(obs_s, obs_p)
            assert (r_s, term_s, trunc_s) == (r_p, term_p, trunc_p)
            changed += change
            if term_s or trunc_s:
                break
        assert info["shield_interventions"] == own.interventions
    assert changed > 0, "full ahead in the restaurant should meet something the filter turns away from"


def test_the_filter_stops_a_drive_into_a_wall_that_ends_the_plain_episode():
    # empty is an 8 x 8 m arena: from (7, 4) facing +x the wall is 1 m ahead.
    options = {"start": [7.0, 4.0, 0.0], "goal": [1.0, 4.0]}
    outcomes = {}
    shielded = ShieldedEnv(world("empty"), TrainingShieldConfig(enabled=True))
    for name, env in (("plain", world("empty")), ("shielded", shielded)):
        env.reset(seed=0, options=options)
        steps = 0
        while steps < 60:  # 12 s, 3.3 m at full speed
            _, _, terminated, truncated, info = env.step(np.array([5.0, 0.0]))
            steps += 1
            if terminated or truncated:
                break
        outcomes[name] = (info["collision_with"], steps, float(info["robot_pose"][0]))
    assert outcomes["plain"][0] == "static" and outcomes["plain"][1] <= 30
    kind, steps, x = outcomes["shielded"]
    assert kind == "none" and steps == 60
    # It stopped short of the wall (x = 8 m) by at least the margin, not far from it.
    assert 7.5 < x + 0.133 <= 8.0 - shielded.shield.config.safety_margin


def test_the_wrapper_refuses_what_is_not_a_sacnav_world():
    import gymnasium as gym

    with pytest.raises(TypeError, match="SkidSteerNavEnv"):
        ShieldedEnv(gym.make("Pendulum-v1"), HYBRID)


def test_training_behind_the_filter_keeps_the_agents_own_actions(tmp_path):
    from sacnav.training import Workspace, run_config_from_hydra
    from tests.test_train import compose_run

    config = run_config_from_hydra(compose_run([
        "+experiment=nav_restaurant_shielded", "agent.hidden=[32,32]", "agent.learning_starts=1000",
        "agent.batch_size=32", "agent.buffer_size=2000", "eval.episodes=1", "logging.progress=false",
        "logging.tensorboard=false", "threads=1", "seed=3"]))
    assert config.train.shield.enabled and config.train.shield.predict_moving
    ws = Workspace(config, tmp_path)
    assert isinstance(ws.env, ShieldedEnv) and not isinstance(ws.eval_env, ShieldedEnv)
    sent = []
    step = ws.env.step

    def recording_step(action):
        out = step(action)
        sent.append(out[4]["shield_changed"])
        return out

    ws.env.step = recording_step
    ws.train_steps(150, None)
    assert sum(sent) > 0, "random commands in the restaurant should meet the filter"
    # Before learning starts the actions are the workspace generator's draws, in [-1, 1]; those
    # the filter changed are stored as drawn too.
    draws = np.random.default_rng(3).uniform(-1.0, 1.0, (150, 2)).astype(np.float32)
    stored = ws.buffer.data[:150, ws.buffer._slices["action"]].numpy()
    np.testing.assert_array_equal(stored, draws)
