"""Checkpoints: written atomically, read without running code from the file.

A checkpoint is a dict of tensors and plain Python values saved with ``torch.save``. Writing goes
to a temporary file in the same directory, is flushed to disk, then renamed over the old file, so a
kill at any moment leaves either the old or the new checkpoint, never half of one. A write that
fails (disk full, no permission) removes its temporary file, leaves the old checkpoint as it was
and raises :class:`CheckpointError` naming the path; a kill leaves the temporary file behind, which
:func:`remove_stale_temporaries` clears. Reading uses ``torch.load(weights_only=True)``, which
refuses anything but tensors and plain containers.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import torch

from sacnav.errors import SacnavError

FORMAT = "sacnav-checkpoint"
VERSION = 1
_TMP_PREFIX = ".{}."  # temporary files: .<name>.<random>.tmp beside the checkpoint


class CheckpointError(SacnavError, RuntimeError):
    """A checkpoint is missing, corrupt, or does not fit the run that loads it (exit status 2)."""


class CheckpointWriteError(CheckpointError):
    """A checkpoint could not be written (disk full, permissions): a failure while running."""

    exit_code = 1


def save_checkpoint(state: dict[str, Any], path: str | Path) -> Path:
    """Atomically write ``state`` (tensors and plain values) to ``path``; raise
    :class:`CheckpointWriteError` naming ``path`` if the write fails, the old file left untouched."""
    path = Path(path)
    payload = {"format": FORMAT, "version": VERSION, **state}
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=_TMP_PREFIX.format(path.name), suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as f:
            torch.save(payload, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as err:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        # torch.save reports a failed write of the file object as a RuntimeError, the OS as OSError.
        if isinstance(err, Exception):
            raise CheckpointWriteError(f"could not write checkpoint {path} ({type(err).__name__}: {err}); the previous "
                                  f"checkpoint there, if any, is unchanged") from err
        raise
    return path


def networks_only(state: dict[str, Any]) -> dict[str, Any]:
    """The networks of a training checkpoint's ``state`` in float32, without optimiser state,
    replay buffer or counters: what ``init_from`` and :func:`sacnav.policy.load_policy` read,
    small enough for git."""
    model = {k: v.to(torch.float32) if v.is_floating_point() else v for k, v in state["agent"]["model"].items()}
    return {"meta": state["meta"], "agent": {"model": model}, "config": state["config"]}


def remove_stale_temporaries(directory: str | Path) -> list[Path]:
    """Delete the temporary files that writers killed mid-write left in ``directory``."""
    stale = sorted(Path(directory).glob(_TMP_PREFIX.format("*") + "*.tmp"))
    for p in stale:
        p.unlink(missing_ok=True)
    return stale


def load_checkpoint(path: str | Path) -> dict[str, Any]:
    """Read a checkpoint written by :func:`save_checkpoint`; raise :class:`CheckpointError` if it
    is missing, unreadable, or not a sacnav checkpoint of a known version."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"no checkpoint at {path}")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises several types for truncated or foreign files
        raise CheckpointError(f"checkpoint {path} is corrupt or not a sacnav checkpoint ({type(err).__name__}: "
                              f"{str(err).splitlines()[0] if str(err) else ''})") from err
    if not isinstance(state, dict) or state.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not a sacnav checkpoint")
    if state.get("version") != VERSION:
        raise CheckpointError(f"checkpoint {path} has format version {state.get('version')}, this sacnav reads "
                              f"{VERSION}")
    return state


def check_compatible(state: dict[str, Any], expected: dict[str, Any], path: str | Path) -> None:
    """Raise :class:`CheckpointError` naming every entry of ``state['meta']`` that differs."""
    meta = state.get("meta", {})
    wrong = [f"{k}: checkpoint {meta.get(k)!r}, this run {v!r}" for k, v in expected.items() if meta.get(k) != v]
    if wrong:
        raise CheckpointError(f"checkpoint {path} does not fit this run: " + "; ".join(wrong))
