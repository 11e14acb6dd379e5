"""The I2C motor command packet, the Python end of ``hardware/arduino/motor_node/motor_packet.h``.

Command (7 bytes): type ``0xA1``, sequence number, PWM of motor A (front) and motor B (rear) as
little-endian int16 counts in ``[-255, 255]`` (sign = direction, positive drives forward), CRC-8.
Status (6 bytes, read back): type ``0xB1``, last accepted sequence number, flags, accepted count,
rejected count, CRC-8. The CRC is CRC-8/SMBUS (polynomial 0x07, initial value 0) over the bytes
before it. The C header documents the receiver's rules (duplicates, the 250 ms watchdog); the
tests compile it and check both ends against each other.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

PACKET_TYPE = 0xA1
PACKET_SIZE = 7
STATUS_TYPE = 0xB1
STATUS_SIZE = 6
PWM_MAX = 255  # counts, the Nano's 8-bit analogWrite
WATCHDOG_MS = 250  # ms without an accepted command before the Nano stops its motors

OK, ERR_LENGTH, ERR_TYPE, ERR_CRC, ERR_RANGE, ERR_DUPLICATE = range(6)
ERROR_NAMES = {ERR_LENGTH: "length", ERR_TYPE: "type", ERR_CRC: "crc", ERR_RANGE: "range",
               ERR_DUPLICATE: "duplicate"}

FLAG_DRIVING, FLAG_WATCHDOG, FLAG_HAS_COMMAND = 0x01, 0x02, 0x04

_COMMAND = struct.Struct("<BBhh")
_STATUS = struct.Struct("<BBBBB")


class PacketError(ValueError):
    """A packet that the receiver would reject; ``code`` is the header's ``MOTOR_ERR_*`` value."""

    def __init__(self, code: int, message: str):
        super().__init__(message)
        self.code = code


def _crc_table() -> tuple[int, ...]:
    table = []
    for byte in range(256):
        crc = byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x07) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
        table.append(crc)
    return tuple(table)


_CRC_TABLE = _crc_table()


def crc8(data: bytes) -> int:
    """CRC-8/SMBUS of ``data`` (``crc8(b"123456789") == 0xF4``)."""
    crc = 0
    for byte in data:
        crc = _CRC_TABLE[crc ^ byte]
    return crc


def encode_command(seq: int, pwm_a: int, pwm_b: int) -> bytes:
    """The 7-byte command for one Nano: sequence number 0..255, PWM counts within +-PWM_MAX."""
    seq = _integer("sequence number", seq, 0, 255)
    a = _integer("pwm_a", pwm_a, -PWM_MAX, PWM_MAX)
    b = _integer("pwm_b", pwm_b, -PWM_MAX, PWM_MAX)
    body = _COMMAND.pack(PACKET_TYPE, seq, a, b)
    return body + bytes([crc8(body)])


def _integer(name: str, value: object, lo: int, hi: int) -> int:
    try:
        integer = int(value)  # type: ignore[call-overload]
    except (TypeError, ValueError, OverflowError):
        integer = None
    if integer is None or integer != value or not lo <= integer <= hi:
        raise ValueError(f"{name} must be an integer in [{lo}, {hi}], got {value!r}")
    return integer


def decode_command(data: bytes) -> tuple[int, int, int]:
    """``(seq, pwm_a, pwm_b)`` of a command; :class:`PacketError` for what the Nano rejects."""
    data = bytes(data)
    if len(data) != PACKET_SIZE:
        raise PacketError(ERR_LENGTH, f"command packet must be {PACKET_SIZE} bytes, got {len(data)}")
    if data[0] != PACKET_TYPE:
        raise PacketError(ERR_TYPE, f"command packet type must be 0x{PACKET_TYPE:02X}, got 0x{data[0]:02X}")
    if crc8(data[:-1]) != data[-1]:
        raise PacketError(ERR_CRC, f"command packet CRC 0x{data[-1]:02X} does not match 0x{crc8(data[:-1]):02X}")
    _, seq, a, b = _COMMAND.unpack(data[:-1])
    if abs(a) > PWM_MAX or abs(b) > PWM_MAX:
        raise PacketError(ERR_RANGE, f"PWM ({a}, {b}) outside [-{PWM_MAX}, {PWM_MAX}]")
    return seq, a, b


@dataclass(frozen=True)
class MotorStatus:
    """What a Nano reports: last accepted sequence number, flags and packet counters."""

    last_seq: int
    driving: bool  # motors running a nonzero command
    watchdog_tripped: bool  # the watchdog has stopped the motors since boot
    has_command: bool  # a command is in force (not timed out)
    accepted: int  # accepted commands, mod 256
    rejected: int  # rejected packets, saturating at 255


def encode_status(status: MotorStatus) -> bytes:
    """The status bytes a Nano would send (for fakes and tests)."""
    flags = (FLAG_DRIVING * status.driving) | (FLAG_WATCHDOG * status.watchdog_tripped) | (
        FLAG_HAS_COMMAND * status.has_command)
    body = _STATUS.pack(STATUS_TYPE, status.last_seq, flags, status.accepted % 256, min(status.rejected, 255))
    return body + bytes([crc8(body)])


def decode_status(data: bytes) -> MotorStatus:
    """Parse a status read; :class:`PacketError` if its length, type or CRC is wrong."""
    data = bytes(data)
    if len(data) != STATUS_SIZE:
        raise PacketError(ERR_LENGTH, f"status packet must be {STATUS_SIZE} bytes, got {len(data)}")
    if data[0] != STATUS_TYPE:
        raise PacketError(ERR_TYPE, f"status packet type must be 0x{STATUS_TYPE:02X}, got 0x{data[0]:02X}")
    if crc8(data[:-1]) != data[-1]:
        raise PacketError(ERR_CRC, f"status packet CRC 0x{data[-1]:02X} does not match 0x{crc8(data[:-1]):02X}")
    _, seq, flags, accepted, rejected = _STATUS.unpack(data[:-1])
    return MotorStatus(seq, bool(flags & FLAG_DRIVING), bool(flags & FLAG_WATCHDOG), bool(flags & FLAG_HAS_COMMAND),
                       accepted, rejected)
