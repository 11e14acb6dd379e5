"""The training workspace: owns the environment, the agent, the loop, the logs and the checkpoints.

Run directory layout (fixed, so scripts and notebooks find things without searching)::

    .hydra/                 Hydra's composed config and overrides
    tb/                     TensorBoard events
    train.csv               one row per training episode
    eval.csv                one row per evaluation on the held-out seeds
    checkpoints/last.pt     everything needed to continue exactly (written at episode ends)
    checkpoints/best.pt     the same, at the best evaluation so far
    checkpoints/eval_<step>.pt  the networks alone at every evaluation (eval.keep_weights)

Checkpoints are taken at the end of an episode, before the next reset, so that the only
environment state to keep is its random generator: a resumed run resets from the same state and
continues the same trajectory. The one exception is the last checkpoint of a finished run, taken
wherever ``total_steps`` falls: it also keeps the running episode's return, length and the
environment generator's state before that episode's reset, and a run continued from it with a
larger ``total_steps`` replays the episode's actions from the replay buffer to rebuild the
environment, then carries on with that episode (checked against the stored last observation and
generator state; on a mismatch it warns and starts a new episode).

Random generator states saved: torch (CPU, and every CUDA device's when CUDA is available),
numpy's global, Python's, the workspace's own (random actions before learning) and the
environment's; the replay buffer keeps its own sampling generator.
"""

from __future__ import annotations

import dataclasses
import random
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from sacnav.agents.replay import ReplayBuffer
from sacnav.agents.sac import SAC
from sacnav.config import ConfigError, EnvConfig
from sacnav.envs.rollout import rollout, touched
from sacnav.training.checkpoint import (
    CheckpointError,
    check_compatible,
    load_checkpoint,
    networks_only,
    remove_stale_temporaries,
    save_checkpoint,
)
from sacnav.training.config import GymEnvConfig, RunConfig
from sacnav.training.curriculum import CURRICULUM_COLUMNS, Curriculum
from sacnav.training.logger import CSVLog, Logger

# The CSV columns, in order (train.csv and eval.csv exist with these headers from the start).
TRAIN_COLUMNS = ("step", "episode", "return", "length", "success", "collision", "collision_with", "terminated",
                 "truncated", "distance_to_goal", "wall_time")
EVAL_COLUMNS = ("step", "episodes", "return", "return_std", "length", "success_rate", "collision_rate",
                "timeout_rate")


def make_env(config: EnvConfig | GymEnvConfig) -> gym.Env:
    """The training environment named by the config."""
    if isinstance(config, GymEnvConfig):
        env = gym.make(config.id, **config.kwargs)
    else:
        from sacnav.envs.nav_env import SkidSteerNavEnv

        env = SkidSteerNavEnv(config=config)
    if not isinstance(env.action_space, gym.spaces.Box):
        raise ConfigError(f"SAC needs a continuous (Box) action space; {env.spec.id if env.spec else env} has "
                          f"{env.action_space}")
    if not np.all(np.isfinite(env.action_space.low)) or not np.all(np.isfinite(env.action_space.high)):
        raise ConfigError(f"SAC needs a bounded action space, got {env.action_space}")
    return env


def evaluation_env_config(config: EnvConfig | GymEnvConfig,
                          goal_distance: Sequence[float] | None = None) -> EnvConfig | GymEnvConfig:
    """The held-out evaluation's env: the run's own, with the planner taken out of the loop
    (``task.via_point_spacing`` 0), so that eval.csv measures the policy alone on the same goals
    whatever the training env hands it, and with the goals ``goal_distance`` (m, min and max;
    ``eval.goal_distance``) away where given, and with the fixed door (no
    ``map.door_width_range``) and the layouts as drawn (no ``map.tight_fraction``); a curriculum
    changes only the training env."""
    if not isinstance(config, EnvConfig):
        return config
    if config.map.door_width_range is not None or config.map.tight_fraction:
        config = dataclasses.replace(config, map=dataclasses.replace(config.map, door_width_range=None,
                                                                     tight_fraction=0.0))
    task = config.task
    if task.via_point_spacing:
        task = dataclasses.replace(task, via_point_spacing=0.0)
    if goal_distance is not None:
        task = dataclasses.replace(task, goal_distance=(float(goal_distance[0]), float(goal_distance[1])))
    return config if task is config.task else dataclasses.replace(config, task=task)


class Workspace:
    """Trains SAC on one environment and keeps the run directory."""

    def __init__(self, config: RunConfig, run_dir: str | Path):
        self.config = config
        self.run_dir = Path(run_dir)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.ckpt_dir = self.run_dir / "checkpoints"
        tc = config.train
        if tc.threads is not None:
            torch.set_num_threads(tc.threads)
        if tc.deterministic:
            torch.use_deterministic_algorithms(True)
        torch.set_float32_matmul_precision(tc.matmul_precision)
        random.seed(tc.seed)
        np.random.seed(tc.seed % 2**32)
        torch.manual_seed(tc.seed)

        self.env = make_env(config.env)
        if tc.shield.enabled:
            from sacnav.training.shielded_env import ShieldedEnv

            self.env = ShieldedEnv(self.env, tc.shield)
        self.eval_env = make_env(evaluation_env_config(config.env, tc.eval.goal_distance))
        obs_space, act_space = self.env.observation_space, self.env.action_space
        assert isinstance(act_space, gym.spaces.Box) and obs_space.shape is not None  # checked by make_env
        self.obs_dim = int(np.prod(obs_space.shape))
        self.act_dim = int(np.prod(act_space.shape))
        self.agent = SAC(self.obs_dim, self.act_dim, act_space.low, act_space.high, config.agent, tc.device)
        self.buffer = ReplayBuffer(config.agent.buffer_size, self.obs_dim, self.act_dim, seed=tc.seed,
                                   device=tc.device)
        self.rng = np.random.default_rng(tc.seed)  # random actions before learning starts

        self.step = 0
        self.episode = 0
        self.best_score = -np.inf
        self.last_checkpoint_step = 0
        self.next_eval = tc.eval.every if tc.eval.every else tc.total_steps
        self._env_seeded = False
        # The running episode; _ep_start is the env generator's state before its reset (None: the
        # seeded first reset), so that a finished run's last episode can be replayed.
        self._obs: np.ndarray | None = None
        self._ep_return, self._ep_length = 0.0, 0
        self._ep_start: Mapping[str, Any] | None = None
        self._recent: list[dict[str, Any]] = []
        self._metrics: dict[str, torch.Tensor] = {}
        self._last_eval: dict[str, float] = {}
        # Staged training changes the training env only; the held-out evaluation keeps the run's task.
        self.curriculum = Curriculum(tc.curriculum, config.env) if (
            tc.curriculum.enabled and isinstance(config.env, EnvConfig)) else None

        resume_step = None
        remove_stale_temporaries(self.ckpt_dir)  # left by a kill during a checkpoint write
        resuming = tc.resume is True or (tc.resume == "auto" and (self.ckpt_dir / "last.pt").exists())
        if resuming:
            resume_step = self._resume()
        else:
            if tc.init_from:
                self._init_from(tc.init_from)
            self._apply_stage()
        # A fresh start under resume=auto may follow a start killed before its first checkpoint:
        # truncating its logs at step 0 keeps them free of the dead attempt's rows.
        log_from = 0 if (tc.resume == "auto" and not resuming) else resume_step
        self.logger = Logger(self.run_dir, tc.logging.tensorboard, log_from, TRAIN_COLUMNS, EVAL_COLUMNS)
        self.curriculum_log = CSVLog(self.run_dir / "curriculum.csv", log_from, CURRICULUM_COLUMNS) \
            if self.curriculum else None
        if resume_step is None:
            self.logger.text("config", "```\n" + _yaml(config) + "\n```")

    # ------------------------------------------------------------------ checkpoints
    def _meta(self) -> dict[str, Any]:
        return {"obs_dim": self.obs_dim, "act_dim": self.act_dim, "hidden": list(self.config.agent.hidden),
                "n_critics": self.config.agent.n_critics, "buffer_size": self.config.agent.buffer_size}

    def state(self) -> dict[str, Any]:
        return {
            "meta": self._meta(),
            "agent": self.agent.training_state(),
            "buffer": self.buffer.state_dict(),
            "counters": {"step": self.step, "episode": self.episode, "best_score": float(self.best_score),
                         "last_checkpoint_step": self.last_checkpoint_step, "next_eval": self.next_eval,
                         "env_seeded": self._env_seeded, "last_eval": dict(self._last_eval),
                         "episode_return": self._ep_return, "episode_length": self._ep_length},
            "curriculum": self.curriculum.state_dict() if self.curriculum else None,
            "rng": {
                "torch": torch.get_rng_state(),
                "cuda": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
                "numpy_global": _np_state(np.random.get_state()),
                "python": _py_state(random.getstate()),
                "workspace": self.rng.bit_generator.state,
                "env": self.env.unwrapped.np_random.bit_generator.state if self._env_seeded else None,
                "episode_start": self._ep_start,
            },
            "config": _plain_config(self.config),
        }

    def save(self, name: str = "last") -> Path:
        """Write ``checkpoints/<name>.pt``; the logs it covers are handed to the OS first."""
        logger = getattr(self, "logger", None)
        if logger is not None:
            logger.flush()
        return save_checkpoint(self.state(), self.ckpt_dir / f"{name}.pt")

    def _resume(self) -> int:
        path = self.ckpt_dir / "last.pt"
        if not path.exists():
            raise CheckpointError(f"resume=true but there is no checkpoint at {path}; start without resume, or point "
                                  f"hydra.run.dir at the run to continue")
        state = load_checkpoint(path)
        check_compatible(state, self._meta(), path)
        self.agent.load_training_state(state["agent"])
        self.buffer.load_state_dict(state["buffer"])
        c = state["counters"]
        self.step, self.episode, self.best_score = c["step"], c["episode"], c["best_score"]
        self.last_checkpoint_step, self.next_eval = c["last_checkpoint_step"], c["next_eval"]
        self._last_eval = dict(c.get("last_eval", {}))
        if self.curriculum is not None and state.get("curriculum") is not None:
            self.curriculum.load_state_dict(state["curriculum"])
        self._apply_stage()  # before the last episode is replayed: it ran at this stage
        tc = self.config.train
        if not tc.eval.every:
            self.next_eval = tc.total_steps  # "only at the end", of a run that may have grown
        rng = state["rng"]
        torch.set_rng_state(rng["torch"])
        _set_cuda_rng(rng.get("cuda"))
        np.random.set_state(_np_state_back(rng["numpy_global"]))
        random.setstate(_py_state_back(rng["python"]))
        self.rng.bit_generator.state = rng["workspace"]
        if c["env_seeded"]:
            self.env.reset(seed=0)  # create the env's generator, then put the saved state in it
            self.env.unwrapped.np_random.bit_generator.state = rng["env"]
            self._env_seeded = True
        self._ep_start = rng.get("episode_start")
        if c.get("episode_length", 0):
            self._continue_episode(c["episode_return"], c["episode_length"], rng.get("episode_start"), rng["env"])
        return self.step

    def _continue_episode(self, ret: float, length: int, start: dict[str, Any] | None, end: dict[str, Any]) -> None:
        """Rebuild the episode a finished run stopped in: reset the env as that episode was reset
        and step it through the ``length`` actions at the end of the replay buffer."""
        env, buf = self.env, self.buffer
        if length <= buf.size:
            if start is None:
                obs = env.reset(seed=self.config.train.seed)[0]
            else:
                env.unwrapped.np_random.bit_generator.state = start
                obs = env.reset()[0]
            rows = (buf.position - length + np.arange(length)) % buf.capacity
            actions = buf.data[rows][:, buf._slices["action"]].numpy()
            for action in actions:
                obs = env.step(self.agent.to_env(action))[0]
            last = buf.data[rows[-1], buf._slices["next_obs"]].numpy()
            if np.array_equal(np.asarray(obs, np.float32).reshape(-1), last) and \
                    env.unwrapped.np_random.bit_generator.state == end:
                self._obs, self._ep_return, self._ep_length, self._ep_start = obs, ret, length, start
                return
        print(f"sacnav: warning: could not rebuild the last episode ({length} steps) of the finished run; the "
              f"continued run starts a new one", file=sys.stderr)
        env.unwrapped.np_random.bit_generator.state = end

    def _apply_stage(self) -> None:
        if self.curriculum is not None:
            from sacnav.envs.nav_env import SkidSteerNavEnv

            env = self.env.unwrapped
            assert isinstance(env, SkidSteerNavEnv)  # the curriculum is built for sacnav worlds only
            env.set_task(**self.curriculum.changes())

    def _init_from(self, path: str) -> None:
        """Network weights (actor, critics, targets, temperature) from another run; fresh
        optimisers and an empty buffer (the thesis's static-to-dynamic transfer). A deployed
        weight average, the other run's or this one's, starts again from the other run's actor."""
        state = load_checkpoint(path)
        meta = {k: v for k, v in self._meta().items() if k != "buffer_size"}
        check_compatible(state, meta, path)
        model = state["agent"]["model"]
        # The actor's tanh output means an action only through the action box (action.headroom):
        # weights from another box would drive at other speeds, so they are refused.
        theirs, ours = model.get("action_scale"), self.agent.get_buffer("action_scale")
        if theirs is not None and not torch.equal(theirs.cpu(), ours.cpu()):
            raise CheckpointError(f"checkpoint {path} does not fit this run: its action box is "
                                  f"+-{theirs.tolist()}, this run's +-{ours.tolist()} (action.headroom)")
        # The deployed average (agent.actor_average) restarts from the actor that goes on learning.
        model = {k: v for k, v in model.items() if not k.startswith("actor_average.")}
        if self.agent.actor_average is not None:
            model |= {"actor_average." + k[len("actor."):]: v for k, v in model.items() if k.startswith("actor.")}
        self.agent.load_state_dict(model)

    # ------------------------------------------------------------------ loop
    def train(self) -> dict[str, float]:
        """Run until ``total_steps`` environment steps, then evaluate and checkpoint a last time;
        returns the last evaluation."""
        tc = self.config.train
        bar = None
        if tc.logging.progress:
            from tqdm import tqdm

            # mininterval keeps the bar cheap; disable=None turns it off when stderr is not a terminal.
            bar = tqdm(total=tc.total_steps, initial=self.step, unit="step", dynamic_ncols=True, mininterval=1.0,
                       disable=None)
        segment = self._start_segment()
        self.train_steps(tc.total_steps - self.step, bar)
        if bar is not None:
            bar.close()
        result = self.finish()
        self._end_segment(segment)
        return result

    # ------------------------------------------------------------------ provenance
    def _start_segment(self) -> dict[str, Any]:
        """Record in ``run_info.json`` that training (re)starts here: step, time, code, machine."""
        segment = {"start_step": self.step, "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                   "end_step": None, "wall_s": None, "t0": time.perf_counter()}
        self._write_run_info(segment)
        return segment

    def _end_segment(self, segment: dict[str, Any]) -> None:
        segment["end_step"] = self.step
        segment["wall_s"] = round(time.perf_counter() - segment["t0"], 2)
        self._write_run_info(segment)

    def _write_run_info(self, segment: dict[str, Any]) -> None:
        """``run_info.json``: one entry per training segment (a resume starts a new one), each with
        the code commit and the machine, so every wall time carries the CPU it was measured on."""
        import json

        from sacnav.provenance import code_commit, machine

        path = self.run_dir / "run_info.json"
        info = json.loads(path.read_text()) if path.exists() else {"segments": []}
        if "_index" not in segment:
            segment["_index"] = len(info["segments"])
            info["segments"].append(None)
            segment.update(code=code_commit(), machine=machine())
        info["segments"][segment["_index"]] = {k: v for k, v in segment.items() if not k.startswith(("_", "t0"))}
        done = [s for s in info["segments"] if s and s["wall_s"] is not None]
        info["wall_s"] = round(sum(s["wall_s"] for s in done), 2)
        info["steps"] = self.step
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(info, indent=2) + "\n")
        tmp.replace(path)

    def train_steps(self, n: int, bar=None) -> None:
        """``n`` more environment steps with their updates, logs, evaluations and checkpoints."""
        tc, ac = self.config.train, self.config.agent
        t0, s0 = time.perf_counter(), self.step
        for _ in range(n):
            # The next episode starts with the next step, not when the last one ends: a run that
            # stops at an episode's end has no episode running, and one continued from there
            # resets exactly as an uninterrupted run does.
            if self._obs is None:
                self._obs = self._reset()
            obs = self._obs
            if self.step < ac.learning_starts:
                action = self.rng.uniform(-1.0, 1.0, self.act_dim).astype(np.float32)
                env_action = self.agent.to_env(action)
            else:
                action, env_action = self.agent.act(obs)
            next_obs, reward, terminated, truncated, info = self.env.step(env_action)
            self.buffer.add(obs, action, reward, next_obs, terminated, truncated)
            self._obs = next_obs
            self.step += 1
            self._ep_return += float(reward)
            self._ep_length += 1

            if self.step > ac.learning_starts and self.step % ac.train_freq == 0:
                for _ in range(ac.gradient_steps):
                    self._metrics = self.agent.update(self.buffer.sample(ac.batch_size))
            if self._metrics and self.step % tc.logging.log_every == 0:
                sps = (self.step - s0) / max(time.perf_counter() - t0, 1e-9)
                self.logger.scalars({f"train/{k}": float(v) for k, v in self._metrics.items()}
                                    | {"time/steps_per_second": sps}, self.step)

            if terminated or truncated:
                self._end_episode(terminated, truncated, info, bar, (self.step - s0) / max(time.perf_counter() - t0,
                                                                                          1e-9))
                self._obs = None
            if bar is not None:
                bar.update(1)

    def _end_episode(self, terminated, truncated, info, bar, sps: float) -> None:
        tc = self.config.train
        self.episode += 1
        row = self._episode_row(self._ep_return, self._ep_length, terminated, truncated, info)
        self.logger.train.write(row)
        scalars = {"episode/return": row["return"], "episode/length": row["length"],
                   "episode/success": row["success"], "episode/collision": row["collision"]}
        if "shield_interventions" in info:  # shield.enabled: the share of steps the filter changed
            scalars["episode/shield_share"] = info["shield_interventions"] / max(self._ep_length, 1)
        self.logger.scalars(scalars, self.step)
        self._recent = ([*self._recent, row])[-20:]
        if self.curriculum is not None:
            rate = self.curriculum.record(bool(row["success"]))
            if rate is not None:
                self._apply_stage()
                assert self.curriculum_log is not None
                self.curriculum_log.write({"step": self.step, "episode": self.episode,
                                           "stage": self.curriculum.stage, "window_success": rate})
            self.logger.scalars({"curriculum/stage": self.curriculum.stage}, self.step)
        if bar is not None:
            bar.set_postfix(ret=f"{np.mean([r['return'] for r in self._recent]):.1f}",
                            success=f"{np.mean([r['success'] for r in self._recent]):.2f}", sps=f"{sps:.0f}")
        self._ep_return, self._ep_length = 0.0, 0
        if self.step >= self.next_eval:
            self._last_eval = self.evaluate()
            self.next_eval += tc.eval.every if tc.eval.every else tc.total_steps
        # Only here, between episodes, is the env's state just its random generator.
        if self.step - self.last_checkpoint_step >= tc.checkpoint_every:
            self.last_checkpoint_step = self.step
            self.save("last")

    def finish(self) -> dict[str, float]:
        """Final evaluation (unless one was just made), last checkpoint, hyperparameters; closes logs."""
        if self.config.train.eval.episodes and self._last_eval.get("step") != self.step:
            self._last_eval = self.evaluate()
        self.last_checkpoint_step = self.step
        self.save("last")
        self.logger.hparams(_flat_hparams(self.config), {f"final/{k}": v for k, v in self._last_eval.items()
                                                          if k != "step"})
        self.logger.close()
        return self._last_eval

    def _reset(self) -> np.ndarray:
        if not self._env_seeded:
            self._env_seeded = True
            self._ep_start = None
            return self.env.reset(seed=self.config.train.seed)[0]
        self._ep_start = self.env.unwrapped.np_random.bit_generator.state
        return self.env.reset()[0]

    def _episode_row(self, ret, length, terminated, truncated, info) -> dict[str, Any]:
        return {
            "step": self.step, "episode": self.episode, "return": ret, "length": length,
            "success": float(bool(info.get("is_success", False))),
            "collision": float(touched(info)),
            "collision_with": info.get("collision_with", "none"),
            "terminated": int(terminated), "truncated": int(truncated),
            "distance_to_goal": float(info.get("distance_to_goal", np.nan)),
            "wall_time": time.time(),
        }

    def evaluate(self) -> dict[str, float]:
        """Deterministic policy on the fixed held-out seeds; writes eval.csv, best.pt and (with
        ``eval.keep_weights``) the networks as eval_<step>.pt."""
        ec = self.config.train.eval
        def act(obs, _info):
            return self.agent.act(obs, deterministic=True)[1]

        episodes = [rollout(self.eval_env, act, seed=ec.seed + i) for i in range(ec.episodes)]
        returns = [e.total_reward for e in episodes]
        lengths = [e.steps for e in episodes]
        success = [float(bool(e.info.get("is_success", False))) for e in episodes]
        collision = [float(e.touched) for e in episodes]
        timeout = [float(e.truncated and not e.terminated) for e in episodes]
        row = {"step": self.step, "episodes": ec.episodes, "return": float(np.mean(returns)),
               "return_std": float(np.std(returns)), "length": float(np.mean(lengths)),
               "success_rate": float(np.mean(success)), "collision_rate": float(np.mean(collision)),
               "timeout_rate": float(np.mean(timeout))}
        self.logger.eval.write(row)
        self.logger.scalars({f"eval/{k}": v for k, v in row.items() if k not in ("step", "episodes")}, self.step)
        score = held_out_score(row, navigation=isinstance(self.config.env, EnvConfig))
        if score > self.best_score:
            self.best_score = score
            self.save("best")
        if ec.keep_weights:
            # Not the whole state(): the replay buffer is what makes a checkpoint large.
            networks = {"meta": self._meta(), "agent": {"model": self.agent.state_dict()},
                        "config": _plain_config(self.config)}
            save_checkpoint(networks_only(networks), self.ckpt_dir / f"eval_{self.step}.pt")
        return row


# ---------------------------------------------------------------------- helpers
def held_out_score(row: Mapping[str, float], navigation: bool) -> float:
    """What best.pt maximises over eval.csv rows (the first reached wins a tie): navigation tasks
    rank by success rate, then return; other tasks by return."""
    return float(row["success_rate"]) * 1e9 + float(row["return"]) if navigation else float(row["return"])


def _plain_config(config: RunConfig) -> dict[str, Any]:
    env = asdict(config.env)
    env["kind"] = "gym" if isinstance(config.env, GymEnvConfig) else "sacnav"
    return {"train": asdict(config.train), "env": env, "agent": asdict(config.agent)}


def _yaml(config: RunConfig) -> str:
    from omegaconf import OmegaConf

    return OmegaConf.to_yaml(OmegaConf.create(_plain_config(config)))


def _flat_hparams(config: RunConfig) -> dict[str, Any]:
    flat: dict[str, Any] = {}

    def walk(prefix: str, value: Any) -> None:
        if isinstance(value, dict):
            for k, v in value.items():
                walk(f"{prefix}{k}.", v)
        else:
            flat[prefix[:-1]] = value if isinstance(value, (int, float, str, bool)) else str(value)

    walk("", _plain_config(config))
    return flat


def _set_cuda_rng(states: list[torch.Tensor] | None) -> None:
    """Restore the CUDA generators saved with a checkpoint (one per device), where possible."""
    if states is None:
        return
    if not torch.cuda.is_available():
        print("sacnav: warning: the checkpoint holds CUDA generator states but CUDA is not available; random draws "
              "on the GPU will not continue exactly", file=sys.stderr)
        return
    n = torch.cuda.device_count()
    if len(states) != n:
        print(f"sacnav: warning: the checkpoint holds {len(states)} CUDA generator states, this machine has {n} "
              f"devices; restoring the first {min(n, len(states))}", file=sys.stderr)
    torch.cuda.set_rng_state_all(states[:n])


def _np_state(state: Any) -> dict[str, Any]:
    """numpy's legacy global RNG state as plain values (weights_only checkpoints hold no arrays)."""
    name, keys, pos, has_gauss, gauss = state
    return {"name": name, "keys": torch.from_numpy(keys.astype(np.int64)), "pos": int(pos),
            "has_gauss": int(has_gauss), "gauss": float(gauss)}


def _np_state_back(state: dict[str, Any]) -> tuple:
    return (state["name"], state["keys"].numpy().astype(np.uint32), state["pos"], state["has_gauss"], state["gauss"])


def _py_state(state: tuple) -> dict[str, Any]:
    version, internal, gauss = state
    return {"version": version, "internal": list(internal), "gauss": gauss}


def _py_state_back(state: dict[str, Any]) -> tuple:
    return (state["version"], tuple(state["internal"]), state["gauss"])
