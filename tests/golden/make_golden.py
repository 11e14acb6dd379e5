"""Write the golden files from the code on the import path (run once, at the commit to pin):

    PYTHONPATH=<checkout> python tests/golden/make_golden.py

Regenerate only in a commit that changes behaviour on purpose, and say in it what changed and why.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cases


def main() -> None:
    import sacnav
    from sacnav.provenance import code_commit

    out = cases.GOLDEN
    envs = {name: cases.env_trajectory(kwargs) for name, kwargs in cases.ENV_CASES}
    np.savez_compressed(out / "env_trajectories.npz",
                        **{f"{name}/{k}": v for name, arrays in envs.items() for k, v in arrays.items()})
    np.savez_compressed(out / "sac_losses.npz", **cases.sac_losses())
    np.savez_compressed(out / "evaluation_rows.npz", **cases.evaluation_rows())
    source = {"sacnav": str(Path(sacnav.__file__).parent), **code_commit(Path(sacnav.__file__).parents[1])}
    (out / "SOURCE.json").write_text(json.dumps(source, indent=2) + "\n")
    print(f"golden files from {source}")


if __name__ == "__main__":
    main()
