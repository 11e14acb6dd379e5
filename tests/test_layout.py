"""The package's shape (docs/architecture.md): concerns in folders, only entry points and shared
types at the top, and old module names that say where they went."""

import importlib
from pathlib import Path

import pytest

import sacnav

PACKAGE = Path(sacnav.__file__).resolve().parent
TOP_LEVEL = {"__init__", "cliargs", "conf_store", "config", "demo", "errors", "evaluate", "export", "policy",
             "provenance", "train"}
CONCERNS = {"agents", "envs", "navigation", "planning", "robot", "sim", "study", "training"}


def test_top_level_holds_only_entry_points_and_shared_modules():
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    folders = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    assert modules == TOP_LEVEL, "a new top-level module: put it in its concern's folder (docs/architecture.md)"
    assert folders == CONCERNS


@pytest.mark.parametrize("old", sorted(sacnav.MOVED_MODULES))
def test_a_moved_module_names_its_new_place(old):
    with pytest.raises(ModuleNotFoundError, match=f"{old} has moved: import from sacnav\\.") as error:
        importlib.import_module(old)
    new = sacnav.MOVED_MODULES[old].split()[0]
    importlib.import_module(new)  # and the new place imports
    assert error.value.name == old


def test_unrelated_missing_modules_still_fail_plainly():
    with pytest.raises(ModuleNotFoundError, match=r"No module named 'sacnav\.nonexistent'"):
        importlib.import_module("sacnav.nonexistent")
