"""The motor bus: (left, right) PWM from the Jetson to the two Arduino Nanos over I2C.

Each side's Nano drives that side's front and rear motor; skid steering gives both the same PWM.
:class:`MotorDriver` numbers the packets, checks every value against its PWM limit before anything
goes on the wire, retries failed writes and stops both sides on request. The bus is an
:class:`I2CBus`: :class:`SMBus2Bus` on the robot (Linux ``/dev/i2c-N`` through smbus2), or
:class:`FakeI2CBus`, which records and decodes what would have been sent.

Defaults follow the thesis's wiring (its Fig. 5.3): the left Nano on the Jetson AGX Xavier's I2C
bus 8 (40-pin header pins 3 SDA, 5 SCL, 6 GND), the right one on bus 1 (pins 27 SDA, 28 SCL,
25 GND).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Protocol

from sacnav.config import ConfigError
from sacnav.robot.packet import (
    PWM_MAX,
    STATUS_SIZE,
    MotorStatus,
    decode_command,
    decode_status,
    encode_command,
    encode_status,
)

log = logging.getLogger(__name__)

SIDES = ("left", "right")


class PwmLimitError(ValueError):
    """A PWM command outside the driver's limit; nothing was sent."""


class MotorBusError(OSError):
    """An I2C transfer to a Nano failed after its retries."""


class I2CBus(Protocol):
    """Raw I2C transfers to 7-bit addresses."""

    def write(self, address: int, data: bytes) -> None: ...

    def read(self, address: int, length: int) -> bytes: ...

    def close(self) -> None: ...


class SMBus2Bus:
    """A Linux I2C bus ``/dev/i2c-<bus>`` through smbus2 (``pip install 'sacnav[robot]'``).

    Writes and reads are plain I2C messages (``i2c_rdwr``), without an SMBus command byte: the
    Nano sees exactly the packet bytes.
    """

    def __init__(self, bus: int):
        try:
            from smbus2 import SMBus, i2c_msg
        except ImportError as err:  # pragma: no cover - depends on the install
            raise ImportError("the I2C motor bus needs smbus2: pip install 'sacnav[robot]'") from err
        self._msg = i2c_msg
        self._bus = SMBus(bus)
        self.bus = bus

    def write(self, address: int, data: bytes) -> None:
        self._bus.i2c_rdwr(self._msg.write(address, list(data)))

    def read(self, address: int, length: int) -> bytes:
        msg = self._msg.read(address, length)
        self._bus.i2c_rdwr(msg)
        return bytes(msg)

    def close(self) -> None:
        self._bus.close()


class FakeI2CBus:
    """An I2C bus without hardware: records every write, answers reads with a Nano's status.

    ``fail_writes``: that many next writes raise ``OSError`` (errno 121, as a missing device does).
    """

    def __init__(self, clock: Callable[[], float] = time.monotonic):
        self.clock = clock
        self.writes: list[tuple[float, int, bytes]] = []  # (time s, address, bytes)
        self.fail_writes = 0
        self.closed = False

    def write(self, address: int, data: bytes) -> None:
        if self.closed:
            raise OSError("fake I2C bus is closed")
        if self.fail_writes > 0:
            self.fail_writes -= 1
            raise OSError(121, "Remote I/O error (fake bus told to fail)")
        self.writes.append((self.clock(), address, bytes(data)))

    def commands(self, address: int) -> list[tuple[int, int, int]]:
        """Decoded ``(seq, pwm_a, pwm_b)`` of every command written to ``address``."""
        return [decode_command(data) for _, a, data in self.writes if a == address]

    def last_pwm(self, address: int) -> tuple[int, int] | None:
        """The PWM of the last command written to ``address``, or ``None``."""
        commands = self.commands(address)
        return commands[-1][1:] if commands else None

    def read(self, address: int, length: int) -> bytes:
        commands = self.commands(address)
        seq, a, b = commands[-1] if commands else (0, 0, 0)
        status = encode_status(MotorStatus(seq, bool(a or b), False, bool(commands), len(commands) % 256, 0))
        return status[:length]

    def close(self) -> None:
        self.closed = True


@dataclass
class MotorConfig:
    """Where the two Nanos are and how hard they may be driven."""

    left_bus: int = 8  # /dev/i2c-8 (Jetson AGX Xavier header pins 3, 5)
    right_bus: int = 1  # /dev/i2c-1 (header pins 27, 28)
    left_address: int = 0x08  # 7-bit; matches MOTOR_NODE_ADDRESS in motor_node.ino
    right_address: int = 0x09
    pwm_limit: int = PWM_MAX  # counts; the runtime lowers it to the calibration's limit
    write_retries: int = 1  # extra attempts after a failed write

    def validate(self) -> MotorConfig:
        for side in SIDES:
            address = getattr(self, f"{side}_address")
            if not isinstance(address, int) or not 0x08 <= address <= 0x77:
                raise ConfigError(f"motors.{side}_address must be a 7-bit I2C address in 0x08..0x77, got {address!r}")
            bus = getattr(self, f"{side}_bus")
            if not isinstance(bus, int) or bus < 0:
                raise ConfigError(f"motors.{side}_bus must be a bus number >= 0 (/dev/i2c-N), got {bus!r}")
        if self.left_bus == self.right_bus and self.left_address == self.right_address:
            raise ConfigError(f"both Nanos are at address 0x{self.left_address:02X} on bus {self.left_bus}; give them "
                              f"different addresses or buses")
        if not isinstance(self.pwm_limit, int) or not 0 <= self.pwm_limit <= PWM_MAX:
            raise ConfigError(f"motors.pwm_limit must be an integer in 0..{PWM_MAX} counts, got {self.pwm_limit!r}")
        if not isinstance(self.write_retries, int) or self.write_retries < 0:
            raise ConfigError(f"motors.write_retries must be an integer >= 0, got {self.write_retries!r}")
        return self


class MotorDriver:
    """Sends (left, right) PWM commands to the two Nanos.

    ``buses`` maps bus numbers to :class:`I2CBus` objects (the same object may serve both
    sides). Every command gets the next sequence number (mod 256), the same for both sides.
    """

    def __init__(self, config: MotorConfig, buses: Mapping[int, I2CBus]):
        self.config = config.validate()
        missing = {config.left_bus, config.right_bus} - set(buses)
        if missing:
            raise ConfigError(f"no I2C bus given for bus number(s) {sorted(missing)}")
        self.buses = dict(buses)
        self._targets = {"left": (self.buses[config.left_bus], config.left_address),
                         "right": (self.buses[config.right_bus], config.right_address)}
        self.seq = 0
        self.last: tuple[int, int] = (0, 0)

    @classmethod
    def open(cls, config: MotorConfig) -> MotorDriver:
        """The driver on the robot's I2C buses (smbus2)."""
        config.validate()
        return cls(config, {n: SMBus2Bus(n) for n in {config.left_bus, config.right_bus}})

    @classmethod
    def fake(cls, config: MotorConfig | None = None,
             clock: Callable[[], float] = time.monotonic) -> tuple[MotorDriver, FakeI2CBus]:
        """A driver on one :class:`FakeI2CBus` standing in for both buses."""
        config = config or MotorConfig()
        bus = FakeI2CBus(clock)
        return cls(config, {config.left_bus: bus, config.right_bus: bus}), bus

    def command(self, left: int, right: int) -> None:
        """Send PWM counts (sign = direction) to the left and right motors.

        Raises :class:`PwmLimitError` (sending nothing) for a value that is not an integer within
        ``+-pwm_limit``, :class:`MotorBusError` when a write fails after its retries.
        """
        limit = self.config.pwm_limit
        values = []
        for side, value in zip(SIDES, (left, right), strict=True):
            try:
                integer = int(value)
            except (TypeError, ValueError, OverflowError):
                integer = None
            if integer is None or integer != value or abs(integer) > limit:
                raise PwmLimitError(f"{side} PWM must be an integer within +-{limit} counts, got {value!r}")
            values.append(integer)
        self._send(values[0], values[1])

    def resend(self) -> None:
        """Repeat the last command with a new sequence number (feeds the Nanos' watchdogs)."""
        self._send(*self.last)

    def stop(self) -> bool:
        """Command zero PWM on both sides; never raises. Returns whether both writes went out
        (if not, the Nanos' watchdogs stop the motors within 250 ms)."""
        self.last = (0, 0)
        ok = True
        seq = self._next_seq()
        for side in SIDES:
            try:
                self._write(side, encode_command(seq, 0, 0))
            except Exception as err:
                ok = False
                log.error("stop command to the %s Nano failed: %s", side, err)
        return ok

    def status(self) -> dict[str, MotorStatus]:
        """Each Nano's status (last accepted sequence number, watchdog, counters)."""
        result = {}
        for side in SIDES:
            bus, address = self._targets[side]
            result[side] = decode_status(bus.read(address, STATUS_SIZE))
        return result

    def close(self) -> None:
        """Stop the motors and close the buses."""
        self.stop()
        for bus in {id(b): b for b in self.buses.values()}.values():
            bus.close()

    # ------------------------------------------------------------------ internals
    def _next_seq(self) -> int:
        seq = self.seq
        self.seq = (self.seq + 1) % 256
        return seq

    def _send(self, left: int, right: int) -> None:
        seq = self._next_seq()
        for side, pwm in zip(SIDES, (left, right), strict=True):
            self._write(side, encode_command(seq, pwm, pwm))
        self.last = (left, right)

    def _write(self, side: str, data: bytes) -> None:
        bus, address = self._targets[side]
        for attempt in range(self.config.write_retries + 1):
            try:
                bus.write(address, data)
                return
            except OSError as err:
                if attempt == self.config.write_retries:
                    raise MotorBusError(f"I2C write to the {side} Nano (address 0x{address:02X}) failed after "
                                        f"{attempt + 1} attempt(s): {err}") from err
                log.warning("I2C write to the %s Nano failed (%s); retrying", side, err)
