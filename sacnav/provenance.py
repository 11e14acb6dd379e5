"""Where a result came from: the code commit and the machine, recorded beside every run.

Timings differ 3 to 5x between the CPUs this project runs on, so a run's wall time means
nothing without the CPU model next to it.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``; ``platform.processor()`` elsewhere)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def cpu_id() -> str:
    """``"family F model M"`` from ``/proc/cpuinfo`` (empty elsewhere): model names such as "AMD
    EPYC" cover generations 1.5x apart (Zen 2 is family 23, Zen 3 family 25)."""
    fields: dict[str, str] = {}
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            key = key.strip()
            if key in ("cpu family", "model") and key not in fields:
                fields[key] = value.strip()
            if not line.strip() and fields:
                break  # the first processor's block is enough
    except OSError:
        return ""
    return f"family {fields['cpu family']} model {fields['model']}" if len(fields) == 2 else ""


def code_commit(root: Path = ROOT) -> dict[str, Any]:
    """``{"commit": sha or None, "dirty": bool or None}`` of the git checkout holding the code."""
    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return out.stdout.strip() if out.returncode == 0 else None

    sha = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no", "--", "sacnav", "conf") if sha else None
    return {"commit": sha, "dirty": None if status is None else bool(status)}


def machine() -> dict[str, Any]:
    """CPU model, core count, OS and the versions that change numbers (Python, numpy, torch)."""
    info: dict[str, Any] = {"cpu": cpu_model(), "cpu_id": cpu_id(), "cores": os.cpu_count(),
                            "platform": platform.platform(), "python": sys.version.split()[0]}
    for name in ("numpy", "torch", "pymunk"):
        module = sys.modules.get(name)
        if module is not None:
            info[name] = getattr(module, "__version__", getattr(module, "version", "?"))
    return info
