"""Every command's exit codes (sacnav.errors): 2 and one line for bad input, 1 for a failure while
running; and every training command the docs show composes as written."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, cwd=cwd, timeout=300)


BAD_INPUT = [
    (["sacnav.train", "total_steps=abc"], "sacnav.train: error: total_steps: Value 'abc' of type 'str' could not "
                                          "be converted to Integer"),
    (["sacnav.train", "total_steps=-1"], "sacnav.train: error: total_steps must be >= 1, got -1"),
    (["sacnav.train", "nosuchkey=1"], "sacnav.train: error: nosuchkey: Key 'nosuchkey' not in 'TrainSchema'"),
    (["sacnav.train", "env.task.max_episode_steps=2.5"], "sacnav.train: error: env.task.max_episode_steps: Value "
                                                         "'2.5' of type 'float' could not be converted to Integer"),
    (["sacnav.evaluate", "controller=bogus"], "sacnav.evaluate: error: unknown controller 'bogus'"),
    (["sacnav.evaluate", "controller=sac", "checkpoint=nope.pt"], "sacnav.evaluate: error: no checkpoint at nope.pt"),
    (["sacnav.evaluate", "episodes=many"], "sacnav.evaluate: error: episodes: Value 'many'"),
    (["sacnav.export", "checkpoint=nope.pt", "format=npz"], "sacnav.export: error: no checkpoint at nope.pt"),
    (["sacnav.export", "checkpoint=nope.pt", "format=tflite"], "sacnav.export: error: format must be one of onnx, npz"),
    (["sacnav.robot", "policy=nope.npz", "dry_run=true"], "sacnav.robot: error: no exported policy at nope.npz"),
    (["sacnav.robot.calibration", "fit", "csv=nope.csv", "out=x.json"],
     "sacnav.robot.calibration: error: no measurement file at nope.csv"),
    (["sacnav.demo", "episode=abc"], "sacnav.demo: error: episode: Value 'abc'"),
    (["sacnav.demo", "policy=nope.npz"], "sacnav.demo: error: no exported policy at nope.npz"),
    (["sacnav.demo", "navigator.via_spacing=-1"], "sacnav.demo: error: navigator.via_spacing must be > 0, got -1.0"),
    (["sacnav.demo", "recovery.patience=-1"], "sacnav.demo: error: recovery.patience must be a number >= 0, got -1.0"),
    (["sacnav.demo", "controller=dwa_astar", "recovery.patience=10"],
     "sacnav.demo: error: recovery.patience=10.0 turns on the recovery of sac_astar and sac_astar_shield; "
     "controller=dwa_astar has none"),
    (["sacnav.study", "thesis", "--claims", "9", "--dry-run"], "sacnav.study: error: unknown claims 9"),
]


@pytest.mark.parametrize("args,message", BAD_INPUT, ids=[" ".join(a) for a, _ in BAD_INPUT])
def test_bad_input_exits_2_with_one_line(args, message, tmp_path):
    extra = [f"hydra.run.dir={tmp_path}"] if args[0] in ("sacnav.train", "sacnav.demo", "sacnav.evaluate") else []
    out = _run(*args, *extra)
    assert out.returncode == 2, out.stdout + out.stderr
    lines = [line for line in (out.stdout + out.stderr).splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stdout + out.stderr
    assert lines[0].startswith(message), lines[0]


def test_a_failure_while_running_exits_1(tmp_path):
    blocker = tmp_path / "not_a_directory"
    blocker.write_text("")
    out = _run("sacnav.train", "env=gym", "total_steps=10", "agent.hidden=[8]", "logging.progress=false",
               f"hydra.run.dir={blocker}/run")
    assert out.returncode == 1, out.stdout + out.stderr


def _documented_train_commands() -> list[str]:
    texts = [p.read_text() for p in [ROOT / "README.md", ROOT / "experiments" / "README.md", *ROOT.glob("docs/*.md")]]
    found = set()
    for text in texts:
        for match in re.finditer(r"python -m sacnav\.train([^`|\n]*)", text):
            found.add(match.group(1).split("#")[0].strip())
    return sorted(found)


def _override(token: str) -> str | None:
    """A documented override as Hydra composes it: the first value of a sweep, placeholders filled."""
    if "=" not in token or token.startswith("-"):
        return None
    key, value = token.split("=", 1)
    if key.startswith("hydra."):
        return None
    value = value.split(",")[0] if not value.startswith("[") else value
    if "<" in value or value in ("S", "RUN/checkpoints/best.pt") or key == "init_from":
        value = "null" if key == "init_from" else ("0" if value == "S" else value)
    return f"{key}={value}"


@pytest.mark.parametrize("command", _documented_train_commands())
def test_documented_training_commands_compose(command):
    from hydra import compose, initialize_config_dir

    from sacnav.conf_store import CONF, register_configs
    from sacnav.training import run_config_from_hydra

    register_configs()
    overrides = [o for o in (_override(t) for t in command.split()) if o]
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=overrides)
    if str(cfg.get("init_from") or "").startswith("${hydra:"):
        cfg.init_from = None
    run_config_from_hydra(cfg)


def test_documented_run_keys_are_overridable():
    """Every ``key=value`` the training docs name for a run is accepted as written."""
    from hydra import compose, initialize_config_dir

    from sacnav.conf_store import CONF, register_configs
    from sacnav.training import run_config_from_hydra

    register_configs()
    for key in ("matmul_precision=medium", "threads=1", "deterministic=true", "resume=auto", "device=cpu",
                "checkpoint_every=1000", "eval.every=0", "logging.tensorboard=false", "agent.reward_scale=0.01"):
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            cfg = compose("config", overrides=[key])
        run_config_from_hydra(cfg)
