"""The motor firmware on emulated Arduino Nanos: simavr's ATmega328P driven over I2C.

:class:`Board` runs a built sketch (its HEX, the file that would be flashed) on the bench in
``hardware/emulator/motor_bench.c``, a small C library against ``libsimavr`` that this module
compiles with the host's gcc and loads with ctypes. The bench plays the Jetson as I2C master (at
100 kHz unless told otherwise, with the slave's clock stretching) and records every output pin
over simulated time, so that the duty cycle of the enable pins and the level of the direction pins
can be read back for any window. See the C file's header for what simavr emulates and what the
bench models itself.

:class:`EmulatedMotorBus` puts two such boards (left and right) behind the :class:`I2CBus`
interface of :mod:`sacnav.robot.motors` on the runtime's clock: ``python -m sacnav.robot
dry_run=true motor_bus=emulated`` runs the control loop against the firmware.

    python -m sacnav.robot.emulator     # flash/RAM, watchdog stop time and latency figures
"""

from __future__ import annotations

import bisect
import ctypes
import errno
import hashlib
import os
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from sacnav.config import ConfigError
from sacnav.robot import firmware as fw
from sacnav.robot.firmware import Firmware, SketchOptions, build_sketch
from sacnav.robot.motors import SIDES, MotorConfig, MotorDriver
from sacnav.robot.packet import STATUS_SIZE, MotorStatus, decode_command, decode_status, encode_command

HARNESS_SOURCE = fw.REPO / "hardware" / "emulator" / "motor_bench.c"
SIMAVR_PACKAGES = ("simavr", "libsimavr-dev", "libelf-dev")
F_CPU = fw.F_CPU
I2C_HZ = 100_000  # standard-mode I2C, the Linux default bus speed

# The wiring of motor_node.ino (hardware/README.md): Arduino pin numbers per side.
@dataclass(frozen=True)
class Wiring:
    en_a: int  # L298N ENA (PWM)
    in1: int
    in2: int
    en_b: int  # ENB (PWM)
    in3: int
    in4: int

    @property
    def motor_pins(self) -> tuple[int, ...]:
        return (self.en_a, self.in1, self.in2, self.en_b, self.in3, self.in4)


WIRING = {0: Wiring(en_a=10, in1=11, in2=12, en_b=5, in3=4, in4=8),
          1: Wiring(en_a=9, in1=6, in2=7, en_b=5, in3=4, in4=8)}
LED_PIN = 13
SDA_PIN, SCL_PIN = 18, 19  # A4, A5
# Output-compare channel of each PWM-capable pin and its timer (0A, 0B, 1A, 1B, 2A, 2B).
OC_CHANNEL = {6: 0, 5: 1, 9: 2, 10: 3, 11: 4, 3: 5}
K_INPUT, K_DIGITAL, K_PWM_FAST, K_PWM_PHASE, K_UNSUPPORTED = range(5)
KIND_NAMES = {K_INPUT: "input", K_DIGITAL: "digital", K_PWM_FAST: "fast PWM", K_PWM_PHASE: "phase-correct PWM",
              K_UNSUPPORTED: "unmodelled timer output"}
I2C_OK, I2C_NACK_ADDRESS, I2C_NACK_DATA, I2C_TIMEOUT, I2C_CPU_STOPPED = range(5)


class EmulatorError(RuntimeError):
    """The emulator cannot be built or run, or the emulated firmware stopped."""


class SimavrMissing(FileNotFoundError):
    """simavr's development files, gcc or pkg-config (or the AVR toolchain) are not installed."""


def missing_tools() -> list[str]:
    """What is missing to build the bench: tools, and simavr's headers and library."""
    missing = [tool for tool in ("gcc", "pkg-config") if shutil.which(tool) is None]
    if not missing:
        result = subprocess.run(["pkg-config", "--exists", "simavr"], capture_output=True)
        if result.returncode != 0:
            missing.append("libsimavr-dev (pkg-config simavr)")
    return missing


def require_tools() -> None:
    missing = missing_tools() + fw.missing_tools()
    if missing:
        raise SimavrMissing(f"cannot run the emulated Nano, missing {', '.join(missing)}; on Debian, as root: "
                            f"apt-get install {' '.join(fw.AVR_PACKAGES + SIMAVR_PACKAGES)} (or make hardware-tools)")


def build_harness(build_root: Path | None = None) -> Path:
    """Compile ``motor_bench.c`` against libsimavr into a shared library (cached); its path."""
    missing = missing_tools()
    if missing:
        raise SimavrMissing(f"cannot build the emulator bench, missing {', '.join(missing)}; on Debian, as root: "
                            f"apt-get install gcc pkg-config {' '.join(SIMAVR_PACKAGES)}")
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "simavr"], capture_output=True, text=True,
                           check=True).stdout.split()
    version = subprocess.run(["pkg-config", "--modversion", "simavr"], capture_output=True, text=True).stdout
    gcc = subprocess.run(["gcc", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    root = Path(build_root or fw.DEFAULT_BUILD_ROOT)
    key = hashlib.sha256((gcc + version + " ".join(flags)).encode() + HARNESS_SOURCE.read_bytes()).hexdigest()[:16]

    def make(out: Path) -> None:
        fw._run(["gcc", "-std=gnu11", "-O2", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC", HARNESS_SOURCE,
                 "-o", out / "libmotor_bench.so", *flags])

    return fw._cached(root, "motor_bench", key, make) / "libmotor_bench.so"


_LIB: ctypes.CDLL | None = None


def _library() -> ctypes.CDLL:
    global _LIB
    if _LIB is None:
        lib = ctypes.CDLL(str(build_harness()))
        p, u8, u16, u32, u64, i = (ctypes.c_void_p, ctypes.c_uint8, ctypes.c_uint16, ctypes.c_uint32, ctypes.c_uint64,
                                   ctypes.c_int)
        signatures = {
            "bench_open": (p, [ctypes.c_char_p, u32, ctypes.c_double, ctypes.c_char_p, i]),
            "bench_close": (None, [p]),
            "bench_log": (i, [ctypes.c_char_p, i]),
            "bench_cycle": (u64, [p]),
            "bench_run_until": (i, [p, u64]),
            "bench_i2c_write": (i, [p, u8, ctypes.c_char_p, i, ctypes.POINTER(i)]),
            "bench_i2c_read": (i, [p, u8, ctypes.c_char_p, i, ctypes.POINTER(i)]),
            "bench_last_start": (u64, [p]),
            "bench_last_stop": (u64, [p]),
            "bench_stretch_max": (u32, [p]),
            "bench_twi_ready": (i, [p]),
            "bench_twi_address": (u8, [p]),
            "bench_pin_level": (i, [p, i, u64]),
            "bench_pin_period": (u64, [p, i, u64]),
            "bench_pin_duty": (ctypes.c_double, [p, i, u64, u64]),
            "bench_raw_duty": (ctypes.c_double, [p, i, u64, u64]),
            "bench_pin_segments": (i, [p, i, ctypes.POINTER(u64), ctypes.POINTER(u8), ctypes.POINTER(u8),
                                       ctypes.POINTER(ctypes.c_int8), i]),
            "bench_ocr_history": (i, [p, i, ctypes.POINTER(u64), ctypes.POINTER(u16), i]),
            "bench_resets": (u32, [p]),
            "bench_peek": (u8, [p, u16]),
        }
        for name, (restype, argtypes) in signatures.items():
            func = getattr(lib, name)
            func.restype, func.argtypes = restype, argtypes
        _LIB = lib
    return _LIB


@dataclass(frozen=True)
class Segment:
    """A pin's output from ``t`` (s) on: kind (``K_*``), level (digital level, input pull-up, or
    1 for inverting PWM) and the output-compare channel of a PWM output (-1 otherwise)."""

    t: float
    kind: int
    level: int
    chan: int


@dataclass(frozen=True)
class Transfer:
    """One I2C transaction on the emulated bus: START and STOP times (s since power-on)."""

    start: float
    stop: float


@dataclass(frozen=True)
class Channel:
    """One L298N channel over a window: enable duty (0..1) and the two input levels (-1 if they
    changed within the window)."""

    duty: float
    in_a: int
    in_b: int

    @property
    def drive(self) -> float:
        """Signed drive, -1..1: the duty with the direction's sign, 0 when braking or coasting."""
        if (self.in_a, self.in_b) == (1, 0):
            return self.duty
        if (self.in_a, self.in_b) == (0, 1):
            return -self.duty
        return 0.0


class Board:
    """One emulated Nano (ATmega328P, 16 MHz) running ``firmware`` from power-on: its HEX (the
    file that is flashed) unless ``image="elf"``, or a ``.hex`` / ``.elf`` path.

    Times are simulated seconds since power-on; the board runs only when told to (``run_until``)
    or while an I2C transfer takes place (which advances it by the transfer's duration).
    """

    def __init__(self, firmware: Firmware | str | Path, i2c_hz: int = I2C_HZ, stretch_ms: float = 25.0,
                 image: str = "hex"):
        if not isinstance(i2c_hz, int) or not 1 <= i2c_hz <= 1_000_000:
            raise ValueError(f"i2c_hz must be an integer in 1..1000000 Hz, got {i2c_hz!r}")
        if image not in ("hex", "elf"):
            raise ValueError(f"image must be 'hex' (the file flashed) or 'elf', got {image!r}")
        self.firmware = firmware if isinstance(firmware, Firmware) else None
        if isinstance(firmware, Firmware):
            path = firmware.hex if image == "hex" else firmware.elf
        else:
            path = Path(firmware)
        self._lib = _library()
        err = ctypes.create_string_buffer(512)
        handle = self._lib.bench_open(str(path).encode(), i2c_hz, float(stretch_ms), err, len(err))
        if not handle:
            raise EmulatorError(f"cannot load {path} into the emulated ATmega328P: {err.value.decode()}")
        self._h: ctypes.c_void_p | None = ctypes.c_void_p(handle)
        self.i2c_hz = i2c_hz
        self.side = self.firmware.options.side if self.firmware else None

    def close(self) -> None:
        if getattr(self, "_h", None):
            self._lib.bench_close(self._h)
            self._h = None

    def __del__(self) -> None:
        self.close()

    # ------------------------------------------------------------------ time
    @property
    def cycle(self) -> int:
        return self._lib.bench_cycle(self._handle())

    @property
    def time(self) -> float:
        """Simulated time since power-on, s."""
        return self.cycle / F_CPU

    def run_until(self, t: float) -> None:
        """Run the CPU until simulated time ``t`` (s); nothing happens if it is already later."""
        if self._lib.bench_run_until(self._handle(), _cycles(t)) != 0:
            raise EmulatorError(f"the emulated ATmega328P stopped at {self.time:.6f} s: {self.log()}")

    def run_for(self, dt: float) -> None:
        self.run_until(self.time + dt)

    def boot(self, timeout: float = 0.1) -> float:
        """Run until the firmware answers on I2C (TWI on, address set); returns that time (s)."""
        lib, h = self._lib, self._handle()
        while not lib.bench_twi_ready(h):
            if self.time >= timeout:
                raise EmulatorError(f"the firmware did not enable its I2C slave within {timeout} s of power-on")
            self.run_for(1e-4)
        return self.time

    @property
    def address(self) -> int | None:
        """The 7-bit address the firmware answers (TWAR), ``None`` while it answers none."""
        lib, h = self._lib, self._handle()
        return lib.bench_twi_address(h) if lib.bench_twi_ready(h) else None

    @property
    def resets(self) -> int:
        return self._lib.bench_resets(self._handle())

    def peek(self, address: int) -> int:
        """A byte of the data space (registers, I/O, SRAM) at ``address``."""
        return self._lib.bench_peek(self._handle(), address)

    def log(self) -> str:
        buf = ctypes.create_string_buffer(4096)
        self._lib.bench_log(buf, len(buf))
        return buf.value.decode(errors="replace").strip() or "no message from simavr"

    # ------------------------------------------------------------------ I2C
    def write(self, address: int, data: bytes) -> Transfer:
        """One I2C write transaction; raises ``OSError`` like Linux's i2c-dev: ENXIO when the
        address is not acknowledged, EREMOTEIO for a refused byte, ETIMEDOUT for a stuck slave."""
        data = bytes(data)
        acked = ctypes.c_int()
        rc = self._lib.bench_i2c_write(self._handle(), _address(address), data, len(data), ctypes.byref(acked))
        self._check(rc, address, f"write of {len(data)} bytes ({acked.value} acknowledged)")
        return self.last_transfer()

    def read(self, address: int, length: int) -> bytes:
        """One I2C read transaction of ``length`` bytes (the master NACKs the last one)."""
        if not isinstance(length, int) or not 1 <= length <= 255:
            raise ValueError(f"length must be an integer in 1..255 bytes, got {length!r}")
        out = ctypes.create_string_buffer(length)
        count = ctypes.c_int()
        rc = self._lib.bench_i2c_read(self._handle(), _address(address), out, length, ctypes.byref(count))
        self._check(rc, address, f"read of {length} bytes")
        return out.raw[:count.value]

    def last_transfer(self) -> Transfer:
        h = self._handle()
        return Transfer(self._lib.bench_last_start(h) / F_CPU, self._lib.bench_last_stop(h) / F_CPU)

    @property
    def max_stretch(self) -> float:
        """Longest clock stretch by the firmware so far, s."""
        return self._lib.bench_stretch_max(self._handle()) / F_CPU

    def send(self, seq: int, pwm_a: int, pwm_b: int, address: int | None = None) -> Transfer:
        """Write the command packet the Jetson sends (:func:`~sacnav.robot.packet.encode_command`)."""
        return self.write(self._own(address), encode_command(seq, pwm_a, pwm_b))

    def status(self, address: int | None = None) -> MotorStatus:
        """Read and decode the firmware's status packet."""
        return decode_status(self.read(self._own(address), STATUS_SIZE))

    def _own(self, address: int | None) -> int:
        if address is not None:
            return address
        own = self.address
        if own is None:
            raise EmulatorError("the firmware does not acknowledge any I2C address now (TWI off, TWEA clear or no "
                                "address set); boot() the board first")
        return own

    def _check(self, rc: int, address: int, what: str) -> None:
        if rc == I2C_OK:
            return
        where = f"I2C {what} at 0x{address:02X}, {self.time:.6f} s after power-on"
        if rc == I2C_NACK_ADDRESS:
            raise OSError(errno.ENXIO, f"no acknowledge for the address: {where}")
        if rc == I2C_NACK_DATA:
            raise OSError(errno.EREMOTEIO, f"byte not acknowledged: {where}")
        if rc == I2C_TIMEOUT:
            raise OSError(errno.ETIMEDOUT, f"the slave held SCL low too long: {where}")
        raise EmulatorError(f"the emulated ATmega328P stopped during the {where}: {self.log()}")

    # ------------------------------------------------------------------ pins
    def level(self, pin: int, t: float) -> int:
        """Output of Arduino pin ``pin`` at ``t`` (s): 0 or 1, -1 while it is an input."""
        value = self._lib.bench_pin_level(self._handle(), _pin(pin), _cycles(t))
        if value == -2:
            raise EmulatorError(f"pin {pin} is driven by a timer mode the bench does not model at {t:.6f} s")
        return value

    def duty(self, pin: int, t0: float, t1: float) -> float:
        """Fraction of [t0, t1) (s) that pin ``pin`` is high (an input counts as low)."""
        if not t1 > t0:
            raise ValueError(f"the window must end after it starts, got [{t0!r}, {t1!r})")
        value = self._lib.bench_pin_duty(self._handle(), _pin(pin), _cycles(t0), _cycles(t1))
        if value == -2:
            raise EmulatorError(f"pin {pin} is driven by a timer mode the bench does not model in "
                                f"[{t0:.6f}, {t1:.6f}) s")
        return value

    def raw_duty(self, pin: int, t0: float, t1: float) -> float:
        """The same from the waveform simavr itself produces on the pin (no phase-correct PWM)."""
        if not t1 > t0:
            raise ValueError(f"the window must end after it starts, got [{t0!r}, {t1!r})")
        return self._lib.bench_raw_duty(self._handle(), _pin(pin), _cycles(t0), _cycles(t1))

    def period(self, pin: int, t: float) -> float:
        """PWM period of pin ``pin`` at ``t`` (s), 0 if it is not a PWM output then."""
        return self._lib.bench_pin_period(self._handle(), _pin(pin), _cycles(t)) / F_CPU

    def segments(self, pin: int) -> list[Segment]:
        """Every change of the pin's output configuration since power-on."""
        lib, h = self._lib, self._handle()
        n = lib.bench_pin_segments(h, _pin(pin), None, None, None, None, 0)
        cycles, kinds = (ctypes.c_uint64 * n)(), (ctypes.c_uint8 * n)()
        levels, chans = (ctypes.c_uint8 * n)(), (ctypes.c_int8 * n)()
        lib.bench_pin_segments(h, pin, cycles, kinds, levels, chans, n)
        return [Segment(cycles[i] / F_CPU, kinds[i], levels[i], chans[i]) for i in range(n)]

    def ocr_history(self, chan: int) -> list[tuple[float, int]]:
        """``(t, value)`` of an output-compare register, each from the time it took effect."""
        if chan not in range(6):
            raise ValueError(f"output-compare channel must be 0..5 (0A, 0B, 1A, 1B, 2A, 2B), got {chan!r}")
        lib, h = self._lib, self._handle()
        n = lib.bench_ocr_history(h, chan, None, None, 0)
        cycles, values = (ctypes.c_uint64 * n)(), (ctypes.c_uint16 * n)()
        lib.bench_ocr_history(h, chan, cycles, values, n)
        return [(cycles[i] / F_CPU, values[i]) for i in range(n)]

    def change_times(self, pins: Iterable[int]) -> list[float]:
        """Every time (s) since power-on at which any of ``pins`` changed its output: a level, a PWM
        switched on or off, or a new duty taking effect (at the timer's update, not at the write)."""
        times: set[float] = set()
        history: dict[int, list[tuple[float, int]]] = {}
        for pin in pins:
            segments = self.segments(pin)
            for i, seg in enumerate(segments):
                if i > 0:
                    times.add(seg.t)
                if seg.kind not in (K_PWM_FAST, K_PWM_PHASE):
                    continue
                end = segments[i + 1].t if i + 1 < len(segments) else float("inf")
                if seg.chan not in history:
                    history[seg.chan] = self.ocr_history(seg.chan)
                previous = None
                for t, value in history[seg.chan]:
                    if seg.t < t < end and value != previous:
                        times.add(t)
                    previous = value
        return sorted(times)

    def changes(self, pins: Iterable[int], t0: float, t1: float) -> list[float]:
        """The :meth:`change_times` in (t0, t1]."""
        return [t for t in self.change_times(pins) if t0 < t <= t1]

    def channels(self, t0: float, t1: float, side: int | None = None) -> tuple[Channel, Channel]:
        """Channels A and B of the board's L298N over [t0, t1) (s)."""
        wiring = WIRING[self._side(side)]
        return (Channel(self.duty(wiring.en_a, t0, t1), self._steady(wiring.in1, t0, t1),
                        self._steady(wiring.in2, t0, t1)),
                Channel(self.duty(wiring.en_b, t0, t1), self._steady(wiring.in3, t0, t1),
                        self._steady(wiring.in4, t0, t1)))

    def drive_at(self, t: float, side: int | None = None) -> tuple[int, int]:
        """Direction of channels A and B at ``t``: +1 forward, -1 backward, 0 stopped."""
        wiring = WIRING[self._side(side)]

        def sign(a: int, b: int) -> int:
            return {(1, 0): 1, (0, 1): -1}.get((self.level(a, t), self.level(b, t)), 0)

        return sign(wiring.in1, wiring.in2), sign(wiring.in3, wiring.in4)

    def stopped_since(self, t0: float, side: int | None = None) -> float | None:
        """The first time at or after ``t0`` from which both channels stay stopped (both inputs
        equal) up to now; ``None`` if they are driving now."""
        wiring = WIRING[self._side(side)]
        pins = (wiring.in1, wiring.in2, wiring.in3, wiring.in4)
        times = [t0, *self.changes(pins, t0, self.time)]
        for t in reversed(times):
            if self.drive_at(t, side) != (0, 0):
                later = [u for u in times if u > t]
                return later[0] if later else None
        return t0

    def stopped_at(self, t0: float, side: int | None = None) -> float | None:
        """The first time at or after ``t0`` at which both channels are stopped; ``None`` if not
        up to now."""
        wiring = WIRING[self._side(side)]
        for t in [t0, *self.changes((wiring.in1, wiring.in2, wiring.in3, wiring.in4), t0, self.time)]:
            if self.drive_at(t, side) == (0, 0):
                return t
        return None

    def _steady(self, pin: int, t0: float, t1: float) -> int:
        duty = self.duty(pin, t0, t1)
        return 1 if duty == 1.0 else 0 if duty == 0.0 else -1

    @property
    def wiring(self) -> Wiring:
        """The pins of this board's side (``ValueError`` for firmware of no known side)."""
        return WIRING[self._side(None)]

    def _side(self, side: int | None) -> int:
        side = self.side if side is None else side
        if side not in WIRING:
            raise ValueError(f"side must be 0 (left) or 1 (right), got {side!r}")
        return side

    def _handle(self) -> ctypes.c_void_p:
        h: ctypes.c_void_p | None = getattr(self, "_h", None)
        if not h:
            raise EmulatorError("the emulated board is closed")
        return h


def _cycles(t: float) -> int:
    if not t >= 0:
        raise ValueError(f"time must be >= 0 s since power-on, got {t!r}")
    return round(t * F_CPU)


def _pin(pin: int) -> int:
    if not isinstance(pin, int) or not 0 <= pin <= 19:
        raise ValueError(f"pin must be an Arduino pin number 0..19 (D0..D13, A0..A5), got {pin!r}")
    return pin


def _address(address: int) -> int:
    if not isinstance(address, int) or not 0 <= address <= 0x7F:
        raise ValueError(f"address must be a 7-bit I2C address, got {address!r}")
    return address


def expected_duty(pin: int, pwm: int) -> float:
    """The enable pin's duty for ``|pwm|`` counts by the Arduino core's analogWrite and the
    datasheet: 0 and 255 are plain digital levels; Timer0 (pins 5, 6) runs fast PWM, (OCR + 1) / 256;
    Timer1 and Timer2 (pins 9, 10, 3, 11) phase-correct PWM, OCR / 255."""
    value = abs(pwm)
    if value in (0, 255):
        return value / 255
    return (value + 1) / 256 if pin in (5, 6) else value / 255


# ---------------------------------------------------------------------- the bus for the runtime
class EmulatedMotorBus:
    """The left and right Nanos as emulated boards, behind :class:`~sacnav.robot.motors.I2CBus`.

    Builds the sketch for each side with the configured address, powers both boards up ``boot_s``
    before ``clock()`` reads now, and before every transfer runs both boards up to the clock's time,
    so that their watchdogs see the runtime's timing. ``buses()`` gives one bus object per I2C bus
    number of ``config``; :meth:`driver` the :class:`MotorDriver` on them.
    """

    def __init__(self, config: MotorConfig | None = None, clock: Callable[[], float] = time.monotonic,
                 firmware: Mapping[str, Firmware] | None = None, boot_s: float = 0.05, i2c_hz: int = I2C_HZ,
                 build_root: Path | None = None):
        self.config = (config or MotorConfig()).validate()
        if not (isinstance(boot_s, (int, float)) and boot_s >= 0.01):
            raise ValueError(f"boot_s must be at least 0.01 s (the firmware's start-up), got {boot_s!r}")
        require_tools()
        self.clock = clock
        addresses = {"left": self.config.left_address, "right": self.config.right_address}
        firmware = dict(firmware or {})
        for side, number in (("left", 0), ("right", 1)):
            if side not in firmware:
                firmware[side] = build_sketch(SketchOptions(side=number, address=addresses[side]), build_root)
        self.boards = {side: Board(firmware[side], i2c_hz) for side in SIDES}
        self.buses_of = {"left": self.config.left_bus, "right": self.config.right_bus}
        for side, board in self.boards.items():
            board.boot(boot_s)
            if board.address != addresses[side]:
                raise ConfigError(f"the {side} firmware answers at 0x{board.address:02X}, the motor config expects "
                                  f"0x{addresses[side]:02X}")
        self._t0 = clock()
        self._boot = boot_s
        self.advance()
        self.writes: list[tuple[float, int, bytes]] = []  # (clock time s, address, bytes), as FakeI2CBus
        self.transfers: list[tuple[str, Transfer]] = []  # (side, board times) of every accepted write
        self.connected = True
        self.closed = False

    # ------------------------------------------------------------------ time
    def board_time(self, t: float | None = None) -> float:
        """Board time (s since power-on) for clock time ``t`` (default: now)."""
        return (self.clock() if t is None else t) - self._t0 + self._boot

    def clock_time(self, board_t: float) -> float:
        return board_t - self._boot + self._t0

    def advance(self, t: float | None = None) -> None:
        """Run both boards up to clock time ``t`` (default: now)."""
        target = self.board_time(t)
        for board in self.boards.values():
            board.run_until(target)

    # ------------------------------------------------------------------ I2C
    def buses(self) -> dict[int, _BusView]:
        numbers = sorted(set(self.buses_of.values()))
        return {n: _BusView(self, n) for n in numbers}

    def driver(self) -> MotorDriver:
        return MotorDriver(self.config, self.buses())

    def disconnect(self) -> None:
        """Cut the I2C wires: from now on every transfer fails as with a missing device."""
        self.connected = False

    def _board(self, bus: int, address: int) -> tuple[str, Board]:
        for side, board in self.boards.items():
            if self.buses_of[side] == bus and board.address == address:
                return side, board
        raise OSError(errno.ENXIO, f"no emulated Nano at address 0x{address:02X} on I2C bus {bus}")

    def _transfer(self, bus: int, address: int) -> tuple[str, Board]:
        if self.closed:
            raise OSError("emulated I2C bus is closed")
        if not self.connected:
            raise OSError(errno.EREMOTEIO, "Remote I/O error (emulated bus disconnected)")
        self.advance()
        return self._board(bus, address)

    def _write(self, bus: int, address: int, data: bytes) -> None:
        side, board = self._transfer(bus, address)
        transfer = board.write(address, data)
        self.writes.append((self.clock(), address, bytes(data)))
        self.transfers.append((side, transfer))

    def _read(self, bus: int, address: int, length: int) -> bytes:
        _, board = self._transfer(bus, address)
        return board.read(address, length)

    def close(self) -> None:
        self.closed = True

    # ------------------------------------------------------------------ what happened
    def commands(self, address: int) -> list[tuple[int, int, int]]:
        """Decoded ``(seq, pwm_a, pwm_b)`` of every command written to ``address``."""
        return [decode_command(data) for _, a, data in self.writes if a == address]

    def last_pwm(self, address: int) -> tuple[int, int] | None:
        commands = self.commands(address)
        return commands[-1][1:] if commands else None

    def latencies(self) -> list[tuple[str, float, float]]:
        """For every write after which a board's motor pins changed before the next write to it:
        ``(side, first, settled)``, s from the write's STOP to the first and the last change."""
        result = []
        for side in SIDES:
            board = self.boards[side]
            times = board.change_times(board.wiring.motor_pins)
            mine = [t for s, t in self.transfers if s == side]
            for i, transfer in enumerate(mine):
                end = mine[i + 1].start if i + 1 < len(mine) else board.time
                changes = times[bisect.bisect_right(times, transfer.stop):bisect.bisect_right(times, end)]
                if changes:
                    result.append((side, changes[0] - transfer.stop, changes[-1] - transfer.stop))
        return result

    def report(self, after_s: float = 0.3) -> list[str]:
        """A summary: each board's status (read over I2C 5 ms after the last write), the
        command-to-pin latency, and the motor outputs ``after_s`` after the last write."""
        last = max((t.stop for _, t in self.transfers), default=self.boards["left"].time)
        for board in self.boards.values():  # the loop takes the last packet in about 0.1 ms
            board.run_until(max(board.time, last + 0.005))
        statuses = {side: board.status() for side, board in self.boards.items()}
        for board in self.boards.values():
            board.run_until(max(board.time, last + after_s))
        lines = [f"emulated Nanos (simavr ATmega328P at 16 MHz, I2C at {self.boards['left'].i2c_hz // 1000} kHz):"]
        for side, board in self.boards.items():
            status = statuses[side]
            written = sum(1 for s, _ in self.transfers if s == side)
            a, b = board.channels(last + after_s - 0.05, last + after_s, board.side)
            lines.append(f"  {side} 0x{board.address:02X}: {written} packets written; status: last seq "
                         f"{status.last_seq}, accepted {status.accepted} (mod 256), rejected {status.rejected}, "
                         f"watchdog {'tripped' if status.watchdog_tripped else 'never tripped'}; {after_s:g} s after "
                         f"the last write: drive A {a.drive:+.3f}, B {b.drive:+.3f}")
        latencies = self.latencies()
        if latencies:
            first = [1e6 * f for _, f, _ in latencies]
            settled = [1e6 * s for _, _, s in latencies]
            lines.append(f"  command STOP to the first motor-pin change: median {statistics.median(first):.0f} us "
                         f"(max {max(first):.0f}); to the last (a new duty takes effect at the PWM timer's next "
                         f"update): median {statistics.median(settled):.0f} us (max {max(settled):.0f}); over "
                         f"{len(latencies)} commands that changed the outputs")
        return lines


class _BusView:
    """One I2C bus number of an :class:`EmulatedMotorBus` (the :class:`I2CBus` protocol)."""

    def __init__(self, bench: EmulatedMotorBus, number: int):
        self.bench = bench
        self.bus = number

    def write(self, address: int, data: bytes) -> None:
        self.bench._write(self.bus, address, data)

    def read(self, address: int, length: int) -> bytes:
        return self.bench._read(self.bus, address, length)

    def close(self) -> None:
        self.bench.close()


# ---------------------------------------------------------------------- figures
def watchdog_trials(board: Board, trials: int, seed: int = 0, pwm: int = 100) -> list[float]:
    """Stop delays (s) of the firmware watchdog: a valid command at a random phase of the
    firmware's millis() tick, then silence; the delay runs from the packet's STOP to both channels
    stopped."""
    import random

    rng = random.Random(seed)
    delays = []
    seq = 0
    for _ in range(trials):
        board.run_for(rng.uniform(0.0, 0.01))
        seq = (seq + 1) % 256
        transfer = board.send(seq, pwm, -pwm)
        board.run_for(0.3)
        stopped = board.stopped_since(transfer.stop)
        if stopped is None:
            raise EmulatorError(f"the motors were still driving 0.3 s after the last command at {transfer.stop:.6f} s")
        delays.append(stopped - transfer.stop)
    return delays


def latency_trials(board: Board, commands: Sequence[tuple[int, int]]) -> list[tuple[float, float]]:
    """``(first, settled)`` s from each command's STOP to the first and the last change of the
    motor pins (the last one is the new duty taking effect at the PWM timer's next update)."""
    pins = board.wiring.motor_pins
    result = []
    for seq, (a, b) in enumerate(commands, 1):
        transfer = board.send(seq % 256, a, b)
        board.run_for(0.05)
        changes = board.changes(pins, transfer.stop, board.time)
        if changes:
            result.append((changes[0] - transfer.stop, changes[-1] - transfer.stop))
    return result


def _stats(values: Sequence[float], scale: float, unit: str, digits: int = 1) -> str:
    v = sorted(scale * x for x in values)
    return (f"min {v[0]:.{digits}f} {unit}, median {statistics.median(v):.{digits}f} {unit}, max {v[-1]:.{digits}f} "
            f"{unit} (n = {len(v)})")


def _runtime_figures() -> None:
    """The 5 Hz control loop on the committed recording, a seeded random policy, two boards."""
    import itertools
    import math

    import numpy as np

    from sacnav.config import env_config_from_dict
    from sacnav.envs.observation import ObservationBuilder
    from sacnav.robot.calibration import PwmCalibration
    from sacnav.robot.clock import FakeClock
    from sacnav.robot.config import DEFAULT_CALIBRATION, DEFAULT_RECORDING
    from sacnav.robot.exported import NumpyPolicy, PolicyMetadata
    from sacnav.robot.lidar import Recording, ReplayScanSource
    from sacnav.robot.loop import ControlLoop
    from sacnav.robot.pose import ReplayPose

    env = env_config_from_dict({"world": "two_rooms", "control_hz": 5})
    rng = np.random.default_rng(0)
    sizes = [ObservationBuilder.from_env_config(env).size, 32, 16]
    trunk = [(rng.normal(0, 1 / math.sqrt(a), (b, a)), rng.normal(0, 0.1, b)) for a, b in itertools.pairwise(sizes)]
    head = (0.5 * rng.normal(0, 1 / math.sqrt(sizes[-1]), (4, sizes[-1])), np.array([1.0, 0.0, 0.0, 0.0]))
    limit = env.robot.max_wheel_speed
    policy = NumpyPolicy(trunk, head, PolicyMetadata(sizes[0], 2, sizes[1:], [-limit] * 2, [limit] * 2, env))
    recording = Recording.load(fw.REPO / DEFAULT_RECORDING)
    calibration = PwmCalibration.load(fw.REPO / DEFAULT_CALIBRATION)
    clock = FakeClock()
    bus = EmulatedMotorBus(MotorConfig(pwm_limit=max(calibration.limits)), clock.now)
    scans = ReplayScanSource(recording, clock.now)
    if recording.poses is None or recording.goal is None:
        raise EmulatorError(f"the recording {DEFAULT_RECORDING} has no poses or no goal")
    loop = ControlLoop(policy, calibration, bus.driver(), scans, ReplayPose(recording.poses, lambda: scans.index),
                       recording.goal, recording.mount(), None, clock)
    wall = time.perf_counter()
    result = loop.run()
    wall = time.perf_counter() - wall
    latencies = bus.latencies()
    print(f"runtime: {result.steps} steps at 5 Hz ({result.duration_s:.1f} s simulated, {wall:.1f} s wall for both "
          f"boards), {len(bus.writes)} packets; command STOP to the first motor-pin change "
          f"{_stats([f for _, f, _ in latencies], 1e6, 'us', 0)}; to the last "
          f"{_stats([x for _, _, x in latencies], 1e6, 'us', 0)}")
    print("\n".join(bus.report()[1:3]))


def _figures(trials: int) -> int:
    import platform

    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor() or "unknown CPU")
    simavr = subprocess.run(["pkg-config", "--modversion", "simavr"], capture_output=True, text=True).stdout.strip()
    print(f"host: {cpu}; {fw._compiler_version()}; simavr {simavr}")
    builds = [build_sketch(SketchOptions(side=side)) for side in (0, 1)]
    for build in builds:
        print(f"{build.options.label()}: flash {build.flash} bytes (.text {build.text} + .data {build.data}) of "
              f"{fw.FLASH_MAX}, RAM {build.ram} bytes (.data {build.data} + .bss {build.bss}) of {fw.RAM_MAX}")
    for build in builds:
        label = build.options.label()
        wiring = WIRING[build.options.side]
        board = Board(build)
        print(f"{label}: I2C slave ready {1e3 * board.boot():.2f} ms after power-on")
        delays = watchdog_trials(board, trials, seed=build.options.side)
        print(f"{label}: watchdog, last valid packet's STOP to both channels stopped: {_stats(delays, 1e3, 'ms', 3)}")
        mixed = [(100, -100), (-100, 100), (0, 0), (100, -100), (50, -50), (200, -200), (-30, 30), (0, 0)] * 8
        flips = [(100, -100), (-100, 100)] * 16
        first = [f for f, _ in latency_trials(board, flips)]
        print(f"{label}: command STOP to the first pin change, direction reversals: {_stats(first, 1e6, 'us')}")
        settled = [s for _, s in latency_trials(board, mixed)]
        print(f"{label}: command STOP to the new duty in effect, mixed commands: {_stats(settled, 1e6, 'us')}")
        transfer = board.last_transfer()
        print(f"{label}: one 7-byte command write at {board.i2c_hz // 1000} kHz: "
              f"{1e6 * (transfer.stop - transfer.start):.1f} us, longest clock stretch "
              f"{1e6 * board.max_stretch:.1f} us")
        board.send(77, 100, 100)
        t0 = board.time + 0.01
        t1 = t0 + 0.0612  # 30 periods of Timer1, 60 of Timer0 (less a fraction)
        board.run_until(t1)
        print(f"{label}: PWM 100 over 61.2 ms, bench model vs simavr's own pin waveform: ENA pin {wiring.en_a} "
              f"{board.duty(wiring.en_a, t0, t1):.4f} vs {board.raw_duty(wiring.en_a, t0, t1):.4f}, ENB pin "
              f"{wiring.en_b} {board.duty(wiring.en_b, t0, t1):.4f} vs {board.raw_duty(wiring.en_b, t0, t1):.4f}")
        wall = time.perf_counter()
        start = board.time
        for seq in range(100):  # 10 s at the runtime's 10 Hz of packets
            board.send(seq, 60, 60)
            board.run_for(0.1)
        wall = time.perf_counter() - wall
        print(f"{label}: emulation speed {(board.time - start) / wall:.1f} simulated s per wall s (one board)")
    _runtime_figures()
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    trials = 200
    for arg in args:
        key, _, value = arg.partition("=")
        if key != "trials" or not value.isdigit() or int(value) < 1:
            print("usage: python -m sacnav.robot.emulator [trials=200]", file=sys.stderr)
            return 2
        trials = int(value)
    try:
        require_tools()
    except FileNotFoundError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return _figures(trials)


if __name__ == "__main__":
    os.environ.setdefault("PYTHONHASHSEED", "0")
    sys.exit(main())
