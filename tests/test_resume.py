"""Runs that survive anything: logs from the start, failed checkpoint writes, CUDA generator
states, finished runs continued, and repeated kills (a short version of benchmarks/kill_soak.py)."""

import csv
import errno
import os
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir

from sacnav.conf_store import register_configs
from sacnav.training import Workspace, run_config_from_hydra
from sacnav.training.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from sacnav.training.workspace import EVAL_COLUMNS, TRAIN_COLUMNS

ROOT = Path(__file__).resolve().parents[1]
# A tiny, fast SAC on Pendulum (200-step episodes), as in test_train.py.
TINY = ["env=gym", "agent.hidden=[32,32]", "agent.learning_starts=100", "agent.batch_size=32",
        "agent.buffer_size=2000", "eval.episodes=1", "logging.progress=false", "threads=1"]


def workspace(run_dir, *overrides) -> Workspace:
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[*TINY, *overrides])
    return Workspace(run_config_from_hydra(cfg), run_dir)


def run_train(run_dir, *overrides, timeout=300, **kwargs):
    cmd = [sys.executable, "-m", "sacnav.train", f"hydra.run.dir={run_dir}", *TINY, *overrides]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=timeout, **kwargs)


def rows(path: Path, drop=("wall_time",)) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in drop} for r in csv.DictReader(path.open())]


def test_logs_exist_with_their_headers_before_the_first_episode_ends(tmp_path):
    ws = workspace(tmp_path, "logging.tensorboard=false")
    for name, columns in (("train.csv", TRAIN_COLUMNS), ("eval.csv", EVAL_COLUMNS)):
        with (tmp_path / name).open() as f:
            assert next(csv.reader(f)) == list(columns) and not f.read()
    ws.train_steps(250)  # one 200-step Pendulum episode: its row under that header
    assert list(rows(tmp_path / "train.csv", drop=())[0]) == list(TRAIN_COLUMNS)
    assert [r["step"] for r in rows(tmp_path / "train.csv")] == ["200"]


def test_a_kill_during_log_truncation_or_a_cut_row_loses_nothing(tmp_path):
    from sacnav.training.logger import CSVLog

    path = tmp_path / "train.csv"
    path.write_text("step,return\n100,1.5\n200,2.5\n300,3.5\n40")  # the last row cut short by a kill
    log = CSVLog(path, resume_step=250, fields=("step", "return"))
    assert path.read_text().splitlines() == ["step,return", "100,1.5", "200,2.5"]
    log.write({"step": 300, "return": 3.0})
    assert path.read_text().splitlines()[-1] == "300,3.0"
    assert not list(tmp_path.glob(".*.tmp"))


@pytest.mark.parametrize("where", ["fsync", "replace", "mkstemp"])
def test_failed_checkpoint_write_keeps_the_previous_one_and_names_the_path(tmp_path, monkeypatch, where):
    path = save_checkpoint({"x": torch.ones(3)}, tmp_path / "last.pt")

    def disk_full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    def denied(*args, **kwargs):
        raise PermissionError(errno.EACCES, "Permission denied")

    target = {"fsync": (os, "fsync", disk_full), "replace": (os, "replace", denied),
              "mkstemp": (tempfile, "mkstemp", denied)}[where]
    monkeypatch.setattr(*target)
    with pytest.raises(CheckpointError, match=f"could not write checkpoint {path}") as err:
        save_checkpoint({"x": torch.zeros(3)}, path)
    assert ("No space left" if where == "fsync" else "Permission denied") in str(err.value)
    monkeypatch.undo()
    assert torch.equal(load_checkpoint(path)["x"], torch.ones(3))
    assert [p.name for p in tmp_path.iterdir()] == ["last.pt"]


def test_training_stops_when_the_disk_fills_and_keeps_the_last_good_checkpoint(tmp_path):
    """A real failed write: the file size limit (RLIMIT_FSIZE) lets the checkpoints of the first
    steps through, then a growing replay buffer makes one too large; the OS refuses the write."""
    limit = 125_000  # bytes; the checkpoint at step 200 is about 103 kB, and grows 8 kB per 200 steps

    def small_disk():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    out = run_train(tmp_path, "total_steps=3000", "checkpoint_every=200", "eval.every=0",
                    preexec_fn=small_disk)
    ckpt = tmp_path / "checkpoints" / "last.pt"
    assert out.returncode != 0
    assert f"could not write checkpoint {ckpt}" in out.stderr
    state = load_checkpoint(ckpt)
    assert 200 <= state["counters"]["step"] < 3000
    assert [p.name for p in ckpt.parent.iterdir()] == ["last.pt"]  # no temporary file left behind
    # The run continues from there once the disk has room again.
    out = run_train(tmp_path, "total_steps=3000", "checkpoint_every=200", "eval.every=0", "resume=true")
    assert out.returncode == 0, out.stderr
    assert load_checkpoint(ckpt)["counters"]["step"] == 3000


def test_cuda_generator_states_are_saved_and_restored(tmp_path, monkeypatch):
    """No GPU here: a fake torch.cuda with two devices stands in, to run the code path."""
    ws = workspace(tmp_path, "logging.tensorboard=false")
    assert ws.state()["rng"]["cuda"] is None  # CPU-only: nothing to save
    states = [torch.arange(16, dtype=torch.uint8), torch.arange(16, 32, dtype=torch.uint8)]
    restored = []
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    monkeypatch.setattr(torch.cuda, "device_count", lambda: 2)
    monkeypatch.setattr(torch.cuda, "get_rng_state_all", lambda: [s.clone() for s in states])
    monkeypatch.setattr(torch.cuda, "set_rng_state_all", lambda new: restored.extend(new))
    ws.save("last")
    saved = load_checkpoint(tmp_path / "checkpoints" / "last.pt")["rng"]["cuda"]
    assert all(torch.equal(a, b) for a, b in zip(saved, states, strict=True))
    ws._resume()
    assert len(restored) == 2 and all(torch.equal(a, b) for a, b in zip(restored, states, strict=True))
    # Resumed where CUDA is missing: a warning, and the CPU state still restored.
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    restored.clear()
    ws._resume()
    assert not restored


def _actor(run_dir):
    state = load_checkpoint(Path(run_dir) / "checkpoints" / "last.pt")
    return {k: v for k, v in state["agent"]["model"].items() if k.startswith("actor.")}


def test_a_finished_run_given_more_steps_continues_its_last_episode(tmp_path):
    """1,900 steps end 100 steps into Pendulum's tenth episode; continued to 2,500 the run must
    finish that episode and then match a run of 2,500 steps from the start."""
    common = ["checkpoint_every=200", "eval.every=0", "deterministic=true", "seed=2", "logging.tensorboard=false"]
    straight, grown = tmp_path / "straight", tmp_path / "grown"
    assert run_train(straight, "total_steps=2500", *common).returncode == 0
    assert run_train(grown, "total_steps=1900", *common).returncode == 0
    out = run_train(grown, "total_steps=2500", "resume=true", *common)
    assert out.returncode == 0 and "could not rebuild" not in out.stderr, out.stderr
    a, b = _actor(straight), _actor(grown)
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert rows(straight / "train.csv") == rows(grown / "train.csv")
    # The evaluations: the finished run's own final one at 1,900, then the same last one.
    assert [r["step"] for r in rows(grown / "eval.csv")] == ["1900", "2500"]
    assert rows(grown / "eval.csv")[-1] == rows(straight / "eval.csv")[-1]


def test_repeated_kills_leave_a_run_identical_to_an_uninterrupted_one(tmp_path):
    """Three SIGKILLs (during an update, an evaluation and a checkpoint write) and one after the
    final checkpoint; see benchmarks/kill_soak.py for the ten-kill soak."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import kill_soak

    report = kill_soak.soak(tmp_path, kills=["update:60", "eval:5", "checkpoint:2:0.5"], kill_at_finish=True,
                            total_steps=1200, seed=1)
    assert report["kills_done"] == 4, report
    assert report["mismatches"] == [], report["mismatches"]
