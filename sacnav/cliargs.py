"""``key=value`` command-line arguments, the Hydra-like form of the export and robot commands.

``python -m sacnav.export checkpoint=run/checkpoints/best.pt format=onnx out=policy.onnx``

Dotted keys nest (``motors.left_bus=8`` gives ``{"motors": {"left_bus": 8}}``); values are YAML
(``true``, ``0x08``, ``[2.0, 1.0]``, ``null``), with ``1e-3``-style numbers read as floats.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from typing import Any

import yaml

from sacnav.errors import SacnavError, exit_codes


class UsageError(SacnavError, ValueError):
    """Bad command-line arguments."""


def parse_value(raw: str) -> Any:
    """A YAML scalar or list; plain strings stay strings."""
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError:
        return raw
    if isinstance(value, str):
        try:
            return float(value)  # YAML 1.1 leaves "1e-3" a string
        except ValueError:
            return value
    return value


def parse_key_values(argv: Sequence[str]) -> dict[str, Any]:
    """Nested dict from ``key=value`` arguments; :class:`UsageError` for anything else."""
    out: dict[str, Any] = {}
    seen: set[str] = set()
    for arg in argv:
        key, sep, raw = arg.partition("=")
        key = key.strip()
        if not sep or not key or any(not part for part in key.split(".")):
            raise UsageError(f"argument {arg!r} is not of the form key=value")
        if key in seen:
            raise UsageError(f"{key} is given twice")
        seen.add(key)
        node = out
        parts = key.split(".")
        for i, part in enumerate(parts[:-1]):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise UsageError(f"{'.'.join(parts[:i + 1])} is given both as a value and as a group")
            node = child
        if isinstance(node.get(parts[-1]), dict):
            raise UsageError(f"{key} is given both as a value and as a group")
        node[parts[-1]] = parse_value(raw)
    return out


def run_cli(main: Callable[[dict[str, Any]], int], argv: Sequence[str] | None, usage: str,
            prog: str | None = None) -> int:
    """Parse ``argv`` and call ``main(args)`` with sacnav's exit codes (:mod:`sacnav.errors`):
    ``usage`` for ``-h``/``--help``; one line and status 2 for bad input (any
    :class:`~sacnav.errors.SacnavError` of exit code 2: bad arguments, values, files)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if any(a in ("-h", "--help", "help") for a in argv):
        print(usage)
        return 0
    with exit_codes(prog or _prog(usage)):
        return main(parse_key_values(argv))


def _prog(usage: str) -> str:
    """``sacnav.export`` from ``usage: python -m sacnav.export ...``."""
    words = usage.split()
    return words[3] if words[1:3] == ["python", "-m"] and len(words) > 3 else "sacnav"
