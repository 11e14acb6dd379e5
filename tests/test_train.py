"""The training workspace: configs, run directory, checkpoints, resume, learning."""

import csv
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir

from sacnav.conf_store import register_configs
from sacnav.config import ConfigError
from sacnav.training import Workspace, run_config_from_hydra
from sacnav.training.checkpoint import CheckpointError, load_checkpoint, save_checkpoint

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))
# A tiny, fast SAC on Pendulum for the mechanics tests.
TINY = ["env=gym", "agent.hidden=[32,32]", "agent.learning_starts=100", "agent.batch_size=32",
        "agent.buffer_size=2000", "eval.episodes=1", "logging.progress=false", "threads=1"]


def compose_run(overrides):
    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_every_experiment_composes_into_valid_configs(name):
    config = run_config_from_hydra(compose_run([f"+experiment={name}"]))
    assert config.train.total_steps > 0


def test_thesis_ablation_presets():
    setups = {name: run_config_from_hydra(compose_run([f"+experiment={name}"])).env
              for name in ("setup1_angle_decoupled", "setup2_sincos_decoupled", "setup3_sincos_coupled")}
    assert [e.observation.orientation for e in setups.values()] == ["angle", "sincos", "sincos"]
    assert [e.action.mode for e in setups.values()] == ["decoupled", "decoupled", "coupled"]
    assert [e.reward.mode for e in setups.values()] == ["eq4_7", "eq4_7", "eq4_6"]
    assert all(e.world == "empty" and not e.observation.lidar for e in setups.values())
    transfer = run_config_from_hydra(compose_run(["+experiment=transfer_restaurant", "init_from=a.pt"]))
    assert transfer.env.world == "restaurant" and transfer.train.init_from == "a.pt"


def test_thesis_defaults_and_experiment_rates():
    config = run_config_from_hydra(compose_run(["+experiment=action_freq_5hz"]))
    a = config.agent
    assert (a.hidden, a.actor_lr, a.buffer_size, a.batch_size, a.gamma) == ([512, 256, 128], 1e-4, 50_000, 128, 0.995)
    assert config.env.world == "two_rooms" and config.env.control_hz == 5
    assert config.env.observation.frame_stack == 4 and config.env.action.mode == "coupled"
    assert run_config_from_hydra(compose_run(["+experiment=action_freq_20hz"])).env.control_hz == 20
    obs = run_config_from_hydra(compose_run(["observation=eq4_1", "reward=eq4_6"])).env
    assert obs.observation.orientation == "angle" and obs.reward.mode == "eq4_6"


@pytest.mark.parametrize("overrides, match", [
    (["agent.batch_size=100000"], "larger than agent.buffer_size"),
    (["total_steps=-5"], "total_steps"),
    (["env.world=mars"], "valid choices"),
    (["agent.hidden=[]"], "agent.hidden"),
    (["env=gym", "shield.enabled=true"], "sacnav worlds only"),
    (["shield.enabled=true", "shield.horizon=0"], "shield.horizon"),
])
def test_bad_config_fails_before_training(overrides, match):
    with pytest.raises(ConfigError, match=match):
        run_config_from_hydra(compose_run(overrides))


def test_unknown_group_option_names_the_choices():
    with pytest.raises(Exception, match="eq4_6"):
        compose_run(["reward=eq9"])


def run_train(run_dir, *overrides, timeout=300):
    cmd = [sys.executable, "-m", "sacnav.train", f"hydra.run.dir={run_dir}", *TINY, *overrides]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=timeout)


def test_run_directory_layout(tmp_path):
    out = run_train(tmp_path, "total_steps=600", "eval.every=400")
    assert out.returncode == 0, out.stderr
    for name in (".hydra/config.yaml", "train.csv", "eval.csv", "checkpoints/last.pt", "checkpoints/best.pt"):
        assert (tmp_path / name).exists(), name
    assert list((tmp_path / "tb").glob("events.out.tfevents.*"))
    rows = list(csv.DictReader((tmp_path / "train.csv").open()))
    assert [int(r["step"]) for r in rows] == [200, 400, 600] and all(r["truncated"] == "1" for r in rows)
    evals = list(csv.DictReader((tmp_path / "eval.csv").open()))
    assert [int(r["step"]) for r in evals] == [400, 600]
    state = load_checkpoint(tmp_path / "checkpoints" / "last.pt")
    assert state["counters"]["step"] == 600 and state["buffer"]["size"] == 600
    assert not list((tmp_path / "checkpoints").glob("eval_*.pt"))  # eval.keep_weights is off by default


def test_keep_weights_writes_the_networks_of_every_evaluation(tmp_path):
    from sacnav.policy import load_policy

    out = run_train(tmp_path, "total_steps=600", "eval.every=400", "eval.keep_weights=true")
    assert out.returncode == 0, out.stderr
    ckpts = tmp_path / "checkpoints"
    assert sorted(p.name for p in ckpts.glob("eval_*.pt")) == ["eval_400.pt", "eval_600.pt"]
    kept, last = load_checkpoint(ckpts / "eval_600.pt"), load_checkpoint(ckpts / "last.pt")
    # The networks alone: no optimiser, buffer or counters, the same weights as the run's at that step.
    assert set(kept) - {"format", "version"} == {"meta", "agent", "config"} and set(kept["agent"]) == {"model"}
    assert kept["agent"]["model"].keys() == last["agent"]["model"].keys()
    for key, value in last["agent"]["model"].items():
        assert torch.equal(kept["agent"]["model"][key], value.to(torch.float32) if value.is_floating_point() else value)
    assert (ckpts / "eval_400.pt").stat().st_size < (ckpts / "last.pt").stat().st_size / 2
    early = load_checkpoint(ckpts / "eval_400.pt")["agent"]["model"]
    assert any(not torch.equal(early[k], v) for k, v in kept["agent"]["model"].items() if k.startswith("actor."))
    load_policy(ckpts / "eval_400.pt")  # what sacnav.evaluate checkpoint=... reads


def _actor_weights(run_dir):
    state = load_checkpoint(Path(run_dir) / "checkpoints" / "last.pt")
    return {k: v for k, v in state["agent"]["model"].items() if k.startswith("actor.")}


def test_kill_and_resume_gives_identical_weights(tmp_path):
    common = ["total_steps=2000", "checkpoint_every=200", "eval.every=0", "deterministic=true", "seed=5"]
    straight, killed = tmp_path / "straight", tmp_path / "killed"
    assert run_train(straight, *common).returncode == 0

    cmd = [sys.executable, "-m", "sacnav.train", f"hydra.run.dir={killed}", *TINY, *common]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ckpt = killed / "checkpoints" / "last.pt"
    deadline = time.time() + 120
    while not ckpt.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    stopped_at = load_checkpoint(ckpt)["counters"]["step"]
    assert stopped_at < 2000, "the run finished before it could be killed"

    out = run_train(killed, *common, "resume=true")
    assert out.returncode == 0, out.stderr
    a, b = _actor_weights(straight), _actor_weights(killed)
    assert a.keys() == b.keys()
    for key in a:
        assert torch.equal(a[key], b[key]), key
    # The logs match too, rows after the checkpoint written once.
    def returns(run):
        return [(r["step"], r["return"]) for r in csv.DictReader((run / "train.csv").open())]
    assert returns(straight) == returns(killed)


def test_resume_without_checkpoint_and_corrupt_checkpoints(tmp_path):
    out = run_train(tmp_path / "none", "total_steps=300", "resume=true")
    assert out.returncode != 0 and "no checkpoint" in out.stderr
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint at all")
    with pytest.raises(CheckpointError, match="corrupt"):
        load_checkpoint(bad)
    good = save_checkpoint({"meta": {"obs_dim": 3}}, tmp_path / "good.pt")
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(good.read_bytes()[:50])
    with pytest.raises(CheckpointError, match="corrupt"):
        load_checkpoint(truncated)
    torch.save({"weights": torch.zeros(2)}, tmp_path / "foreign.pt")
    with pytest.raises(CheckpointError, match="not a sacnav checkpoint"):
        load_checkpoint(tmp_path / "foreign.pt")


def test_checkpoint_write_is_atomic(tmp_path, monkeypatch):
    path = save_checkpoint({"x": torch.ones(3)}, tmp_path / "last.pt")

    def explode(*args, **kwargs):
        raise KeyboardInterrupt  # a kill in the middle of writing

    monkeypatch.setattr(torch, "save", explode)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint({"x": torch.zeros(3)}, path)
    assert torch.equal(load_checkpoint(path)["x"], torch.ones(3))
    assert [p.name for p in tmp_path.iterdir()] == ["last.pt"]  # no temporary left behind


def test_init_from_loads_weights_and_checks_shapes(tmp_path):
    assert run_train(tmp_path / "src", "total_steps=300").returncode == 0
    src = tmp_path / "src" / "checkpoints" / "last.pt"
    config = run_config_from_hydra(compose_run([*TINY, "total_steps=10", f"init_from={src}"]))
    ws = Workspace(config, tmp_path / "dst")
    loaded = load_checkpoint(src)["agent"]["model"]
    for key, value in ws.agent.state_dict().items():
        assert torch.equal(value, loaded[key]), key
    assert len(ws.buffer) == 0
    wrong = run_config_from_hydra(compose_run([*TINY, "agent.hidden=[16,16]", f"init_from={src}"]))
    with pytest.raises(CheckpointError, match="hidden"):
        Workspace(wrong, tmp_path / "dst2")


def test_actor_average_trains_the_same_and_deploys_the_average(tmp_path):
    """agent.actor_average changes what is deployed (evaluations, checkpoints' policy), not training."""
    from sacnav.policy import load_policy

    common = ["total_steps=600", "eval.every=300", "deterministic=true", "seed=3"]
    assert run_train(tmp_path / "plain", *common).returncode == 0
    out = run_train(tmp_path / "avg", *common, "agent.actor_average=0.01")
    assert out.returncode == 0, out.stderr

    def rows(run, name, drop):
        return [{k: v for k, v in r.items() if k not in drop} for r in csv.DictReader((run / name).open())]
    assert rows(tmp_path / "plain", "train.csv", {"wall_time"}) == rows(tmp_path / "avg", "train.csv", {"wall_time"})
    plain, avg = (load_checkpoint(tmp_path / r / "checkpoints" / "last.pt")["agent"]["model"] for r in ("plain", "avg"))
    for key, value in plain.items():
        assert torch.equal(value, avg[key]), key
    # The evaluations are the average's: other returns than the online actor's.
    assert rows(tmp_path / "plain", "eval.csv", set()) != rows(tmp_path / "avg", "eval.csv", set())
    policy = load_policy(tmp_path / "avg" / "checkpoints" / "last.pt")
    for name, value in policy.actor.state_dict().items():
        assert torch.equal(value, avg["actor_average." + name]), name
    assert not torch.equal(avg["actor_average.head.weight"], avg["actor.head.weight"])
    # A run that starts from it restarts the average from the actor that goes on learning.
    config = run_config_from_hydra(compose_run([*TINY, "total_steps=10", "agent.actor_average=0.01",
                                                f"init_from={tmp_path / 'avg' / 'checkpoints' / 'last.pt'}"]))
    ws = Workspace(config, tmp_path / "dst")
    for name, value in ws.agent.actor_average.state_dict().items():
        assert torch.equal(value, avg["actor." + name]), name
    plain_dst = Workspace(run_config_from_hydra(compose_run(
        [*TINY, "total_steps=10", f"init_from={tmp_path / 'avg' / 'checkpoints' / 'last.pt'}"])), tmp_path / "dst2")
    assert plain_dst.agent.actor_average is None


def test_learns_pendulum_with_the_real_agent_config(tmp_path):
    """The thesis agent (512-256-128, lr 1e-4, batch 128, gamma 0.995) on Pendulum-v1: a random
    policy scores about -1200 to -1500; after 5,000 steps SAC should be well above -800."""
    # One torch thread: the suite runs two test workers on two cores.
    overrides = ["env=gym", "total_steps=5000", "eval.every=0", "eval.episodes=5", "logging.progress=false",
                 "threads=1", "agent.learning_starts=500", f"hydra.run.dir={tmp_path}"]
    out = subprocess.run([sys.executable, "-m", "sacnav.train", *overrides], capture_output=True, text=True,
                         cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stderr
    final = list(csv.DictReader((tmp_path / "eval.csv").open()))[-1]
    assert float(final["return"]) > -800.0


def test_analysis_reads_run_directories(tmp_path):
    import numpy as np

    from sacnav.training.analysis import find_runs, load_run, rolling_mean

    assert run_train(tmp_path / "a", "total_steps=400", "eval.every=200").returncode == 0
    run = load_run(tmp_path / "a")
    np.testing.assert_array_equal(run.train["step"], [200, 400])
    assert run.config["env"]["id"] == "Pendulum-v1" and len(run.eval["return"]) == 2
    assert [r.name for r in find_runs(tmp_path)] == ["a"]
    np.testing.assert_allclose(rolling_mean(np.array([1.0, 3.0, 5.0, 7.0]), 2), [1.0, 2.0, 4.0, 6.0])
    with pytest.raises(FileNotFoundError, match="not a sacnav run"):
        load_run(tmp_path)


def test_multirun_sweep_writes_one_run_per_job(tmp_path):
    cmd = [sys.executable, "-m", "sacnav.train", "-m", f"hydra.sweep.dir={tmp_path}", *TINY, "total_steps=200",
           "eval.episodes=0", "seed=0,1", "agent.batch_size=16,32"]
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert out.returncode == 0, out.stderr
    runs = sorted(p.parent.name for p in tmp_path.glob("*/train.csv"))
    assert len(runs) == 4 and any("agent.batch_size=16" in r for r in runs)


def test_run_provenance_names_the_cpu_generation():
    """run_info.json's machine: the model name and, on Linux, the family and model numbers,
    which tell CPU generations with the same name apart."""
    import re

    from sacnav.provenance import machine

    info = machine()
    assert info["cpu"] and info["cores"] >= 1
    if Path("/proc/cpuinfo").exists():
        assert re.fullmatch(r"family \d+ model \d+", info["cpu_id"]), info["cpu_id"]
