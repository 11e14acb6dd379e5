"""PWM calibration: the fit on the example data, its inverse, bad measurement files, the CLI."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import Polynomial

from sacnav.robot import calibration as cal
from sacnav.robot.calibration import CalibrationError, Measurements, PwmCalibration
from sacnav.robot.motors import MotorDriver

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "hardware" / "data"
CSV = DATA / "pwm_calibration_synthetic.csv"


@pytest.fixture(scope="module")
def example():
    data = cal.read_measurements(CSV)
    return data, cal.fit(data, degree=7, pwm_limit=85)


def test_example_data_is_marked_synthetic():
    assert "SYNTHETIC" in CSV.read_text().splitlines()[0]
    assert "SYNTHETIC" in json.loads((DATA / "pwm_calibration_synthetic.json").read_text())["source"]


def test_fit_on_example_data_recovers_thesis_curve(example):
    _, calib = example
    assert calib.domain == (-85.0, 85.0) and calib.window == (-1.0, 1.0) and len(calib.coef) == 8
    pwm = np.linspace(-85, 85, 1001)
    thesis = Polynomial(cal.THESIS_EQ_5_1, domain=cal.THESIS_DOMAIN)
    # Noise 0.03 rad/s on 105 points: the fitted curve stays within about the noise of eq. 5.1.
    assert np.abs(calib.polynomial(pwm) - thesis(pwm)).max() < 0.04
    assert calib.rms_error == pytest.approx(0.03, abs=0.005)
    # The stall zone of eq. 5.1 ends near PWM 37.5 (x = 0.441), where its speed crosses zero.
    assert calib.branch(1).start == pytest.approx(37.5, abs=0.5)
    assert calib.branch(-1).start == pytest.approx(37.5, abs=0.5)
    assert calib.limits == (85, 85) and calib.max_speed[0] == pytest.approx(3.03, abs=0.05)


def test_committed_calibration_is_the_fit_of_the_committed_data(example):
    _, calib = example
    stored = PwmCalibration.load(DATA / "pwm_calibration_synthetic.json")
    np.testing.assert_allclose(stored.coef, calib.coef, rtol=1e-12, atol=1e-12)
    assert (stored.domain, stored.pwm_limit, stored.dead_band) == (calib.domain, calib.pwm_limit, calib.dead_band)


def exact_inverse(calib, w):
    """|PWM| on the branch where the fit equals |w|, by bisection on the polynomial itself."""
    out = np.zeros_like(w)
    for sign in (1, -1):
        br = calib.branch(sign)
        mask = sign * w > 0
        lo, hi = np.full(mask.sum(), br.start), np.full(mask.sum(), float(br.stop))
        target = np.abs(w[mask])
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            below = sign * calib.polynomial(sign * mid) < target
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        out[mask] = 0.5 * (lo + hi)
    return out


def test_inverse_round_trip_on_example_data(example):
    _, calib = example
    w = np.concatenate([np.linspace(-calib.max_speed[1], -calib.dead_band, 2000),
                        np.linspace(calib.dead_band, calib.max_speed[0], 2000)])
    pwm = calib.pwm(w)
    sign = np.sign(w).astype(int)
    starts = np.where(sign > 0, math.ceil(calib.branch(1).start), math.ceil(calib.branch(-1).start))
    expected = sign * np.clip(np.rint(exact_inverse(calib, w)), starts, 85)
    assert np.abs(pwm - expected).max() <= 1 and np.mean(pwm == expected) > 0.995
    # Back through the model: within half a PWM count's worth of speed.
    slope = np.abs(calib.polynomial.deriv()(np.linspace(-85, 85, 2001))).max()
    interior = np.abs(pwm) > starts
    assert np.abs(calib.wheel_speed(pwm) - w)[interior].max() <= 0.5 * slope + 1e-9


def test_inverse_dead_band_saturation_sign_and_limits():
    calib = cal.thesis_calibration(pwm_limit=85, dead_band=0.05)
    assert calib.pwm(0.0) == 0 and calib.pwm(0.049) == 0 and calib.pwm(-0.049) == 0
    assert calib.pwm(100.0) == 85 and calib.pwm(-100.0) == -85  # saturates, never beyond
    w = np.linspace(-6, 6, 4001)
    pwm = calib.pwm(w)
    np.testing.assert_array_equal(calib.pwm(-w), -pwm)  # eq. 5.1 is odd: the sign is restored exactly
    assert np.all(np.diff(pwm) >= 0)  # monotonic
    assert np.abs(pwm).max() == 85
    moving = pwm[pwm != 0]
    assert np.abs(moving).min() >= math.ceil(calib.branch(1).start)  # never a PWM in the stall zone
    assert pwm.dtype == np.int64 and calib.pwm([[1.0, -1.0]]).shape == (1, 2)
    with pytest.raises(ValueError, match="finite"):
        calib.pwm([1.0, math.nan])


def test_no_extrapolation_beyond_the_measured_range():
    calib = cal.thesis_calibration(pwm_limit=255)
    assert calib.limits == (85, 85)  # capped at the data's range, not the requested 255
    assert calib.wheel_speed(85) == pytest.approx(3.0302, abs=1e-4)
    with pytest.raises(ValueError, match="beyond the calibrated limit"):
        calib.wheel_speed(90)
    assert calib.wheel_speed(20) == 0.0  # stall zone: the polynomial's dip below zero is not a speed


def test_reverse_mirrors_forward_without_negative_measurements(example):
    data, _ = example
    forward = data.pwm >= 0
    calib = cal.fit(Measurements(data.pwm[forward], data.wheel_speed[forward]), degree=7, pwm_limit=85)
    assert calib.domain == (0.0, 85.0) and calib.branch(-1).mirrored and not calib.branch(1).mirrored
    w = np.linspace(0.05, 3.0, 50)
    np.testing.assert_array_equal(calib.pwm(-w), -calib.pwm(w))
    np.testing.assert_allclose(calib.wheel_speed(-calib.pwm(w)), -calib.wheel_speed(calib.pwm(w)))


def test_non_monotonic_fit_is_rejected(tmp_path):
    # Rises, falls between x = 0.38 and 0.73, rises again: not invertible.
    pwm = np.arange(0, 101, 5.0)
    speed = Polynomial([0, 1, -2, 1.2], domain=(0, 100), window=(0, 1))(pwm)
    path = tmp_path / "bumpy.csv"
    path.write_text("pwm,wheel_speed\n" + "".join(f"{p},{w}\n" for p, w in zip(pwm, speed, strict=True)))
    with pytest.raises(CalibrationError, match="not monotonic") as err:
        cal.fit(cal.read_measurements(path), degree=3)
    assert "PWM" in str(err.value)
    # The same check runs when a stored calibration is loaded.
    good = cal.thesis_calibration().to_dict()
    bad = {**good, "coef": [0, 1, -2, 1.2], "domain": [0, 100], "window": [0, 1]}
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    with pytest.raises(CalibrationError, match=r"bad\.json.*not monotonic"):
        PwmCalibration.load(tmp_path / "bad.json")


def test_fit_that_never_moves_forward_is_rejected():
    pwm = np.linspace(-85, 85, 30)
    with pytest.raises(CalibrationError, match="never reaches a positive"):
        cal.fit(Measurements(pwm, -pwm / 30), degree=1)


@pytest.mark.parametrize("text, match", [
    ("pwm,speed\n1,2\n", "missing column.*wheel_speed"),
    ("# only a comment\n", "no header"),
    ("pwm,wheel_speed\n", "no measurements"),
    ("pwm,wheel_speed\n10,0.1\n20,fast\n", r"line 3, column 'wheel_speed': 'fast' is not a number"),
    ("pwm,wheel_speed\n10,nan\n", "not a finite number"),
    ("pwm,wheel_speed\n10\n", "line 2: 1 fields"),
    ("pwm,wheel_speed\n300,1.0\n", "PWM 300 outside"),
])
def test_bad_measurement_files_are_rejected(tmp_path, text, match):
    path = tmp_path / "m.csv"
    path.write_text(text)
    with pytest.raises(CalibrationError, match=match):
        cal.read_measurements(path)


def test_too_few_points_for_the_degree(tmp_path):
    path = tmp_path / "few.csv"
    path.write_text("# five PWM values, measured twice\npwm,wheel_speed\n" + "".join(
        f"{p},{p / 30}\n" for p in (40, 50, 60, 70, 80) * 2))
    with pytest.raises(CalibrationError, match=r"at least 8 distinct PWM values.*has 5"):
        cal.fit(cal.read_measurements(path), degree=7)
    with pytest.raises(CalibrationError, match="no measurement file"):
        cal.read_measurements(tmp_path / "missing.csv")


def test_save_and_load_round_trip(tmp_path, example):
    _, calib = example
    path = calib.save(tmp_path / "c.json")
    back = PwmCalibration.load(path)
    w = np.linspace(-3, 3, 301)
    np.testing.assert_array_equal(back.pwm(w), calib.pwm(w))
    (tmp_path / "other.json").write_text(json.dumps({"format": "something-else", "version": 1}))
    with pytest.raises(CalibrationError, match="not a sacnav-pwm-calibration"):
        PwmCalibration.load(tmp_path / "other.json")


def test_cli_fit_and_show(tmp_path, capsys):
    out, png = tmp_path / "c.json", tmp_path / "c.png"
    assert cal.main(["fit", f"csv={CSV}", f"out={out}", f"plot={png}", "pwm_limit=85"]) == 0
    assert PwmCalibration.load(out).limits == (85, 85)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cal.main(["show", f"calibration={out}"]) == 0
    assert "PWM (counts)" in capsys.readouterr().out
    bad = tmp_path / "bad.csv"
    bad.write_text("pwm,speed\n1,2\n")
    with pytest.raises(SystemExit) as exit_info:
        cal.main(["fit", f"csv={bad}", f"out={out}"])
    assert exit_info.value.code == 2 and "missing column" in capsys.readouterr().err


class StepClock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t

    def sleep(self, dt):
        self.t += dt


def test_sweep_drives_each_pwm_and_writes_measurements(tmp_path):
    clock = StepClock()
    driver, bus = MotorDriver.fake(clock=clock)
    answers = iter(["", "0.5", "", "-0.45", "q"])
    out = cal.sweep(driver, [40, -40, 60], duration=1.0, wheel_radius=0.05, out=tmp_path / "sweep.csv",
                    ask=lambda prompt: next(answers), clock=clock, sleep=clock.sleep)
    data = cal.read_measurements(out)
    np.testing.assert_allclose(data.pwm, [40, -40])
    np.testing.assert_allclose(data.wheel_speed, [10.0, -9.0])  # distance / 1 s / 0.05 m
    commands = bus.commands(0x08)
    assert commands[-1][1:] == (0, 0)  # stopped at the end
    times = [t for t, a, _ in bus.writes if a == 0x08]
    # While driving, the command was repeated often enough for the Nanos' 250 ms watchdog.
    assert max(np.diff(times)[: len(times) // 2]) <= 0.1 + 1e-9
