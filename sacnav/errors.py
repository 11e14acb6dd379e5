"""sacnav's errors and the exit status of its commands.

Every command (``python -m sacnav.train``, ``.evaluate``, ``.export``, ``.demo``, ``.study``,
``.robot``, ``.robot.calibration``) exits with

- 0 when it did what was asked;
- 2 for bad input: a wrong option, value or type, a missing or unfitting file. One line on stderr,
  ``<command>: error: <what is wrong>``, no traceback;
- 1 for a failure while running (an exception with its traceback, or a :class:`SacnavError` whose
  ``exit_code`` is 1, such as a checkpoint that could not be written);
- 130 when interrupted with Ctrl-C (the shell's convention).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, NoReturn, TypeVar

T = TypeVar("T")


class SacnavError(Exception):
    """Base of sacnav's own errors; ``exit_code`` is the status a command exits with."""

    exit_code = 2


def reset_first(value: T | None) -> T:
    """``value``, set by an object's ``reset()``; a RuntimeError saying so when it was used before."""
    if value is None:
        raise RuntimeError("call reset() first")
    return value


def fail(prog: str, err: BaseException | str, code: int = 2) -> NoReturn:
    """Print ``<prog>: error: <err>`` as one line and exit with ``code``."""
    text = " ".join(str(err).split()) or type(err).__name__
    print(f"{prog}: error: {text}", file=sys.stderr)
    raise SystemExit(code)


@contextmanager
def exit_codes(prog: str) -> Iterator[None]:
    """Turn a :class:`SacnavError` raised inside into sacnav's exit status and one line."""
    try:
        yield
    except SacnavError as err:
        fail(prog, err, err.exit_code)


def run_hydra_app(prog: str, config_name: str, task: Callable[[Any], Any]) -> None:
    """Run ``task`` as the Hydra app ``config_name`` (``conf/``) with sacnav's exit codes.

    Before Hydra starts, the command line is composed once here, so that a wrong key, value or
    type (``total_steps=abc``) exits 2 with one line instead of Hydra's multi-line report and
    status 1; sweeps (``-m``) and Hydra's own flags go straight to Hydra, whose jobs validate
    each combination. Inside the task a :class:`SacnavError` exits with its code.
    """
    import hydra

    from sacnav.conf_store import CONF, register_configs

    register_configs()
    argv = sys.argv[1:]
    flags = ("-m", "--multirun", "-c", "--cfg", "--info", "-h", "--help", "--hydra-help", "-p", "--package",
             "--shell-completion", "-sc", "--run", "-r", "--resolve", "--config-path", "-cp", "--config-name", "-cn",
             "--config-dir", "-cd", "--experimental-rerun")
    if not any(a.split("=", 1)[0] in flags for a in argv):
        _precheck(prog, config_name, argv)

    def wrapped(cfg: Any) -> Any:
        with exit_codes(prog):
            return task(cfg)

    wrapped.__name__ = getattr(task, "__name__", "main")
    hydra.main(config_path=str(CONF), config_name=config_name, version_base="1.3")(wrapped)()


def _precheck(prog: str, config_name: str, overrides: list[str]) -> None:
    from hydra import compose, initialize_config_dir
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from sacnav.conf_store import CONF

    mine = [o for o in overrides if not o.lstrip("+~").startswith(("hydra.", "hydra/"))]
    try:
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            compose(config_name, overrides=mine)
    except (HydraException, OmegaConfBaseException) as err:
        fail(prog, _describe(err))


def _describe(err: BaseException) -> str:
    """One line from Hydra's and OmegaConf's errors: the key, then what is wrong with it."""
    from omegaconf.errors import OmegaConfBaseException

    cause: BaseException | None = err
    while cause is not None and not isinstance(cause, OmegaConfBaseException) and cause.__cause__ is not None:
        cause = cause.__cause__
    if isinstance(cause, OmegaConfBaseException) and getattr(cause, "full_key", None):
        msg = str(getattr(cause, "msg", cause)).splitlines()[0]
        return f"{cause.full_key}: {msg}"
    return str(err).splitlines()[0]
