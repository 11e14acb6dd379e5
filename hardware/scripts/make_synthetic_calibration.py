"""Write the example PWM calibration data set: SYNTHETIC, made from the thesis's polynomial.

The thesis (section 5.7) fitted eq. 5.1 to PWM and speed measurements that it does not publish.
This script stands in for them: it evaluates eq. 5.1 at PWM -85..85 in steps of 5, three trials
each, with the input normalised as x = PWM / 85 (see sacnav/robot/calibration.py), and adds
Gaussian noise of 0.03 rad/s from a fixed seed. The result is for trying the fit and the robot
runtime's dry run only; a real robot needs its own measurements (hardware/README.md). Between
about PWM -37 and 37 eq. 5.1 dips below zero, where a real motor stalls; the data keep the
polynomial's values there, so that fitting them recovers eq. 5.1.

    .venv/bin/python hardware/scripts/make_synthetic_calibration.py
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from numpy.polynomial import Polynomial

from sacnav.robot.calibration import THESIS_DOMAIN, THESIS_EQ_5_1, fit, plot, read_measurements

HERE = Path(__file__).resolve().parent
DATA = HERE.parent / "data"
SEED = 51
NOISE = 0.03  # rad/s
TRIALS = 3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--csv", type=Path, default=DATA / "pwm_calibration_synthetic.csv")
    parser.add_argument("--calibration", type=Path, default=DATA / "pwm_calibration_synthetic.json")
    parser.add_argument("--plot", type=Path, default=DATA / "pwm_calibration_synthetic.png")
    args = parser.parse_args()

    rng = np.random.default_rng(SEED)
    thesis = Polynomial(THESIS_EQ_5_1, domain=THESIS_DOMAIN)
    pwm = np.repeat(np.arange(-85, 86, 5), TRIALS)
    speed = thesis(pwm) + rng.normal(0.0, NOISE, pwm.size)
    trial = np.tile(np.arange(1, TRIALS + 1), pwm.size // TRIALS)
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    with args.csv.open("w") as f:
        f.write("# SYNTHETIC example data, not measurements: thesis eq. 5.1 evaluated at x = pwm / 85, plus Gaussian\n"
                f"# noise of {NOISE} rad/s (seed {SEED}); made by hardware/scripts/make_synthetic_calibration.py. The\n"
                "# thesis's own measurements are not published. pwm: counts sent to both sides (sign = direction);\n"
                "# wheel_speed: rad/s; trial: repetition at that pwm.\n")
        f.write("pwm,wheel_speed,trial\n")
        for p, w, t in zip(pwm, speed, trial, strict=True):
            f.write(f"{p},{w:.4f},{t}\n")
    data = read_measurements(args.csv)
    calib = fit(data, degree=7, pwm_limit=85)
    calib.source = "hardware/data/pwm_calibration_synthetic.csv (SYNTHETIC, from thesis eq. 5.1)"
    calib.save(args.calibration)
    plot(calib, data, args.plot)
    print(f"{args.csv}\n{args.calibration}\n{args.plot}")


if __name__ == "__main__":
    main()
