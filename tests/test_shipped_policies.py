"""The policies shipped in policies/ load, act, and give back their recorded evaluation rows.

Each ``policies/<name>.npz`` comes with ``<name>.eval.csv``: ``episodes.csv`` of
``python -m sacnav.evaluate controller=[sac,sac_astar] checkpoint=policies/<name>.npz
env=<its world> scenario=standard episodes=4 figures=false``, written when it was shipped.
"""

import csv
from pathlib import Path

import numpy as np
import pytest

from sacnav.navigation.evaluation import EvaluateConfig, evaluate
from sacnav.policy import load_policy

POLICIES = sorted((Path(__file__).resolve().parents[1] / "policies").glob("*.npz"))
EXACT = ("controller", "world", "scenario", "episode", "seed", "outcome", "steps", "replans", "discomfort_steps",
         "contact_steps", "plan_failures", "plan_retries")


def test_policies_are_shipped_with_their_records():
    assert POLICIES, "policies/ holds no shipped policy"
    missing = [p.name for p in POLICIES if not p.with_suffix(".eval.csv").exists()]
    assert not missing, f"shipped without a recorded evaluation: {missing}"


@pytest.mark.parametrize("path", POLICIES, ids=lambda p: p.stem)
def test_shipped_policy_reproduces_its_recorded_rows(path, tmp_path):
    policy = load_policy(path)
    obs = np.zeros(policy.obs_dim, dtype=np.float32)
    action = policy.normalised(obs)
    assert action.shape == (policy.act_dim,) and np.all(np.abs(action) <= 1.0)
    assert policy.env_config is not None and np.all(np.abs(policy(obs)) <= policy.action_high)

    with path.with_suffix(".eval.csv").open() as f:
        want = list(csv.DictReader(f))
    world = want[0]["world"]
    config = EvaluateConfig(controller=["sac", "sac_astar"], checkpoint=str(path), scenario="standard",
                            episodes=len(want) // 2, figures=False, out=str(tmp_path))
    evaluate(config, {"world": world}, progress=False)
    with (tmp_path / "episodes.csv").open() as f:
        got = list(csv.DictReader(f))
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        for key, value in w.items():
            if key in EXACT:
                assert g[key] == value, f"{path.name} {w['controller']} episode {w['episode']}: {key}"
            else:
                np.testing.assert_allclose(float(g[key]), float(value), rtol=1e-6, atol=1e-6,
                                           err_msg=f"{path.name} {w['controller']} episode {w['episode']}: {key}")
