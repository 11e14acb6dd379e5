"""PWM calibration: the polynomial from PWM counts to wheel speed, and its inverse for the controller.

The thesis (section 5.7, eq. 5.1) drove the robot at a series of PWM values, measured its speed
and fitted a degree-7 polynomial from PWM to wheel speed. Its coefficients are O(1), so its input
was normalised: eq. 5.1 is odd to rounding (even coefficients ~1e-15), which fits data measured
symmetrically over PWM -85..85 and mapped onto [-1, 1], numpy's ``Polynomial.fit`` convention.
:data:`THESIS_EQ_5_1` holds it with that reading, wheel speeds in rad/s.

Measurements (CSV, ``#`` lines are comments, one header line, extra columns ignored):

    pwm           signed PWM counts sent to both sides (-255..255; sign = direction)
    wheel_speed   the wheel speed measured at that PWM, rad/s (the chassis speed in m/s
                  divided by the wheel radius, 0.055 m, when driving straight)

:func:`fit` fits ``Polynomial.fit(pwm, wheel_speed, degree)`` and keeps its domain and window.
:class:`PwmCalibration` inverts it on the monotonic branch of each direction only: from the PWM
where the fitted speed crosses zero (below it the motor stalls, and a polynomial through the stall
wiggles) up to the PWM limit, which never exceeds the largest measured PWM, so nothing is
extrapolated. Speeds under the dead band give PWM 0; speeds beyond the branch saturate at the
limit; the sign is restored. Without measurements at negative PWM the reverse direction mirrors
the forward one.

    python -m sacnav.robot.calibration fit csv=hardware/data/pwm_calibration_synthetic.csv \\
        out=calibration.json plot=calibration.png
    python -m sacnav.robot.calibration show calibration=calibration.json
    python -m sacnav.robot.calibration sweep out=measurements.csv   # on the robot
"""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.polynomial import Polynomial

from sacnav.errors import SacnavError
from sacnav.robot.packet import PWM_MAX

FORMAT = "sacnav-pwm-calibration"
VERSION = 1
PWM_COLUMN, SPEED_COLUMN = "pwm", "wheel_speed"

# Thesis eq. 5.1, ascending powers of x = PWM / 85 (the normalised input; see the module doc).
THESIS_EQ_5_1 = (4.245e-16, -1.174, -3.77e-15, 6.533, 5.669e-15, -2.665, -1.781e-15, 0.3362)
THESIS_DOMAIN = (-85.0, 85.0)  # PWM counts: the thesis measured "up to the 85th PWM value"

_GRID = 4097  # samples of a branch for the monotonicity check
_TABLE = 2049  # samples of the inverse lookup table


class CalibrationError(SacnavError, ValueError):
    """Bad measurements, or a fit that cannot be inverted safely."""


@dataclass
class Measurements:
    """PWM counts and the wheel speeds (rad/s) measured at them."""

    pwm: np.ndarray
    wheel_speed: np.ndarray
    source: str = ""


def read_measurements(path: str | Path) -> Measurements:
    """Read a measurement CSV (see the module doc); :class:`CalibrationError` naming the problem
    for a missing file or column, a short row, a non-numeric or non-finite value, or a PWM
    outside +-255."""
    path = Path(path)
    if not path.is_file():
        raise CalibrationError(f"no measurement file at {path}")
    with path.open(newline="") as f:
        lines = [(n, line) for n, line in enumerate(f, 1) if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise CalibrationError(f"{path}: no header and no data")
    rows = list(csv.reader(line for _, line in lines))
    header = [h.strip().lower() for h in rows[0]]
    missing = [c for c in (PWM_COLUMN, SPEED_COLUMN) if c not in header]
    if missing:
        raise CalibrationError(f"{path}: missing column(s) {', '.join(missing)}; found {', '.join(header) or 'none'}. "
                               f"Expected '{PWM_COLUMN}' (PWM counts) and '{SPEED_COLUMN}' (rad/s)")
    cols = header.index(PWM_COLUMN), header.index(SPEED_COLUMN)
    values = np.empty((len(rows) - 1, 2))
    for i, ((line_no, _), row) in enumerate(zip(lines[1:], rows[1:], strict=True)):
        if len(row) < len(header):
            raise CalibrationError(f"{path}, line {line_no}: {len(row)} fields, the header has {len(header)}")
        for j, (col, name) in enumerate(zip(cols, (PWM_COLUMN, SPEED_COLUMN), strict=True)):
            text = row[col].strip()
            try:
                value = float(text)
            except ValueError:
                raise CalibrationError(f"{path}, line {line_no}, column '{name}': {text!r} is not a number") from None
            if not math.isfinite(value):
                raise CalibrationError(f"{path}, line {line_no}, column '{name}': {text!r} is not a finite number")
            values[i, j] = value
    if not len(values):
        raise CalibrationError(f"{path}: a header but no measurements")
    bad = np.abs(values[:, 0]) > PWM_MAX
    if bad.any():
        line_no = lines[1 + int(np.argmax(bad))][0]
        raise CalibrationError(f"{path}, line {line_no}: PWM {values[bad][0, 0]:g} outside the Nano's "
                               f"+-{PWM_MAX} counts")
    return Measurements(values[:, 0], values[:, 1], str(path))


@dataclass
class _Branch:
    """One direction's invertible part: |PWM| in [start, stop] -> |speed| increasing."""

    start: float  # counts, where the fitted speed crosses zero (or the smallest measured |PWM|)
    stop: int  # counts, the limit
    pwm: np.ndarray  # |PWM| samples, increasing
    speed: np.ndarray  # |speed| at them, strictly increasing (rad/s)
    mirrored: bool  # taken from the other direction (no measurements in this one)


@dataclass
class PwmCalibration:
    """A fitted PWM-to-wheel-speed polynomial and its safe inverse.

    Attributes:
        coef: coefficients in the window variable, ascending (numpy ``Polynomial`` convention).
        domain: the PWM range (counts) mapped linearly onto ``window``: the measured range.
        window: the normalised input range, (-1, 1) for ``Polynomial.fit``.
        pwm_limit: the largest |PWM| (counts) the inverse returns; capped at the measured range
            in each direction.
        dead_band: wheel speeds below this (rad/s) give PWM 0.
        source, rms_error, n_points: where the fit came from, its RMS residual (rad/s), and how many
            measurements it used (informative).

    Raises :class:`CalibrationError` when built (or loaded) from a fit that is not monotonic on the
    branch it must invert, or never reaches a positive speed.
    """

    coef: tuple[float, ...]
    domain: tuple[float, float]
    window: tuple[float, float] = (-1.0, 1.0)
    pwm_limit: int = PWM_MAX
    dead_band: float = 0.05
    source: str = ""
    rms_error: float | None = None
    n_points: int | None = None
    _branches: dict[int, _Branch] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.coef = tuple(float(c) for c in self.coef)
        self.domain = (float(self.domain[0]), float(self.domain[1]))
        self.window = (float(self.window[0]), float(self.window[1]))
        if not self.coef or not all(math.isfinite(c) for c in self.coef):
            raise CalibrationError(f"calibration coefficients must be finite numbers, got {self.coef}")
        if not (math.isfinite(self.domain[0]) and math.isfinite(self.domain[1]) and self.domain[0] < self.domain[1]):
            raise CalibrationError(f"calibration domain must be (low, high) PWM with low < high, got {self.domain}")
        if self.window[0] >= self.window[1]:
            raise CalibrationError(f"calibration window must be (low, high) with low < high, got {self.window}")
        if not isinstance(self.pwm_limit, int) or not 1 <= self.pwm_limit <= PWM_MAX:
            raise CalibrationError(f"pwm_limit must be an integer in 1..{PWM_MAX} counts, got {self.pwm_limit!r}")
        if not (math.isfinite(self.dead_band) and self.dead_band >= 0):
            raise CalibrationError(f"dead_band must be a finite speed >= 0 (rad/s), got {self.dead_band!r}")
        self.polynomial = Polynomial(self.coef, domain=self.domain, window=self.window)
        forward = self._branch(+1)
        backward = self._branch(-1)
        if forward is None and backward is None:
            raise CalibrationError(f"calibration domain {self.domain} covers no PWM away from zero")
        self._branches = {+1: forward or _mirror(backward), -1: backward or _mirror(forward)}

    # ------------------------------------------------------------------ construction
    def _branch(self, sign: int) -> _Branch | None:
        lo, hi = self.domain
        extent = hi if sign > 0 else -lo  # largest measured |PWM| in this direction
        if extent < 1.0:
            return None
        stop = min(self.pwm_limit, math.floor(extent))
        start_min = max(0.0, lo if sign > 0 else -hi)  # smallest measured |PWM| in this direction
        name = "forward (positive PWM)" if sign > 0 else "reverse (negative PWM)"
        if stop <= start_min:
            raise CalibrationError(f"{name}: PWM limit {stop} is not above the smallest measured PWM {start_min:g}")
        u = np.linspace(start_min, stop, _GRID)
        speed = sign * self.polynomial(sign * u)
        if speed[-1] <= 0:
            raise CalibrationError(f"{name}: the fit never reaches a {'positive' if sign > 0 else 'negative'} wheel "
                                   f"speed up to PWM {sign * stop} (speed there {sign * speed[-1]:.3g} rad/s); check "
                                   f"the signs of the measurements")
        nonpositive = np.flatnonzero(speed <= 0)
        start = start_min if not nonpositive.size else self._zero(sign, u[nonpositive[-1]], u[nonpositive[-1] + 1])
        slope = self.polynomial.deriv()(sign * u)  # d|speed|/d|PWM|
        on_branch = u >= start
        falling = on_branch & (slope <= 0)
        if falling.any():
            where = u[falling]
            raise CalibrationError(
                f"{name}: the fit is not monotonic where it must be inverted: the wheel speed falls with PWM between "
                f"{sign * where[0]:.1f} and {sign * where[-1]:.1f} counts (the branch runs from PWM {sign * start:.1f} "
                f"to {sign * stop}); measure more points there or fit a lower degree")
        table_pwm = np.linspace(start, stop, _TABLE)
        table_speed = sign * self.polynomial(sign * table_pwm)
        table_speed[0] = max(table_speed[0], 0.0)  # the zero crossing, up to rounding
        if not np.all(np.diff(table_speed) > 0):
            raise CalibrationError(f"{name}: the fitted wheel speed is too flat to invert between PWM "
                                   f"{sign * start:.1f} and {sign * stop}")
        return _Branch(float(start), int(stop), table_pwm, table_speed, False)

    def _zero(self, sign: int, a: float, b: float) -> float:
        """|PWM| in [a, b] where the fitted speed crosses zero (bisection)."""
        for _ in range(60):
            mid = 0.5 * (a + b)
            if sign * self.polynomial(sign * mid) <= 0:
                a = mid
            else:
                b = mid
        return b

    # ------------------------------------------------------------------ use
    def branch(self, sign: int) -> _Branch:
        """The invertible branch for forward (+1) or reverse (-1) commands."""
        return self._branches[1 if sign >= 0 else -1]

    @property
    def max_speed(self) -> tuple[float, float]:
        """Largest wheel speed magnitude (rad/s) reachable forward and in reverse, at the limits."""
        return float(self._branches[1].speed[-1]), float(self._branches[-1].speed[-1])

    @property
    def limits(self) -> tuple[int, int]:
        """Largest |PWM| (counts) the inverse gives forward and in reverse."""
        return self._branches[1].stop, self._branches[-1].stop

    def pwm(self, wheel_speed: np.ndarray | float) -> np.ndarray:
        """Integer PWM counts (sign = direction) for wheel speeds in rad/s, any shape.

        Zero inside the dead band; on the monotonic branch otherwise, saturated at the limit;
        never outside ``+-pwm_limit``. ``ValueError`` for a non-finite speed.
        """
        w = np.asarray(wheel_speed, dtype=np.float64)
        if not np.all(np.isfinite(w)):
            raise ValueError(f"wheel speeds must be finite, got {w.tolist()}")
        out = np.zeros(w.shape, dtype=np.int64)
        for sign in (1, -1):
            br = self._branches[sign]
            mask = (sign * w >= self.dead_band) & (sign * w > 0)
            if mask.any():
                magnitude = np.interp(np.abs(w[mask]), br.speed, br.pwm)
                # Nonzero commands stay on the branch: at least the first PWM that moves the wheel.
                magnitude = np.clip(np.rint(magnitude), math.ceil(br.start - 1e-9), br.stop)
                out[mask] = sign * magnitude.astype(np.int64)
        return out

    def wheel_speed(self, pwm: np.ndarray | float) -> np.ndarray:
        """The modelled wheel speed (rad/s) at PWM counts: zero where the motor stalls (below the
        branch), the fit on the branch. ``ValueError`` beyond the limits (no extrapolation)."""
        p = np.asarray(pwm, dtype=np.float64)
        if not np.all(np.isfinite(p)):
            raise ValueError(f"PWM must be finite, got {p.tolist()}")
        out = np.zeros(p.shape)
        for sign in (1, -1):
            br = self._branches[sign]
            magnitude = sign * p
            if np.any(magnitude > br.stop):
                raise ValueError(f"PWM {p[magnitude > br.stop].tolist()} beyond the calibrated limit "
                                 f"{sign * br.stop}")
            mask = magnitude >= br.start
            out[mask] = sign * np.interp(magnitude[mask], br.pwm, br.speed)
        return out

    # ------------------------------------------------------------------ files
    def to_dict(self) -> dict[str, Any]:
        data = {k: v for k, v in asdict(self).items() if not k.startswith("_")}
        return {"format": FORMAT, "version": VERSION, "degree": len(self.coef) - 1,
                "units": {"pwm": "counts", "wheel_speed": "rad/s"}, **data}

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(self.to_dict(), indent=2) + "\n")
        return path

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PwmCalibration:
        if data.get("format") != FORMAT or data.get("version") != VERSION:
            raise CalibrationError(f"not a {FORMAT} version {VERSION} file (format {data.get('format')!r}, version "
                                   f"{data.get('version')!r})")
        keys = ("coef", "domain", "window", "pwm_limit", "dead_band", "source", "rms_error", "n_points")
        missing = [k for k in ("coef", "domain") if k not in data]
        if missing:
            raise CalibrationError(f"calibration is missing {', '.join(missing)}")
        return cls(**{k: data[k] for k in keys if k in data})

    @classmethod
    def load(cls, path: str | Path) -> PwmCalibration:
        """Read a calibration JSON; checks that it is invertible (:class:`CalibrationError`)."""
        path = Path(path)
        if not path.is_file():
            raise CalibrationError(f"no calibration file at {path}")
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as err:
            raise CalibrationError(f"{path} is not JSON: {err}") from err
        try:
            return cls.from_dict(data)
        except CalibrationError as err:
            raise CalibrationError(f"{path}: {err}") from err


def _mirror(branch: _Branch | None) -> _Branch:
    assert branch is not None
    return _Branch(branch.start, branch.stop, branch.pwm, branch.speed, True)


def thesis_calibration(pwm_limit: int = 85, dead_band: float = 0.05) -> PwmCalibration:
    """Eq. 5.1 of the thesis as a calibration (domain PWM -85..85, speeds read as rad/s)."""
    return PwmCalibration(THESIS_EQ_5_1, THESIS_DOMAIN, pwm_limit=pwm_limit, dead_band=dead_band,
                          source="thesis eq. 5.1")


def fit(data: Measurements, degree: int = 7, pwm_limit: int = PWM_MAX, dead_band: float = 0.05) -> PwmCalibration:
    """Least-squares polynomial of ``degree`` from PWM to wheel speed (``Polynomial.fit``).

    :class:`CalibrationError` if there are fewer distinct PWM values than coefficients, or if
    the fit cannot be inverted (see :class:`PwmCalibration`)."""
    if not isinstance(degree, int) or degree < 1:
        raise CalibrationError(f"degree must be an integer >= 1, got {degree!r}")
    distinct = np.unique(data.pwm).size
    if distinct < degree + 1:
        raise CalibrationError(f"a degree-{degree} fit needs at least {degree + 1} distinct PWM values, "
                               f"{data.source or 'the data'} has {distinct} ({len(data.pwm)} rows)")
    poly = Polynomial.fit(data.pwm, data.wheel_speed, degree)
    rms = float(np.sqrt(np.mean((poly(data.pwm) - data.wheel_speed) ** 2)))
    domain, window = (float(poly.domain[0]), float(poly.domain[1])), (float(poly.window[0]), float(poly.window[1]))
    return PwmCalibration(tuple(poly.coef), domain, window, pwm_limit=pwm_limit,
                          dead_band=dead_band, source=data.source, rms_error=rms, n_points=len(data.pwm))


def plot(calibration: PwmCalibration, data: Measurements | None, path: str | Path) -> Path:
    """Measurements, the fit over its domain, the inverted branches, dead band and limits, as an
    image (matplotlib, no display needed)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.add_subplot()
    x = np.linspace(*calibration.domain, 600)
    ax.plot(x, calibration.polynomial(x), color="0.6", lw=1, ls="--", label="fit over the measured range")
    for sign in (1, -1):
        br = calibration.branch(sign)
        ax.plot(sign * br.pwm, sign * br.speed, color="C1", lw=2.5,
                label="inverted branch" if sign > 0 else "inverted branch (mirrored)" if br.mirrored else None)
        ax.axvline(sign * br.stop, color="C3", lw=0.8, ls=":")
    if data is not None:
        ax.scatter(data.pwm, data.wheel_speed, s=10, color="C0", zorder=3, label=f"measurements ({len(data.pwm)})")
    ax.axhspan(-calibration.dead_band, calibration.dead_band, color="C2", alpha=0.2, label="dead band (PWM 0)")
    ax.set_xlabel("PWM (counts)")
    ax.set_ylabel("wheel speed (rad/s)")
    ax.set_title(f"degree-{len(calibration.coef) - 1} fit, PWM limits {calibration.limits}, max speed "
                 f"{calibration.max_speed[0]:.2f} rad/s", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path


# ---------------------------------------------------------------------- measuring on the robot
def sweep(driver: Any, pwm_values: Sequence[int], duration: float, wheel_radius: float, out: str | Path,
          ask: Callable[[str], str] = input, clock: Callable[[], float] = time.monotonic,
          sleep: Callable[[float], None] = time.sleep, resend_interval: float = 0.1) -> Path:
    """Drive straight at each PWM for ``duration`` s and ask for the distance travelled (m).

    Writes the measurement CSV: wheel speed = distance / duration / wheel radius. ``driver`` is a
    :class:`~sacnav.robot.motors.MotorDriver`; the command is repeated every ``resend_interval`` s
    to feed the Nanos' watchdogs, and the motors are stopped after each run and on any error.
    Entering ``q`` at a prompt ends the sweep early (what was measured is kept).
    """
    rows: list[tuple[int, float, float, float]] = []
    try:
        for pwm in pwm_values:
            reply = ask(f"PWM {pwm:+d}: clear the way {'ahead' if pwm >= 0 else 'behind'} and mark the start; "
                        f"Enter drives for {duration:g} s, q finishes: ")
            if reply.strip().lower() == "q":
                break
            driver.command(pwm, pwm)
            t0 = clock()
            end, next_send = t0 + duration, t0 + resend_interval
            while (now := clock()) < end - 1e-9:  # the tolerance absorbs float rounding of the sums
                if now >= next_send - 1e-9:
                    driver.resend()
                    next_send = now + resend_interval
                sleep(max(min(next_send, end) - now, 0.0))
            driver.stop()
            while True:
                text = ask("distance travelled (m, negative if backwards): ")
                try:
                    distance = float(text)
                except ValueError:
                    print(f"{text!r} is not a number")
                    continue
                break
            rows.append((pwm, distance / duration / wheel_radius, distance, duration))
    finally:
        driver.stop()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w", newline="") as f:
        f.write(f"# PWM sweep measured {time.strftime('%Y-%m-%d %H:%M')}: each PWM held for {duration} s on both "
                f"sides, wheel radius {wheel_radius} m\n# pwm: counts; wheel_speed: rad/s = distance_m / duration_s "
                f"/ wheel radius\n")
        writer = csv.writer(f)
        writer.writerow([PWM_COLUMN, SPEED_COLUMN, "distance_m", "duration_s"])
        writer.writerows(rows)
    return out


# ---------------------------------------------------------------------- CLI
USAGE = """\
usage:
  python -m sacnav.robot.calibration fit csv=FILE out=FILE.json [plot=FILE.png] [degree=7] [pwm_limit=255]
                                         [dead_band=0.05]
  python -m sacnav.robot.calibration show calibration=FILE.json
  python -m sacnav.robot.calibration sweep out=FILE.csv [pwm=[40,85,5]] [duration=1.0] [wheel_radius=0.055]
                                           [motors.left_bus=8 motors.right_bus=1 ...]

fit: fit wheel speed (rad/s) against PWM (counts) from a measurement CSV (columns pwm, wheel_speed)
and write the calibration the robot runtime loads. show: the inverse as a table. sweep: on the
robot, drive each PWM in range(start, stop + 1, step), both directions, and ask for the distance."""


def _main(args: dict[str, Any], command: str) -> int:
    from sacnav.cliargs import UsageError

    def take(key: str, default: Any = ..., kind: type | None = None) -> Any:
        if key not in args:
            if default is ...:
                raise UsageError(f"{command} needs {key}=...")
            return default
        value = args.pop(key)
        if kind is not None and not isinstance(value, kind):
            raise UsageError(f"{key} must be {kind.__name__}, got {value!r}")
        return value

    if command == "fit":
        data = read_measurements(take("csv"))
        calib = fit(data, take("degree", 7, int), take("pwm_limit", PWM_MAX, int), float(take("dead_band", 0.05)))
        out, plot_path = take("out"), take("plot", None)
        _no_more(args)
        calib.save(out)
        print(f"fit of {calib.n_points} points, RMS error {calib.rms_error:.3f} rad/s; PWM limits {calib.limits}, "
              f"branches start at PWM {calib.branch(1).start:.1f} / {-calib.branch(-1).start:.1f}, max speeds "
              f"{calib.max_speed[0]:.2f} / {calib.max_speed[1]:.2f} rad/s")
        print(f"calibration: {out}")
        if plot_path:
            print(f"plot: {plot(calib, data, plot_path)}")
    elif command == "show":
        calib = PwmCalibration.load(take("calibration"))
        _no_more(args)
        speeds = np.round(np.linspace(-calib.max_speed[1], calib.max_speed[0], 13), 3)
        print("wheel speed (rad/s)  PWM (counts)")
        for w, p in zip(speeds, calib.pwm(speeds), strict=True):
            print(f"{w:19.3f}  {p:12d}")
    elif command == "sweep":
        from sacnav.config import from_dict
        from sacnav.robot.motors import MotorConfig, MotorDriver

        start, stop, step = take("pwm", [40, 85, 5], list)
        values = [v for p in range(start, stop + 1, step) for v in (p, -p)]
        duration, radius = float(take("duration", 1.0)), float(take("wheel_radius", 0.055))
        out = take("out")
        motors = from_dict(MotorConfig, take("motors", {}, dict), "motors.")
        _no_more(args)
        driver = MotorDriver.open(motors)
        try:
            print(f"measurements: {sweep(driver, values, duration, radius, out)}")
        finally:
            driver.close()
    else:
        raise UsageError(f"unknown command {command!r}; valid: fit, show, sweep")
    return 0


def _no_more(args: dict[str, Any]) -> None:
    from sacnav.cliargs import UsageError

    if args:
        raise UsageError(f"unknown argument(s) {', '.join(sorted(args))}")


def main(argv: Sequence[str] | None = None) -> int:
    import sys

    from sacnav.cliargs import run_cli

    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(USAGE)
        return 0 if argv else 2
    command, rest = argv[0], argv[1:]

    return run_cli(lambda args: _main(args, command), rest, USAGE, prog="sacnav.robot.calibration")


if __name__ == "__main__":
    raise SystemExit(main())
