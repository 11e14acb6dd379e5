"""The RPLIDAR A1 on the robot: from device scans to the simulator's ranges, and recorded scans.

Device convention (the ``rplidar`` package, ``RPLidar.iter_scans()``): one revolution is a list of
``(quality, angle, distance)``: quality 0..63, angle in degrees growing *clockwise* seen from above
(the sensor upright) from the device's 0 degree mark, distance in mm; distance 0 means no return.

Simulator convention (:class:`sacnav.config.LidarConfig`): ``n_rays`` ranges in m from the chassis
centre, ray ``i`` at ``i * 360 / n_rays`` degrees in the robot frame, counter-clockwise from
forward (+x), with nothing hit reported as ``range_max``.

:class:`LidarMount` says where the device sits and which way its 0 degree mark points; this
module's :func:`device_to_robot` and :func:`robot_to_device` are the one place where the two
conventions meet. :func:`scan_to_ranges` turns a device scan into the simulator's ranges: each
return goes to the nearest ray, a ray keeps its closest return, rays without one read
``range_max``, and everything is clipped to ``[range_min, range_max]`` as in simulation.

The RPLIDAR A1 reports no return for objects closer than about 0.15 m; such a ray reads
``range_max`` here, while the simulator reports ``range_min``. Only contact-range obstacles are
affected, but the scan cannot tell them from open space.
"""

from __future__ import annotations

import itertools
import json
import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from sacnav.config import ConfigError, LidarConfig

log = logging.getLogger(__name__)

RECORDING_FORMAT = "sacnav-lidar-recording"
RECORDING_VERSION = 1


class ScanError(RuntimeError):
    """A scan that cannot be used (malformed, non-finite values), or a lidar reader that failed."""


class EndOfRecording(Exception):
    """A replayed recording has no more scans."""


@dataclass
class LidarMount:
    """Pose of the lidar on the chassis.

    ``yaw_deg``: direction of the device's 0 degree mark in the robot frame, degrees
    counter-clockwise from forward (0: the mark faces forward; 180: it faces backwards).
    ``clockwise``: device angles grow clockwise seen from above (the sensor upright); ``False``
    for a sensor mounted upside down. ``x``, ``y``: the sensor's centre in the robot frame (m,
    x forward, y left) relative to the chassis centre, where the simulated lidar sits.
    """

    yaw_deg: float = 0.0
    clockwise: bool = True
    x: float = 0.0
    y: float = 0.0


def device_to_robot(angle_deg: np.ndarray, distance_mm: np.ndarray,
                    mount: LidarMount) -> tuple[np.ndarray, np.ndarray]:
    """Device returns to (bearing rad in [0, 2 pi), counter-clockwise from forward; range m),
    both seen from the chassis centre."""
    direction = np.deg2rad(mount.yaw_deg - angle_deg if mount.clockwise else mount.yaw_deg + angle_deg)
    d = np.asarray(distance_mm, dtype=np.float64) / 1000.0
    px = mount.x + d * np.cos(direction)
    py = mount.y + d * np.sin(direction)
    return np.arctan2(py, px) % (2 * np.pi), np.hypot(px, py)


def robot_to_device(bearing: np.ndarray, range_m: np.ndarray, mount: LidarMount) -> tuple[np.ndarray, np.ndarray]:
    """The inverse of :func:`device_to_robot`: (angle deg in [0, 360), distance mm)."""
    px = np.asarray(range_m, dtype=np.float64) * np.cos(bearing) - mount.x
    py = np.asarray(range_m, dtype=np.float64) * np.sin(bearing) - mount.y
    direction = np.rad2deg(np.arctan2(py, px))
    angle = (mount.yaw_deg - direction) if mount.clockwise else (direction - mount.yaw_deg)
    return angle % 360.0, np.hypot(px, py) * 1000.0


def scan_to_ranges(points: np.ndarray, lidar: LidarConfig, mount: LidarMount,
                   min_quality: int = 1) -> tuple[np.ndarray, int]:
    """The simulator's ``n_rays`` ranges (m) from a device scan, and the number of returns used.

    ``points`` is ``(M, 3)``: quality, angle (deg), distance (mm). Returns with distance 0 or a
    quality under ``min_quality`` are ignored. :class:`ScanError` for a malformed scan or any
    non-finite value.
    """
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ScanError(f"a scan must be (M, 3) rows of quality, angle_deg, distance_mm, got shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise ScanError(f"scan has {int(np.count_nonzero(~np.isfinite(pts)))} non-finite values (NaN or inf)")
    valid = (pts[:, 2] > 0) & (pts[:, 0] >= min_quality)
    bearing, distance = device_to_robot(pts[valid, 1], pts[valid, 2], mount)
    ray = np.rint(bearing / (2 * np.pi / lidar.n_rays)).astype(np.int64) % lidar.n_rays
    ranges = np.full(lidar.n_rays, np.inf)
    np.minimum.at(ranges, ray, distance)
    return np.minimum(np.maximum(ranges, lidar.range_min), lidar.range_max), int(np.count_nonzero(valid))


def ranges_to_scan(ranges: np.ndarray, lidar: LidarConfig, mount: LidarMount, quality: int = 15,
                   rng: np.random.Generator | None = None, jitter_deg: float = 0.0) -> np.ndarray:
    """What the device would report for simulator ranges: ``(M, 3)`` quality, angle, distance,
    quantised as the A1 sends them (1/64 degree, 1/4 mm). Rays at ``range_max`` (nothing hit)
    and at ``range_min`` (too close for the device) give no return. ``jitter_deg``: uniform
    angle noise, as the device's samples do not fall on whole degrees (needs ``rng``)."""
    ranges = np.asarray(ranges, dtype=np.float64)
    if ranges.shape != (lidar.n_rays,):
        raise ValueError(f"expected {lidar.n_rays} ranges, got shape {ranges.shape}")
    bearing = np.arange(lidar.n_rays) * (2 * np.pi / lidar.n_rays)
    hit = (ranges < lidar.range_max) & (ranges > lidar.range_min)
    if jitter_deg and rng is not None:
        bearing = bearing + np.deg2rad(rng.uniform(-jitter_deg, jitter_deg, lidar.n_rays))
    angle, distance = robot_to_device(bearing[hit], ranges[hit], mount)
    angle, distance = np.round(angle * 64) / 64 % 360.0, np.round(distance * 4) / 4
    order = np.argsort(angle, kind="stable")  # the device reports a revolution in angle order
    return np.column_stack([np.full(order.size, float(quality)), angle[order], distance[order]])


# ---------------------------------------------------------------------- scan sources
@dataclass
class Scan:
    """One revolution: ``points`` (M, 3) quality, angle deg, distance mm; ``stamp`` the time it
    was completed (s, on the runtime's clock)."""

    stamp: float
    points: np.ndarray


class ScanSource(Protocol):
    """Where the runtime gets scans from."""

    def latest(self) -> Scan | None:
        """The newest complete scan, or ``None`` before the first."""
        ...

    def wait_ready(self, timeout: float) -> bool:
        """Block until a first scan is available or ``timeout`` s have passed; whether one is."""
        ...

    def close(self) -> None: ...


class RPLidarSource:
    """An RPLIDAR on a serial port, read in a background thread (``pip install 'sacnav[robot]'``).

    The thread keeps only the newest revolution; :meth:`latest` never blocks. If the thread dies
    (serial error, unplugged sensor) :meth:`latest` raises :class:`ScanError` with the cause.
    """

    def __init__(self, port: str = "/dev/ttyUSB0", baudrate: int = 115200, scan_type: str = "normal",
                 clock: Callable[[], float] = time.monotonic):
        try:
            from rplidar import RPLidar
        except ImportError as err:  # pragma: no cover - depends on the install
            raise ImportError("the RPLIDAR needs the rplidar package: pip install 'sacnav[robot]'") from err
        self.clock = clock
        self._lidar = RPLidar(port, baudrate=baudrate)
        self._scan_type = scan_type
        self._latest: Scan | None = None
        self._error: BaseException | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._read, name="rplidar", daemon=True)
        self._thread.start()

    def _read(self) -> None:
        try:
            # rplidar-roboticia takes scan_type; the original rplidar package has no such argument.
            scans = self._lidar.iter_scans() if self._scan_type == "normal" else \
                self._lidar.iter_scans(scan_type=self._scan_type)
            for scan in scans:
                if self._stop.is_set():
                    break
                self._latest = Scan(self.clock(), np.asarray(scan, dtype=np.float64).reshape(-1, 3))
        except BaseException as err:  # reported to the control loop through latest()
            if not self._stop.is_set():
                self._error = err

    def latest(self) -> Scan | None:
        if self._error is not None:
            raise ScanError(f"lidar reader stopped: {type(self._error).__name__}: {self._error}")
        return self._latest

    def wait_ready(self, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while self.latest() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        return self._latest is not None

    def close(self) -> None:
        self._stop.set()
        for action in (self._lidar.stop, self._lidar.stop_motor, self._lidar.disconnect):
            try:
                action()
            except Exception as err:  # closing is best effort
                log.warning("lidar %s failed: %s", action.__name__, err)
        self._thread.join(timeout=2.0)


@dataclass
class Recording:
    """Recorded device scans with, when known, the robot pose and wheel command at each."""

    scans: list[np.ndarray]  # each (M, 3): quality, angle deg, distance mm
    poses: np.ndarray | None  # (N, 3) x m, y m, heading rad, world frame
    goal: np.ndarray | None  # (2,) m, world frame
    wheels: np.ndarray | None  # (N, 2) rad/s, the command that followed each scan
    metadata: dict[str, Any]

    def save(self, path: str | Path) -> Path:
        """Compressed ``.npz``: points quantised as the A1 sends them (uint16 angle in 1/64 degree,
        uint16 distance in 1/4 mm, uint8 quality), flattened with per-scan offsets."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        points = np.concatenate(self.scans) if self.scans else np.zeros((0, 3))
        offsets = np.concatenate([[0], np.cumsum([len(s) for s in self.scans])]).astype(np.int64)
        arrays: dict[str, np.ndarray] = {
            "quality": points[:, 0].astype(np.uint8),
            "angle_q6": np.rint(points[:, 1] * 64).astype(np.uint16),
            "distance_q2": np.rint(points[:, 2] * 4).astype(np.uint16),
            "offsets": offsets,
            "metadata": np.array(json.dumps({"format": RECORDING_FORMAT, "version": RECORDING_VERSION,
                                             **self.metadata})),
        }
        for key in ("poses", "goal", "wheels"):
            value = getattr(self, key)
            if value is not None:
                arrays[key] = np.asarray(value, dtype=np.float64)
        # numpy's stub: mypy fears that **arrays could fill savez_compressed's allow_pickle: bool
        np.savez_compressed(path, **arrays)  # type: ignore[arg-type]
        return path

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no lidar recording at {path}")
        with np.load(path, allow_pickle=False) as f:
            meta = json.loads(str(f["metadata"]))
            if meta.get("format") != RECORDING_FORMAT or meta.get("version") != RECORDING_VERSION:
                raise ValueError(f"{path} is not a {RECORDING_FORMAT} version {RECORDING_VERSION} file")
            points = np.column_stack([f["quality"].astype(np.float64), f["angle_q6"] / 64.0, f["distance_q2"] / 4.0])
            offsets = f["offsets"]
            scans = [points[a:b] for a, b in itertools.pairwise(offsets)]
            extra = {k: f[k] for k in ("poses", "goal", "wheels") if k in f.files}
        meta.pop("format")
        meta.pop("version")
        return cls(scans, extra.get("poses"), extra.get("goal"), extra.get("wheels"), meta)

    def mount(self) -> LidarMount:
        """The mount the recording's angles were written for."""
        return LidarMount(**self.metadata.get("mount", {}))


class ReplayScanSource:
    """Replays a :class:`Recording`: each :meth:`latest` call returns the next scan, stamped with
    the clock's time (so it is fresh); :class:`EndOfRecording` after the last one.

    ``faults`` maps scan indices to replacements, for tests: an ``(M, 3)`` array, or ``None``
    for "no new scan" (the previous one is returned again with its old stamp).
    """

    def __init__(self, recording: Recording, clock: Callable[[], float] = time.monotonic,
                 faults: dict[int, np.ndarray | None] | None = None):
        self.recording = recording
        self.clock = clock
        self.faults = dict(faults or {})
        self.index = -1
        self._last: Scan | None = None

    def latest(self) -> Scan | None:
        self.index += 1
        if self.index >= len(self.recording.scans):
            raise EndOfRecording(f"recording ended after {len(self.recording.scans)} scans")
        if self.index in self.faults:
            fault = self.faults[self.index]
            if fault is None:
                return self._last
            self._last = Scan(self.clock(), np.asarray(fault, dtype=np.float64))
            return self._last
        self._last = Scan(self.clock(), self.recording.scans[self.index])
        return self._last

    def wait_ready(self, timeout: float) -> bool:
        return bool(self.recording.scans)

    def close(self) -> None:
        pass


SCAN_TYPES = ("normal", "force", "express")


@dataclass
class RplidarConfig:
    """The serial link to the RPLIDAR and how it is mounted."""

    port: str = "/dev/ttyUSB0"
    baudrate: int = 115200  # the A1's rate
    scan_type: str = "normal"  # rplidar's scan_type: normal, force or express
    mount: LidarMount = field(default_factory=LidarMount)

    def validate(self) -> RplidarConfig:
        if self.scan_type not in SCAN_TYPES:
            raise ConfigError(f"unknown lidar.scan_type {self.scan_type!r}; valid choices: {', '.join(SCAN_TYPES)}")
        if not isinstance(self.baudrate, int) or self.baudrate <= 0:
            raise ConfigError(f"lidar.baudrate must be a positive integer, got {self.baudrate!r}")
        m = self.mount
        if not all(isinstance(v, (int, float)) and np.isfinite(v) for v in (m.yaw_deg, m.x, m.y)):
            raise ConfigError(f"lidar.mount yaw_deg, x and y must be finite numbers, got {m}")
        return self


USAGE = """\
usage: python -m sacnav.robot.lidar [port=/dev/ttyUSB0] [scans=10] [mount.yaw_deg=0] [mount.clockwise=true]

Prints, for each revolution, the number of returns and the nearest one in the robot frame
(bearing in degrees counter-clockwise from forward). Put an object straight ahead of the robot:
its bearing should read about 0; if it reads 180, set mount.yaw_deg=180, and if objects on the
left read negative bearings, the sensor is upside down: mount.clockwise=false."""


def main(argv: list[str] | None = None) -> int:
    from sacnav.cliargs import UsageError, run_cli
    from sacnav.config import from_dict

    def check(args: dict[str, Any]) -> int:
        n_scans = args.pop("scans", 10)
        if not isinstance(n_scans, int) or n_scans < 1:
            raise UsageError(f"scans must be a positive integer, got {n_scans!r}")
        config = from_dict(RplidarConfig, args, "").validate()
        source = RPLidarSource(config.port, config.baudrate, config.scan_type)
        try:
            seen, last = 0, None
            while seen < n_scans:
                scan = source.latest()
                if scan is None or scan is last:
                    time.sleep(0.02)
                    continue
                last, seen = scan, seen + 1
                valid = scan.points[scan.points[:, 2] > 0]
                if not len(valid):
                    print(f"scan {seen}: no returns")
                    continue
                bearing, distance = device_to_robot(valid[:, 1], valid[:, 2], config.mount)
                k = int(np.argmin(distance))
                print(f"scan {seen}: {len(valid)} returns; nearest {distance[k]:.2f} m at "
                      f"{(np.rad2deg(bearing[k]) + 180) % 360 - 180:+.0f} deg (robot frame, CCW from forward)")
        finally:
            source.close()
        return 0

    return run_cli(check, argv, USAGE)


if __name__ == "__main__":
    raise SystemExit(main())
