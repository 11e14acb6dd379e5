"""Golden cases: behaviour pinned before the codebase was reshaped, so that a move or a cleanup
that changes a number is caught.

Each case computes plain arrays from the public API; ``make_golden.py`` stores them in
``tests/golden/*.npz`` and ``tests/test_golden.py`` recomputes and compares. Tolerances are tight
but not bitwise, because numpy and torch pick SIMD kernels per CPU (the last bits of a sin or a
matrix product differ between AVX2 and AVX-512 machines): trajectories are short enough that
such differences stay far below the tolerance, while any change of behaviour (a reward term, an
observation entry, a random draw taken in another order) shows at once.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import numpy as np

GOLDEN = Path(__file__).resolve().parent

# (name, env keyword arguments). Default collision mode (terminate on contact) throughout.
ENV_CASES: list[tuple[str, dict[str, Any]]] = [
    ("empty_5hz", {"world": "empty", "control_hz": 5}),
    ("empty_20hz", {"world": "empty", "control_hz": 20}),
    ("two_rooms_5hz", {"world": "two_rooms", "control_hz": 5}),
    ("two_rooms_20hz", {"world": "two_rooms", "control_hz": 20}),
    ("restaurant_5hz", {"world": "restaurant", "control_hz": 5}),
    ("restaurant_20hz", {"world": "restaurant", "control_hz": 20}),
    ("restaurant_social_force", {"world": "restaurant", "pedestrians": {"model": "social_force"}}),
    ("obs_eq4_1_angle", {"world": "two_rooms", "observation": {"orientation": "angle", "encoders": "wheel_speed",
                                                                "lidar": False, "frame_stack": 1}}),
    ("obs_eq4_2_sincos", {"world": "two_rooms", "observation": {"orientation": "sincos", "encoders": "wheel_speed",
                                                                 "lidar": False, "frame_stack": 1}}),
    ("obs_eq4_3", {"world": "two_rooms", "observation": {"encoders": "previous_action", "lidar": False,
                                                          "frame_stack": 1}}),
    ("obs_world_frame", {"world": "two_rooms", "observation": {"goal_frame": "world"}}),
    ("action_decoupled", {"world": "two_rooms", "action": {"mode": "decoupled"}}),
    ("reward_eq4_6", {"world": "empty", "reward": {"mode": "eq4_6"}}),
    ("reward_eq4_7", {"world": "empty", "reward": {"mode": "eq4_7"}}),
    ("lidar_noise_dropout", {"world": "two_rooms", "lidar": {"noise_std": 0.02, "dropout_prob": 0.05}}),
    ("short_episodes", {"world": "two_rooms", "task": {"max_episode_steps": 30}}),
]
ENV_STEPS = 100
ENV_INFO_FLOATS = ("distance_to_goal", "min_pedestrian_distance", "time")


def env_trajectory(kwargs: dict[str, Any], steps: int = ENV_STEPS, seed: int = 7) -> dict[str, np.ndarray]:
    """Seeded resets and seeded random actions (a third of them saturated); resets when an
    episode ends. Returns every observation, reward, end flag and the main info entries."""
    from sacnav.envs import SkidSteerNavEnv

    env = SkidSteerNavEnv(**kwargs)
    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed)
    out: dict[str, list] = {"obs": [obs], "reward": [], "terminated": [], "truncated": [], "pose": [info["robot_pose"]],
                            "goal": [info["goal"]], "collision": [], "success": []}
    out |= {k: [] for k in ENV_INFO_FLOATS}
    high = env.action_space.high
    for i in range(steps):
        action = rng.uniform(-1.0, 1.0, 2) * high
        if i % 3 == 2:
            action = np.sign(action) * high * 1.5  # beyond the bounds: clipped by the env
        obs, reward, terminated, truncated, info = env.step(action.astype(np.float32))
        out["obs"].append(obs)
        out["reward"].append(reward)
        out["terminated"].append(terminated)
        out["truncated"].append(truncated)
        out["pose"].append(info["robot_pose"])
        out["goal"].append(info["goal"])
        out["collision"].append({"none": 0, "static": 1, "pedestrian": 2}[info["collision_with"]])
        out["success"].append(info["is_success"])
        for k in ENV_INFO_FLOATS:
            out[k].append(info[k])
        if terminated or truncated:
            obs, info = env.reset()
            out["obs"].append(obs)
            out["pose"].append(info["robot_pose"])
            out["goal"].append(info["goal"])
    return {k: np.asarray(v, dtype=np.float64) for k, v in out.items()}


SAC_UPDATES = 40
SAC_METRICS = ("critic_loss", "actor_loss", "alpha_loss", "alpha", "entropy", "q_mean")


def sac_losses(updates: int = SAC_UPDATES) -> dict[str, np.ndarray]:
    """The first ``updates`` losses of a seeded thesis training run (two_rooms, 5 Hz, the thesis
    SAC with 512-256-128 networks), one torch thread, learning from step 200."""
    import torch

    from sacnav.training import Workspace, run_config_from_hydra

    cfg = _compose(["+experiment=action_freq_5hz", "seed=3", "threads=1", "agent.learning_starts=200",
                    "logging.tensorboard=false", "logging.progress=false", "eval.episodes=0", "eval.every=0"])
    config = run_config_from_hydra(cfg)
    with tempfile.TemporaryDirectory() as tmp:
        ws = Workspace(config, Path(tmp))
        rows: dict[str, list[float]] = {}
        start = config.agent.learning_starts
        ws.train_steps(start)
        for _ in range(updates):
            ws.train_steps(1)
            for k, v in ws._metrics.items():
                rows.setdefault(k, []).append(float(v))
        weights = torch.cat([p.detach().flatten() for p in ws.agent.actor.parameters()]).numpy()
    out = {k: np.asarray(rows[k]) for k in SAC_METRICS if k in rows}
    out["actor_weights_head"] = weights[:256].astype(np.float64)
    out["actor_weights_norm"] = np.array([np.linalg.norm(weights)], dtype=np.float64)
    return out


def _compose(overrides: list[str]) -> Any:
    from hydra import compose, initialize_config_dir

    from sacnav.conf_store import register_configs

    register_configs()
    conf = Path(__file__).resolve().parents[2] / "conf"
    with initialize_config_dir(config_dir=str(conf), version_base="1.3"):
        return compose("config", overrides=overrides)


EVAL_COLUMNS_EXACT = ("controller", "world", "scenario", "episode", "seed", "outcome", "steps", "replans",
                      "discomfort_steps")
EVAL_CASES = (("two_rooms", "standard", 3), ("two_rooms", "long_range", 2), ("restaurant", "standard", 2))


def evaluation_rows(checkpoint_dir: Path | None = None) -> dict[str, np.ndarray]:
    """``sacnav.evaluate`` on a few seeded episodes of each world and scenario, every controller,
    the SAC ones driven by an untrained actor with seeded weights (it crashes and wanders, which
    exercises the navigator's replanning)."""
    import csv

    from sacnav.navigation.evaluation import EvaluateConfig, evaluate
    from sacnav.training import Workspace, run_config_from_hydra

    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        config = run_config_from_hydra(_compose(["+experiment=action_freq_5hz", "seed=11", "threads=1",
                                                 "logging.tensorboard=false", "logging.progress=false"]))
        ckpt = Workspace(config, tmp_path / "run").save("best")
        out = tmp_path / "eval"
        for world, scenario, episodes in EVAL_CASES:
            # The controllers the golden rows were recorded with (sac_astar_shield came later).
            ec = EvaluateConfig(controller=["sac", "sac_astar", "dwa_astar", "pure_pursuit_astar"], episodes=episodes,
                                scenario=scenario, checkpoint=str(ckpt), out=str(out), figures=False)
            evaluate(ec, {"world": world}, progress=False)
        with (out / "episodes.csv").open(newline="") as f:
            rows = list(csv.DictReader(f))
    columns: dict[str, list] = {}
    for r in rows:
        for k, v in r.items():
            columns.setdefault(k, []).append(v)
    result: dict[str, np.ndarray] = {}
    for k, values in columns.items():
        try:
            result[k] = np.asarray(values, dtype=np.float64)
        except ValueError:
            result[k] = np.asarray(values)
    return result
