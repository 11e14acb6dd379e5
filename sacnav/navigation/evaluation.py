"""The navigation benchmark: every controller on a fixed, seeded test set (the engine of
``python -m sacnav.evaluate``, whose command line is :mod:`sacnav.evaluate`).

Every controller faces the same episodes (see :mod:`sacnav.navigation.scenarios`), so results
pair up. :func:`evaluate` writes to ``out``: ``episodes.csv`` (one row per controller and episode),
``summary.json`` (one entry per controller, world and scenario, every metric of
:mod:`sacnav.navigation.metrics` with its 95 % interval), ``comparisons.json`` (every two controllers'
success paired by episode, with McNemar's exact test), ``summary.md`` (the printed tables) and
``figures/``: the trajectories of every controller on the first ``figure_episodes`` episodes and
a bar chart of the summary. Running again with the same ``out`` and another world or scenario
adds to both files; rows of the same controller, world and scenario are replaced.
"""

from __future__ import annotations

import csv
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from sacnav.cliargs import parse_key_values
from sacnav.config import ConfigError, EnvConfig, env_config_from_dict, from_dict
from sacnav.envs.rollout import rollout
from sacnav.navigation.controllers import CONTROLLERS, SAC_CONTROLLERS, Controller, make_controller
from sacnav.navigation.metrics import (
    ACTIVE_CLOSING,
    DISCOMFORT_DISTANCE,
    EpisodeRecord,
    paired_success,
    summarize,
    summary_json,
)
from sacnav.navigation.navigator import NavigatorConfig
from sacnav.navigation.recovery import RecoveryConfig
from sacnav.navigation.scenarios import SCENARIOS, EpisodeSpec, make_test_set, reference_length
from sacnav.navigation.selection import SelectionConfig
from sacnav.navigation.shield import ShieldConfig
from sacnav.navigation.state import NavState
from sacnav.planning import DWAConfig, PurePursuitConfig, path_length
from sacnav.provenance import code_commit, machine
from sacnav.sim.kinematics import body_velocity
from sacnav.training.checkpoint import CheckpointError


@dataclass
class EvaluateConfig:
    """Options of ``python -m sacnav.evaluate`` (``conf/evaluate.yaml``)."""

    controller: Any = "sac_astar"  # a name, a list of names, or "all"
    episodes: int = 100
    seed: int = 2_000_000  # episode k resets with seed + k (training evaluates from 1,000,000)
    scenario: str = "standard"
    min_distance: float = 8.0  # m, long_range: least start-goal distance
    checkpoint: str | None = None  # a training checkpoint, for the SAC controllers
    out: str = "outputs/eval"
    figures: bool = True
    figure_episodes: int = 2  # trajectory figures for the first this many episodes
    workers: int = 1  # processes running episodes side by side (results do not depend on it)
    # Run only these episodes of the test set (indices 0 .. episodes - 1), each as in the full
    # set: to re-check recorded rows (``python -m sacnav.study <study> --verify``). The summary
    # is then over these episodes alone.
    only: list[int] | None = None
    navigator: NavigatorConfig = field(default_factory=NavigatorConfig)
    dwa: DWAConfig = field(default_factory=DWAConfig)
    pure_pursuit: PurePursuitConfig = field(default_factory=PurePursuitConfig)
    shield: ShieldConfig = field(default_factory=ShieldConfig)  # the safety filter of the *_shield controllers
    recovery: RecoveryConfig = field(default_factory=RecoveryConfig)  # DWA when sac_astar(_shield) is stuck
    selection: SelectionConfig = field(default_factory=SelectionConfig)  # the critics choose the SAC command

    def validate(self) -> EvaluateConfig:
        if isinstance(self.controller, str):
            self.controller = [self.controller]
        self.controller = list(CONTROLLERS) if list(self.controller) == ["all"] else list(self.controller)
        for name in self.controller:
            if name not in CONTROLLERS:
                raise ConfigError(f"unknown controller {name!r}; valid choices: {', '.join(CONTROLLERS)} or all")
        if not self.controller:
            raise ConfigError("controller is empty; name at least one of " + ", ".join(CONTROLLERS))
        if self.episodes < 1:
            raise ConfigError(f"episodes must be >= 1, got {self.episodes!r}")
        if self.workers < 1:
            raise ConfigError(f"workers must be >= 1, got {self.workers!r}")
        if self.only is not None:
            bad = [k for k in self.only if not 0 <= k < self.episodes]
            if bad or not self.only or len(set(self.only)) != len(self.only):
                raise ConfigError(f"only must list distinct episode indices in [0, {self.episodes - 1}] "
                                  f"(episodes={self.episodes}), got {self.only!r}")
        if self.scenario not in SCENARIOS:
            raise ConfigError(f"unknown scenario {self.scenario!r}; valid choices: {', '.join(SCENARIOS)}")
        needs_policy = [c for c in self.controller if c in SAC_CONTROLLERS]
        if needs_policy and not self.checkpoint:
            raise ConfigError(f"controller {needs_policy[0]!r} needs a trained policy: pass checkpoint=PATH "
                              f"(a run's checkpoints/best.pt)")
        self.navigator.validate()
        self.dwa.validate()
        self.pure_pursuit.validate()
        self.shield.validate()
        self.recovery.validate()
        self.selection.validate()
        if self.selection.enabled and self.selection.critic is None and needs_policy \
                and not str(self.checkpoint).endswith(".pt"):
            raise ConfigError(f"selection.candidates={self.selection.candidates} needs the critics: checkpoint "
                              f"{self.checkpoint} holds the actor only; pass selection.critic=PATH (a .pt "
                              f"checkpoint of the same run, e.g. its weights.pt or checkpoints/best.pt)")
        return self


def deploy_preset(name: str, overrides: Sequence[str] = ()) -> EvaluateConfig:
    """The options of ``conf/deploy/<name>.yaml`` (e.g. ``hybrid``) over the defaults, as
    ``python -m sacnav.evaluate +deploy=<name>`` composes them, then ``overrides`` as
    ``key.sub=value`` (e.g. ``shield.moving_horizon=4.0``, read by
    :func:`sacnav.cliargs.parse_key_values`): for scripts
    that drive a controller the way the benchmark claims deploy it."""
    import yaml

    from sacnav.conf_store import CONF

    path = CONF / "deploy" / f"{name}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in (CONF / "deploy").glob("*.yaml"))
        raise ConfigError(f"unknown deploy preset {name!r}; valid choices: {', '.join(known)}")
    values = _merged(yaml.safe_load(path.read_text()) or {}, parse_key_values(overrides))
    config = from_dict(EvaluateConfig, values, prefix="deploy.")
    for part in (config.navigator, config.dwa, config.pure_pursuit, config.shield, config.recovery,
                 config.selection):
        part.validate()  # not validate(): a preset names no checkpoint
    return config


def _merged(base: dict, over: dict) -> dict:
    """``base`` with the nested mapping ``over`` laid over it, group by group."""
    out = dict(base)
    for key, value in over.items():
        out[key] = _merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


# ---------------------------------------------------------------------- one episode
@dataclass
class EpisodeRun:
    record: EpisodeRecord
    trajectory: np.ndarray  # (T, 3) poses, world frame
    via_points: np.ndarray  # (K, 2) every via-point handed out, in order
    seconds: float = 0.0  # wall time of the episode on the process that drove it (s)


def run_episode(env, controller: Controller, spec: EpisodeSpec, scenario: str, ref_length: float,
                on_step: Callable[[Any, Controller], None] | None = None) -> EpisodeRun:
    """Drive one episode of ``env`` (decoupled wheel-speed actions) with ``controller`` through
    :func:`sacnav.envs.rollout.rollout`; ``on_step(env, controller)`` is called after the reset and
    after every step (the demo draws its frames there)."""
    robot = env.config.robot
    state: NavState | None = None
    vias: list[np.ndarray] = []
    min_ped, discomfort, active_contacts = np.inf, 0, 0

    def act(_obs, _info) -> np.ndarray:
        assert state is not None
        return controller.act(state)

    def observe(_obs, info: dict, wheels, _reward: float) -> None:
        nonlocal state, min_ped, discomfort, active_contacts
        if wheels is None:  # the reset: at rest, and the navigator plans its first via-point
            zero = np.zeros(2)
            state = NavState(info["robot_pose"], zero, zero, env.ranges.copy(), info["goal"], 0.0)
            controller.reset(state)
        else:
            v, omega = body_velocity(wheels[0], wheels[1], robot)
            if info["collision_with"] == "pedestrian":
                assert state is not None
                # The robot's own share of the approach: the motion it commanded over the step (not
                # the pose it ended in, which a person walking into it pushes back), the people
                # held where they are at contact.
                dt = 1.0 / env.config.control_hz
                x, y, heading = state.pose
                mid = heading + 0.5 * float(omega) * dt
                driven = np.array([x + float(v) * dt * np.cos(mid), y + float(v) * dt * np.sin(mid),
                                   heading + float(omega) * dt])
                closing = env.min_pedestrian_distance(state.pose) - env.min_pedestrian_distance(driven)
                active_contacts += closing > ACTIVE_CLOSING
            state = NavState(info["robot_pose"], np.asarray(wheels, np.float64), np.array([v, omega]),
                             env.ranges.copy(), info["goal"], info["time"])
            discomfort += info["min_pedestrian_distance"] < DISCOMFORT_DISTANCE
        min_ped = min(min_ped, info["min_pedestrian_distance"])
        if controller.navigator is not None:
            target = controller.navigator.target
            if not vias or not np.array_equal(target, vias[-1]):
                vias.append(target.copy())
        if on_step is not None:
            on_step(env, controller)

    started = time.perf_counter()
    episode = rollout(env, act, seed=spec.seed, options=spec.options, on_step=observe)
    seconds = time.perf_counter() - started
    info = episode.info
    trajectory = np.asarray(env.trajectory)
    layout = env.layout
    navigator = controller.navigator
    record = EpisodeRecord(
        controller=controller.name, world=env.config.world, scenario=scenario, episode=spec.index, seed=spec.seed,
        outcome=episode.outcome, steps=env.steps, time=float(info["time"]),
        path_length=path_length(trajectory[:, :2]), reference_length=ref_length,
        start_goal_distance=float(np.hypot(*(layout.goal - layout.start[:2]))),
        min_pedestrian_distance=float(min_ped), discomfort_steps=int(discomfort),
        replans=navigator.replans if navigator else 0,
        final_distance=float(info["distance_to_goal"]), contact_steps=int(info.get("contact_steps", 0)),
        plan_failures=navigator.plan_failures if navigator else 0,
        plan_retries=navigator.plan_retries if navigator else 0, pedestrian_contacts_active=int(active_contacts),
        shield_steps=controller.interventions, fallback_steps=controller.fallback_steps,
        critic_picks=controller.critic_picks, relaxed_plans=navigator.relaxed_plans if navigator else 0)
    return EpisodeRun(record, trajectory, np.asarray(vias).reshape(-1, 2), seconds)


# ---------------------------------------------------------------------- the evaluation
def evaluation_env_config(env_raw: dict[str, Any], policy=None) -> EnvConfig:
    """The env of the evaluation: the world's config with wheel-speed (decoupled) actions; for a
    policy, its robot, lidar and control rate must match (the observation is the policy's own).
    The lidar's ``n_bins`` need not: the SAC controllers pool the raw rays into the policy's own
    bins (as the robot loop does), so a policy trained on another binning drives the same episodes."""
    env_config = env_config_from_dict(env_raw, action={"mode": "decoupled"})
    if policy is not None:
        trained = policy.env_config
        trained = replace(trained, lidar=replace(trained.lidar, n_bins=env_config.lidar.n_bins))
        keys = ("robot", "lidar", "control_hz", "physics_hz")
        wrong = [f"{k}: checkpoint {getattr(trained, k)!r}, evaluation {getattr(env_config, k)!r}"
                 for k in keys if getattr(trained, k) != getattr(env_config, k)]
        if wrong:
            raise CheckpointError(f"checkpoint {policy.path} does not fit this evaluation env: " + "; ".join(wrong)
                                  + " (override env.<key> to match the training run)")
    return env_config


def evaluate(config: EvaluateConfig, env_raw: dict[str, Any], progress: bool = True) -> dict[str, Any]:
    """Run every controller of ``config`` on the test set; write and return the results."""
    from sacnav.envs.nav_env import SkidSteerNavEnv

    config.validate()
    policy = None
    if any(c in SAC_CONTROLLERS for c in config.controller):
        from sacnav.policy import load_policy

        assert config.checkpoint is not None  # validate() asks for one with a SAC controller
        policy = load_policy(config.checkpoint)
        if policy.env_config is None:
            raise CheckpointError(f"checkpoint {config.checkpoint} was trained on a Gymnasium env "
                                  f"({policy.env_raw.get('id')}), not a sacnav world")
    env_config = evaluation_env_config(env_raw, policy)
    env = SkidSteerNavEnv(config=env_config)
    specs = make_test_set(env, config.scenario, config.episodes, config.seed, config.min_distance)
    if config.only is not None:
        specs = [specs[k] for k in sorted(config.only)]
    refs = []
    for spec in specs:
        env.reset(seed=spec.seed, options=spec.options or None)
        assert env.layout is not None  # set by reset()
        refs.append(reference_length(env.layout, env_config.robot.circumscribed_radius)[0])

    out = Path(config.out)
    runs: dict[str, list[EpisodeRun]] = {}
    if config.workers > 1:
        runs = _run_parallel(env_config, config, specs, refs)
    for name in config.controller:
        if name in runs:
            continue
        controller = make_controller(name, env_config, policy, config.navigator, config.dwa, config.pure_pursuit,
                                 config.shield, config.recovery, config.selection)
        iterator = zip(specs, refs, strict=True)
        if progress:
            from tqdm import tqdm

            iterator = tqdm(iterator, total=len(specs), desc=f"{name} {env_config.world}", leave=False)
        runs[name] = [run_episode(env, controller, spec, config.scenario, ref) for spec, ref in iterator]

    records = [r.record for rs in runs.values() for r in rs]
    summary = {name: summary_json(summarize(r.record for r in rs)) for name, rs in runs.items()}
    names = list(runs)
    comparisons = [paired_success([r.record for r in runs[a]], [r.record for r in runs[b]])
                   for i, a in enumerate(names) for b in names[i + 1:]]
    compute = {name: {"seconds": sum(r.seconds for r in rs), "steps": sum(r.record.steps for r in rs)}
               for name, rs in runs.items()}
    write_results(out, records, summary, env_config.world, config.scenario, comparisons, compute)
    if config.figures:
        from sacnav.navigation.figures import plot_summary, plot_trajectories

        fig_dir = out / "figures"
        tag = f"{env_config.world}_{config.scenario}"
        for k in range(min(config.figure_episodes, len(specs))):
            env.reset(seed=specs[k].seed, options=specs[k].options or None)
            assert env.layout is not None  # set by reset()
            plot_trajectories(env.layout, {n: {"trajectory": rs[k].trajectory, "via_points": rs[k].via_points,
                                               "outcome": rs[k].record.outcome} for n, rs in runs.items()},
                              fig_dir / f"trajectories_{tag}_ep{specs[k].index}.png",
                              f"{env_config.world}, {config.scenario}, episode {specs[k].index} "
                              f"(seed {specs[k].seed})")
        plot_summary(summary, fig_dir / f"summary_{tag}.png",
                     f"{env_config.world}, {config.scenario}, {len(specs)} episodes (95 % intervals)")
    return {"records": records, "summary": summary, "runs": runs}


def _run_chunk(name: str, env_config: EnvConfig, config: EvaluateConfig, specs: list[EpisodeSpec],
               refs: list[float]) -> list[EpisodeRun]:
    """A worker process's share of the episodes, with its own env, policy and controller."""
    import torch

    from sacnav.envs.nav_env import SkidSteerNavEnv

    torch.set_num_threads(1)  # one core per worker
    policy = None
    if name in SAC_CONTROLLERS:
        from sacnav.policy import load_policy

        assert config.checkpoint is not None  # validated before the workers start
        policy = load_policy(config.checkpoint)
    env = SkidSteerNavEnv(config=env_config)
    controller = make_controller(name, env_config, policy, config.navigator, config.dwa, config.pure_pursuit,
                                 config.shield, config.recovery, config.selection)
    return [run_episode(env, controller, spec, config.scenario, ref) for spec, ref in zip(specs, refs, strict=True)]


def _run_parallel(env_config: EnvConfig, config: EvaluateConfig, specs: list[EpisodeSpec],
                  refs: list[float]) -> dict[str, list[EpisodeRun]]:
    """Every controller's episodes dealt round-robin to ``config.workers`` fresh (spawned)
    processes. Every episode resets its env and controller from its own seed, so the results are
    those of one process."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    n = min(config.workers, len(specs))
    with ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn")) as pool:
        parts = {name: [pool.submit(_run_chunk, name, env_config, config, specs[k::n], refs[k::n]) for k in range(n)]
                 for name in config.controller}
        return {name: sorted((r for part in jobs for r in part.result()), key=lambda r: r.record.episode)
                for name, jobs in parts.items()}


SUMMARY_COLUMNS = ("success_rate", "collision_static_rate", "collision_pedestrian_rate",
                   "collision_pedestrian_active_rate", "timeout_rate", "navigation_time", "path_length", "spl",
                   "min_pedestrian_distance", "discomfort_frequency")


def summary_table(summary: dict[str, dict], world: str, scenario: str) -> str:
    """A markdown table of the summary: value [95 % interval] per metric."""

    def cell(e: dict) -> str:
        if not e["n"]:
            return "-"
        return f"{e['value']:.3g} [{e['low']:.3g}, {e['high']:.3g}]"

    head = "| controller | " + " | ".join(c.replace("_", " ") for c in SUMMARY_COLUMNS) + " |"
    lines = [f"{world}, {scenario}:", "", head, "|---" * (len(SUMMARY_COLUMNS) + 1) + "|"]
    for name, s in summary.items():
        n_ok = s["navigation_time"]["n"]
        cells = [cell(s[c]) + (f" (n={n_ok})" if c == "navigation_time" else "") for c in SUMMARY_COLUMNS]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def comparison_table(comparisons) -> str:
    """Paired success of every two controllers: where only one of them succeeded, and McNemar's p."""
    lines = ["| a | b | both | only a | only b | neither | p (McNemar exact) |", "|---" * 7 + "|"]
    for c in comparisons:
        lines.append(f"| {c.a} | {c.b} | {c.both} | {c.only_a} | {c.only_b} | {c.neither} | {c.p_value:.3g} |")
    return "\n".join(lines)


def _write_json(path: Path, entries: list) -> None:
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(entries, indent=2))
    tmp.replace(path)


def write_results(out: Path, records: list[EpisodeRecord], summary: dict[str, dict], world: str,
                  scenario: str, comparisons=(), compute: dict[str, dict] | None = None) -> None:
    """Merge into ``out/episodes.csv``, ``out/summary.json`` and ``out/comparisons.json``; append
    the tables to ``summary.md``. ``compute`` gives per controller the wall seconds its episodes
    took (summed over the processes that drove them) and their steps, recorded beside the metrics
    so that later plans can estimate an evaluation's time (``python -m sacnav.study --dry-run``)."""
    out.mkdir(parents=True, exist_ok=True)
    keys = {(r.controller, r.world, r.scenario) for r in records}
    csv_path = out / "episodes.csv"
    rows = []
    if csv_path.exists():
        with csv_path.open() as f:
            rows = [r for r in csv.DictReader(f) if (r["controller"], r["world"], r["scenario"]) not in keys]
    rows += [r.row() for r in records]
    columns = EpisodeRecord.columns()
    tmp = csv_path.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    tmp.replace(csv_path)

    json_path = out / "summary.json"
    entries = json.loads(json_path.read_text()) if json_path.exists() else []
    entries = [e for e in entries if (e["controller"], e["world"], e["scenario"]) not in keys]
    # Which code on which machine gave the figures (navigation times are simulated, but the
    # commit decides every number).
    made = {"code": code_commit(), "machine": machine()}
    entries += [{"controller": name, "world": world, "scenario": scenario,
                 "episodes": s["success_rate"]["n"], "metrics": s, **made,
                 **({"compute": compute[name]} if compute and name in compute else {})}
                for name, s in summary.items()]
    _write_json(json_path, entries)

    cmp_path = out / "comparisons.json"
    pairs = json.loads(cmp_path.read_text()) if cmp_path.exists() else []
    pairs = [p for p in pairs if not ((p["world"], p["scenario"]) == (world, scenario)
                                      and {p["a"], p["b"]} <= {k[0] for k in keys})]
    pairs += [{"world": world, "scenario": scenario, **asdict(c)} for c in comparisons]
    _write_json(cmp_path, pairs)

    table = summary_table(summary, world, scenario)
    if comparisons:
        table += "\n\nPaired success (same episodes):\n\n" + comparison_table(comparisons)
    with (out / "summary.md").open("a") as f:
        f.write(table + "\n\n")
    print(table)
