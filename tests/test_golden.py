"""Golden tests: fixed-seed behaviour pinned before the codebase was reshaped (see
``tests/golden/cases.py``). A failure here means a change of behaviour: if it is intended (a bug
fixed), regenerate the files in that commit with ``tests/golden/make_golden.py`` and say why."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "golden"))

import cases


def _load(name: str) -> dict[str, np.ndarray]:
    with np.load(cases.GOLDEN / name, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


ENV_GOLDEN = _load("env_trajectories.npz")


@pytest.mark.parametrize("name,kwargs", cases.ENV_CASES, ids=[c[0] for c in cases.ENV_CASES])
def test_env_trajectory_unchanged(name, kwargs):
    got = cases.env_trajectory(kwargs)
    for key, value in got.items():
        want = ENV_GOLDEN[f"{name}/{key}"]
        assert value.shape == want.shape, f"{name}/{key}: shape {value.shape}, golden {want.shape}"
        if key in ("terminated", "truncated", "collision", "success"):
            np.testing.assert_array_equal(value, want, err_msg=f"{name}/{key}")
        else:
            np.testing.assert_allclose(value, want, rtol=1e-6, atol=1e-6, err_msg=f"{name}/{key}")


def test_sac_losses_unchanged():
    want = _load("sac_losses.npz")
    got = cases.sac_losses()
    assert set(got) == set(want)
    for key in want:
        # torch's CPU kernels differ per instruction set in the last bits; 40 updates keep that
        # far below 1e-4.
        np.testing.assert_allclose(got[key], want[key], rtol=1e-4, atol=1e-5, err_msg=key)


def test_evaluation_rows_unchanged():
    want = _load("evaluation_rows.npz")
    got = cases.evaluation_rows()
    for key, value in want.items():
        assert key in got, f"episodes.csv lost column {key!r}"
        if key in cases.EVAL_COLUMNS_EXACT or value.dtype.kind in "US":
            np.testing.assert_array_equal(got[key], value, err_msg=key)
        else:
            np.testing.assert_allclose(got[key], value, rtol=1e-6, atol=1e-6, err_msg=key)
