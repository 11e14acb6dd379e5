"""Options for training a navigator (docs/training.md): the planner in the loop, the discounted
collision penalty, observation scaling and between-episode task changes for curricula."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sacnav.config import ConfigError, RewardConfig, env_config_from_dict
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.envs.reward import Reward
from sacnav.navigation.scenarios import long_range_pair, true_map_path
from sacnav.planning import path_length


def _long_range_env(**task):
    env = SkidSteerNavEnv(world="two_rooms", task={"via_point_spacing": 4.0, **task})
    env.reset(seed=5)
    start, goal = long_range_pair(env, env.layout, np.random.default_rng(5), 8.0)
    return env, {"start": start, "goal": goal}


def test_via_points_follow_the_true_map_plan():
    env, options = _long_range_env()
    obs, info = env.reset(seed=5, options=options)
    vias = env.via_points
    path = true_map_path(env.layout, env.config.robot.circumscribed_radius)
    # 4 m apart along the plan, through the door, the goal last.
    assert len(vias) == int(np.ceil(path_length(path) / 4.0))
    np.testing.assert_allclose(vias[-1], options["goal"])
    steps = np.hypot(*np.diff(np.vstack([options["start"][:2], vias]), axis=0).T)
    assert np.all(steps <= 4.0 + 1e-9)
    assert (vias[:, 0] < 6.0).any() and (vias[:, 0] > 6.0).any()
    # The policy observes the current via-point (robot frame), info keeps the final goal.
    np.testing.assert_allclose(info["target"], vias[0])
    np.testing.assert_allclose(info["goal"], options["goal"])
    heading = options["start"][2]
    d = vias[0] - options["start"][:2]
    expected = [np.cos(heading) * d[0] + np.sin(heading) * d[1], -np.sin(heading) * d[0] + np.cos(heading) * d[1]]
    np.testing.assert_allclose(obs[:2], expected, atol=1e-5)


def test_reaching_a_via_point_pays_and_goes_on():
    env, options = _long_range_env()
    env.reset(seed=5, options=options)
    first, second = env.via_points[0].copy(), env.via_points[1].copy()
    env.physics.set_pose(first[0] - 0.2, first[1], 0.0)  # within via_point_reach of the first
    obs, _, terminated, truncated, info = env.step(np.zeros(2, np.float32))
    assert not terminated and not truncated and not info["is_success"]
    assert info["via_points_reached"] == 1
    np.testing.assert_allclose(info["target"], second)
    assert info["reward_terms"]["via_point"] == env.config.reward.terminal_reward
    # The reward measured the distance to the via-point just reached (about 0.2 m).
    assert -0.25 < info["reward_terms"]["distance"] < -0.15
    # The next observation already points at the next via-point.
    pose = info["robot_pose"]
    assert np.hypot(*obs[:2]) == pytest.approx(np.hypot(*(second - pose[:2])), abs=1e-4)


def test_path_distance_is_the_plan_left_and_barely_moves_at_a_switch():
    """task.via_point_distance=path charges the distance to the current via-point plus the plan's
    straight segments beyond it: at reset the whole polyline, and across a via-point switch it
    changes by no more than the distance moved, with nothing paid for the via-point."""
    _, options = _long_range_env()  # the long-range start and goal of seed 5
    env = SkidSteerNavEnv(world="two_rooms", task={"via_point_spacing": 4.0, "via_point_distance": "path"},
                          reward={"via_point_reward": 0.0})
    env.reset(seed=5, options=options)
    vias = env.via_points.copy()
    start = options["start"][:2]
    polyline = np.hypot(*np.diff(np.vstack([start, vias]), axis=0).T).sum()
    env.physics.set_pose(*options["start"])
    _, _, _, _, info = env.step(np.zeros(2, np.float32))
    moved = np.hypot(*(info["robot_pose"][:2] - start))
    assert -info["reward_terms"]["distance"] == pytest.approx(polyline, abs=moved + 1e-6)
    env.physics.set_pose(vias[0][0] - 0.2, vias[0][1], 0.0)  # within via_point_reach of the first
    _, _, _, _, info = env.step(np.zeros(2, np.float32))
    assert info["via_points_reached"] == 1 and info["reward_terms"]["via_point"] == 0.0
    at_switch = -info["reward_terms"]["distance"]
    beyond_first = np.hypot(*np.diff(vias, axis=0).T).sum()
    assert at_switch == pytest.approx(np.hypot(*(vias[0] - info["robot_pose"][:2])) + beyond_first)
    _, _, _, _, info = env.step(np.zeros(2, np.float32))  # now measured to the second via-point
    after = -info["reward_terms"]["distance"]
    assert abs(after - at_switch) <= 2 * env.config.task.via_point_reach
    # The distance to the via-point alone ("target") jumps by about the spacing instead.
    env2, _ = _long_range_env()
    env2.reset(seed=5, options=options)
    env2.physics.set_pose(vias[0][0] - 0.2, vias[0][1], 0.0)
    _, _, _, _, i1 = env2.step(np.zeros(2, np.float32))
    _, _, _, _, i2 = env2.step(np.zeros(2, np.float32))
    assert i1["reward_terms"]["distance"] - i2["reward_terms"]["distance"] > 2.0


def test_via_point_env_passes_check_env():
    env, _ = _long_range_env()
    check_env(env, skip_render_check=True)


def test_discounted_collision_costs_at_least_hovering_for_ever():
    config = RewardConfig(mode="eq4_6", collision_mode="discounted", discount=0.99, collision_reward=-50.0)
    reward = Reward(config, 18)
    bins = np.full(18, 8.0)
    for d in (0.5, 3.0, 12.0):
        _, terms = reward(d, np.zeros(2), np.zeros(2), bins, False, True)
        assert terms["collision"] == pytest.approx(-50.0 - d / (1 - 0.99))
        hover = -config.distance_weight * d / (1 - config.discount)  # sum of gamma^t (-d) for ever
        assert terms["collision"] + terms["distance"] < hover
    fixed = Reward(RewardConfig(mode="eq4_6"), 18)(12.0, np.zeros(2), np.zeros(2), bins, False, True)[1]
    assert fixed["collision"] == -1000.0


def test_scaled_observation_is_the_unscaled_one_divided():
    plain = SkidSteerNavEnv(world="two_rooms")
    scaled = SkidSteerNavEnv(world="two_rooms", observation={"scale": True})
    a, _ = plain.reset(seed=3)
    b, _ = scaled.reset(seed=3)
    n = plain.observations.frame_size
    divisor = np.r_[[8.0] * 2, [1.0] * 2, [5.0] * 4, [8.0] * 18]
    np.testing.assert_allclose(b[:n], a[:n] / divisor, rtol=1e-6)
    assert scaled.observation_space.contains(b)
    assert np.abs(scaled.observation_space.high).max() <= np.hypot(12, 6) / 8 + 1e-6
    check_env(scaled, skip_render_check=True)


def test_set_task_applies_from_the_next_reset_and_keeps_the_spaces():
    env = SkidSteerNavEnv(world="two_rooms")
    space = env.observation_space
    env.set_task(task={"goal_distance": (1.0, 2.0)}, map={"n_obstacles": 2})
    assert env.config.task.max_episode_steps == 800  # other task options kept
    for seed in range(5):
        _, info = env.reset(seed=seed)
        assert 1.0 <= np.hypot(*(info["goal"] - info["robot_pose"][:2])) <= 2.0
    assert env.observation_space == space
    with pytest.raises(ValueError, match="cannot resize the map"):
        env.set_task(map={"two_rooms_size": (10.0, 6.0)})
    with pytest.raises(ValueError, match=r"set_task changes only"):
        env.set_task(observation={"frame_stack": 1})


@pytest.mark.parametrize("key,value,message", [
    ("reward", {"collision_mode": "linear"}, "unknown reward.collision_mode 'linear'"),
    ("reward", {"discount": 1.0}, r"reward.discount must be in \(0, 1\)"),
    ("task", {"via_point_spacing": -1.0}, "task.via_point_spacing must be >= 0"),
    ("task", {"via_point_spacing": 2.0, "via_point_reach": 0.0}, "task.via_point_reach must be a positive"),
    ("task", {"via_point_distance": "geodesic"}, "unknown task.via_point_distance 'geodesic'; valid choices: target, "
                                                 "path"),
])
def test_bad_values_name_the_key(key, value, message):
    with pytest.raises(ConfigError, match=message):
        env_config_from_dict({"world": "two_rooms", key: value})


def test_same_room_scenario_keeps_start_and_goal_on_one_side():
    from sacnav.navigation.scenarios import make_test_set

    env = SkidSteerNavEnv(world="two_rooms")
    specs = make_test_set(env, "same_room", 12, 2_000_000)
    standard = make_test_set(env, "standard", 30, 2_000_000)
    kept = []
    for spec in standard:
        env.reset(seed=spec.seed)
        if (env.layout.start[0] < 6.0) == (env.layout.goal[0] < 6.0):
            kept.append(spec.seed)
    # The same seeds as the standard set, less those across the wall, in order.
    assert [s.seed for s in specs] == kept[:12]
    assert [s.index for s in specs] == list(range(12))


def test_goal_4m_trains_on_short_goals_and_evaluates_on_the_task(tmp_path):
    """nav_goal_4m's held-out curve measures goals anywhere (eval.goal_distance), as every other
    arm's does, while its training env draws goals 1 to 4 m away."""
    from test_train import compose_run

    from sacnav.training import Workspace, run_config_from_hydra

    small = ["agent.hidden=[16,16]", "agent.buffer_size=1000", "eval.episodes=1", "logging.progress=false",
             "logging.tensorboard=false", "threads=1"]
    ws = Workspace(run_config_from_hydra(compose_run(["+experiment=nav_goal_4m", *small])), tmp_path)
    assert ws.env.unwrapped.config.task.goal_distance == (1.0, 4.0)
    assert ws.eval_env.unwrapped.config.task.goal_distance == (1.0, np.inf)
    distances = []
    for seed in range(1_000_000, 1_000_020):
        _, info = ws.eval_env.reset(seed=seed)
        distances.append(info["distance_to_goal"])
    assert max(distances) > 4.0  # goals beyond the training range are part of the held-out set


@pytest.mark.parametrize("value", ["[5.0,1.0]", "[1.0]", "[-1.0,2.0]"])
def test_bad_eval_goal_distance_names_the_key(value):
    from test_train import compose_run

    from sacnav.training import run_config_from_hydra

    with pytest.raises(ConfigError, match=r"eval.goal_distance must be \[min, max\]"):
        run_config_from_hydra(compose_run([f"eval.goal_distance={value}"]))


def test_headroom_widens_the_box_and_drives_as_the_limit_beyond_it():
    """action.headroom=1.5: the box is +-7.5 rad/s; an action beyond the 5 rad/s limit drives,
    and is charged by the reward, exactly as the limit does; within it, as without headroom."""
    plain = SkidSteerNavEnv(world="two_rooms", reward={"mode": "eq4_7"})
    wide = SkidSteerNavEnv(world="two_rooms", reward={"mode": "eq4_7"}, action={"headroom": 1.5})
    assert wide.action_space.high.tolist() == [7.5, 7.5] and wide.action_space.low.tolist() == [-7.5, -7.5]
    assert plain.action_space.high.tolist() == [5.0, 5.0]
    for actions in ([[7.5, -6.0], [6.0, 7.0]], [[2.0, -1.0], [-3.0, 0.5]]):
        plain.reset(seed=4)
        wide.reset(seed=4)
        for a in actions:
            within = np.clip(a, -5.0, 5.0)
            _, r_plain, *_, i_plain = plain.step(np.asarray(within, np.float32))
            _, r_wide, *_, i_wide = wide.step(np.asarray(a, np.float32))
            np.testing.assert_allclose(wide.wheels, plain.wheels)
            np.testing.assert_allclose(i_wide["robot_pose"], i_plain["robot_pose"])
            assert r_wide == pytest.approx(r_plain)
    check_env(wide, skip_render_check=True)


@pytest.mark.parametrize("value,message", [
    (0.5, "action.headroom must be a finite number >= 1"), (float("nan"), "action.headroom must be a finite number"),
    (float("inf"), "action.headroom must be a finite number"), ("wide", "action.headroom must be float"),
])
def test_bad_headroom_names_the_key(value, message):
    with pytest.raises(ConfigError, match=message):
        env_config_from_dict({"world": "two_rooms", "action": {"headroom": value}})


def test_headroom_presets_compose_and_transfer_refuses_another_box(tmp_path):
    from test_train import compose_run

    from sacnav.training import Workspace, run_config_from_hydra
    from sacnav.training.checkpoint import CheckpointError

    two_rooms = run_config_from_hydra(compose_run(["+experiment=nav_headroom"])).env
    restaurant = run_config_from_hydra(compose_run(["+experiment=nav_restaurant_headroom"])).env
    assert (two_rooms.world, two_rooms.control_hz, two_rooms.action.headroom) == ("two_rooms", 5, 1.5)
    assert (restaurant.world, restaurant.action.headroom) == ("restaurant", 1.5)
    small = ["agent.hidden=[16,16]", "agent.buffer_size=1000", "eval.episodes=1", "logging.progress=false",
             "logging.tensorboard=false", "threads=1"]
    source = Workspace(run_config_from_hydra(compose_run(["+experiment=action_freq_5hz", *small])), tmp_path / "src")
    src = source.save()
    config = run_config_from_hydra(compose_run(["+experiment=nav_headroom", *small, f"init_from={src}"]))
    with pytest.raises(CheckpointError, match=r"action box is \+-\[5.0, 5.0\], this run's \+-\[7.5, 7.5\]"):
        Workspace(config, tmp_path / "dst")


def test_motion_observation_env_passes_check_env_and_scales():
    env = SkidSteerNavEnv(world="restaurant", observation={"motion": True})
    assert env.observation_space.shape == (4 * (26 + 18),)
    check_env(env, skip_render_check=True)
    scaled = SkidSteerNavEnv(world="restaurant", observation={"motion": True, "scale": True})
    plain_obs, _ = env.reset(seed=6)
    scaled_obs, _ = scaled.reset(seed=6)
    for _ in range(5):
        plain_obs, *_ = env.step(np.array([3.0, 0.5], np.float32))
        scaled_obs, *_ = scaled.step(np.array([3.0, 0.5], np.float32))
    np.testing.assert_allclose(scaled_obs[26:44], plain_obs[26:44] / 2.0, rtol=1e-6)
    assert scaled.observation_space.contains(scaled_obs)


def test_turn_penalty_in_the_env_charges_the_driven_wheels():
    """reward.turn_weight: the env passes the clipped wheel speeds, so the term is the driven turn."""
    env = SkidSteerNavEnv(world="two_rooms", reward={"mode": "eq4_8", "turn_weight": 0.2}, action={"mode": "coupled"})
    env.reset(seed=3)
    _, _, _, _, info = env.step(np.array([4.0, 3.0], np.float32))  # wheels (5, 1): the left one clips
    np.testing.assert_allclose(env.wheels, [5.0, 1.0])
    assert info["reward_terms"]["turn"] == pytest.approx(-0.2 * 2.0)
    check_env(env, skip_render_check=True)


@pytest.mark.parametrize("value", [-0.1, float("inf"), float("nan"), "hard"])
def test_bad_turn_weight_names_the_key(value):
    with pytest.raises(ConfigError, match=r"reward\.turn_weight must be"):
        env_config_from_dict({"world": "two_rooms", "reward": {"turn_weight": value}})


def _preset(name: str):
    """The run config of ``+experiment=<name>`` as the training CLI composes it."""
    from test_train import compose_run

    from sacnav.training import run_config_from_hydra

    return run_config_from_hydra(compose_run([f"+experiment={name}"]))


def test_turn_preset_composes_on_the_thesis_transfer():
    turn = _preset("nav_restaurant_turn").env
    thesis = _preset("transfer_restaurant").env
    assert (turn.world, turn.control_hz, turn.reward.mode, turn.reward.turn_weight) == ("restaurant", 5, "eq4_8", 0.2)
    assert thesis.reward.turn_weight == 0.0


def test_the_combined_preset_is_exactly_the_two_levers():
    """nav_smooth_scaled is nav_smooth's reward with nav_obs_scaled's observation, and nothing else
    differs: the combination measures the two levers, not a third change."""
    from dataclasses import replace

    both, smooth, scaled, thesis = (_preset(n) for n in ("nav_smooth_scaled", "nav_smooth", "nav_obs_scaled",
                                                          "action_freq_5hz"))
    assert both.env.reward == smooth.env.reward != thesis.env.reward
    assert both.env.observation == scaled.env.observation != thesis.env.observation
    # Nothing else differs from either lever.
    assert replace(both, env=replace(both.env, observation=smooth.env.observation)) == smooth
    assert replace(both, env=replace(both.env, reward=scaled.env.reward)) == scaled


def test_the_curriculum_smooth_preset_is_exactly_the_two_levers():
    """nav_curriculum_smooth is nav_curriculum's stages with nav_smooth's reward, and nothing else."""
    from dataclasses import replace

    both, curriculum, smooth, thesis = (_preset(n) for n in ("nav_curriculum_smooth", "nav_curriculum",
                                                              "nav_smooth", "action_freq_5hz"))
    assert both.env.reward == smooth.env.reward != thesis.env.reward
    assert both.train.curriculum == curriculum.train.curriculum != thesis.train.curriculum
    assert replace(both, env=replace(both.env, reward=curriculum.env.reward)) == curriculum
    assert replace(both, train=replace(both.train, curriculum=smooth.train.curriculum)) == smooth


def test_the_narrow_door_preset_is_nav_smooth_with_drawn_doors_and_evaluates_on_the_fixed_door():
    """nav_smooth_narrow_door is nav_smooth with doors of 0.4-0.8 m, and nothing else; its
    held-out evaluation runs on the fixed 0.8 m door, the layouts every other arm is scored on."""
    from dataclasses import replace

    from sacnav.training.workspace import evaluation_env_config

    narrow, smooth = _preset("nav_smooth_narrow_door"), _preset("nav_smooth")
    assert narrow.env.map.door_width_range == (0.4, 0.8) and smooth.env.map.door_width_range is None
    assert replace(narrow, env=replace(narrow.env, map=smooth.env.map)) == smooth
    assert evaluation_env_config(narrow.env) == evaluation_env_config(smooth.env)


def test_the_tight_preset_is_nav_smooth_with_tight_layouts_and_evaluates_on_plain_ones():
    """nav_smooth_tight is nav_smooth with a quarter of its layouts drawn among the tight ones, and
    nothing else; its held-out evaluation runs on the plain layouts every other arm is scored on."""
    from dataclasses import replace

    from sacnav.training.workspace import evaluation_env_config

    tight, smooth = _preset("nav_smooth_tight"), _preset("nav_smooth")
    assert tight.env.map.tight_fraction == 0.25 and smooth.env.map.tight_fraction == 0.0
    assert replace(tight, env=replace(tight.env, map=smooth.env.map)) == smooth
    assert evaluation_env_config(tight.env) == evaluation_env_config(smooth.env)


def test_the_slowed_preset_is_nav_smooth_with_the_speed_limit_and_nothing_else():
    """nav_smooth_slow is nav_smooth with action.slow_clearance 0.3 m and slow_min_scale 0.25; the
    held-out evaluation env keeps the limit (it is part of the policy's actuation)."""
    from dataclasses import replace

    from sacnav.training.workspace import evaluation_env_config

    slow, smooth = _preset("nav_smooth_slow"), _preset("nav_smooth")
    assert (slow.env.action.slow_clearance, slow.env.action.slow_min_scale) == (0.3, 0.25)
    assert smooth.env.action.slow_clearance == 0.0
    assert replace(slow, env=replace(slow.env, action=smooth.env.action)) == smooth
    assert evaluation_env_config(slow.env).action == slow.env.action


def test_the_forward_slowed_preset_is_nav_smooth_slow_with_the_turn_kept_and_nothing_else():
    from dataclasses import replace

    forward, slow = _preset("nav_smooth_slow_forward"), _preset("nav_smooth_slow")
    assert (forward.env.action.slow_mode, slow.env.action.slow_mode) == ("forward", "both")
    assert replace(forward, env=replace(forward.env, action=slow.env.action)) == slow


def test_the_36_bin_preset_is_nav_smooth_with_finer_bins_and_the_penalty_per_bin_halved():
    """nav_smooth_bins36 pools the same 360 rays into 36 bins and halves eq. 4.10's a, nothing
    else; the summed penalty stays close to the 18-bin one beside a wall and in a door."""
    from dataclasses import replace

    import numpy as np

    from sacnav.envs.reward import collision_constants, collision_penalty
    from sacnav.sim.lidar import pool_min_bins

    fine, smooth = _preset("nav_smooth_bins36"), _preset("nav_smooth")
    assert (fine.env.lidar.n_bins, smooth.env.lidar.n_bins) == (36, 18)
    assert (fine.env.reward.front_back_a, fine.env.reward.side_a) == (2.5, 1.0)
    assert replace(fine, env=replace(fine.env, lidar=smooth.env.lidar, reward=smooth.env.reward)) == smooth
    # Walls 0.3 m either side (a door): ray i at i degrees meets them at 0.3 / |sin|.
    angles = np.deg2rad(np.arange(360.0))
    ranges = np.clip(0.3 / np.maximum(np.abs(np.sin(angles)), 1e-9), 0.15, 8.0)
    penalties = [collision_penalty(pool_min_bins(ranges, p.env.lidar.n_bins),
                                   *collision_constants(p.env.reward, p.env.lidar.n_bins)) for p in (fine, smooth)]
    assert penalties[0] == pytest.approx(penalties[1], rel=0.05)


def test_the_fine_tune_presets_are_their_from_scratch_presets_at_24000_steps():
    """nav_smooth_finetune(_narrow_door) are nav_smooth and nav_smooth_narrow_door cut to 24,000
    steps, nothing else, so the pair differs only in the doors; both score on the fixed door."""
    from dataclasses import replace

    from sacnav.training.workspace import evaluation_env_config

    pairs = [(_preset("nav_smooth_finetune"), _preset("nav_smooth")),
             (_preset("nav_smooth_finetune_narrow_door"), _preset("nav_smooth_narrow_door"))]
    for tuned, scratch in pairs:
        assert tuned.train.total_steps == 24000 != scratch.train.total_steps
        assert replace(tuned, train=replace(tuned.train, total_steps=scratch.train.total_steps)) == scratch
    (fixed, _), (narrow, _) = pairs
    assert fixed.env.map.door_width_range is None and narrow.env.map.door_width_range == (0.4, 0.8)
    assert evaluation_env_config(fixed.env) == evaluation_env_config(narrow.env)
    # The via-point fine-tune: the same steps with the planner in the loop at the benches' 0.5 m
    # via-points (reached at 0.25 m), each paying the 0.5 / (1 - 0.995) = 100 its switch costs.
    via = _preset("nav_smooth_finetune_via05")
    task, reward = via.env.task, via.env.reward
    assert (task.via_point_spacing, task.via_point_reach, reward.via_point_reward) == (0.5, 0.25, 100.0)
    assert reward.via_point_reward == pytest.approx(
        reward.distance_weight * task.via_point_spacing / (1 - via.agent.gamma))
    assert replace(via, env=replace(via.env, task=fixed.env.task, reward=fixed.env.reward)) == fixed
    # Scored on goals alone, as every arm (the via-point fields left are unused without spacing).
    assert evaluation_env_config(via.env).task.via_point_spacing == 0


def test_the_restaurant_obs_scaled_preset_is_the_transfer_with_the_two_rooms_observation():
    """nav_restaurant_obs_scaled is the thesis's restaurant transfer observed as nav_obs_scaled
    observes two_rooms, so the weights it starts from read the entries they were trained on."""
    from dataclasses import replace

    lever, transfer, scaled = (_preset(n) for n in ("nav_restaurant_obs_scaled", "transfer_restaurant",
                                                    "nav_obs_scaled"))
    assert lever.env.observation == scaled.env.observation != transfer.env.observation
    assert replace(lever, env=replace(lever.env, observation=transfer.env.observation)) == transfer
