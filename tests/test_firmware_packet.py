"""The motor packet: the firmware's C header, compiled with the host's gcc, against the Python end.

Round trips both ways, corrupt packets rejected with the same reason on both ends, the 250 ms
watchdog (also across millis() wrap-around), and the sketch compiled for the ATmega328P where the
AVR toolchain and the Arduino core are installed.
"""

import ctypes
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from avr_tools import require

from sacnav.robot import firmware, packet
from sacnav.robot.motors import MotorConfig, MotorDriver

ROOT = Path(__file__).resolve().parents[1]
SKETCH = ROOT / "hardware" / "arduino" / "motor_node"
HEADER = SKETCH / "motor_packet.h"


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc not found: cannot compile motor_packet.h on the host")
    out = tmp_path_factory.mktemp("motor_packet") / "libmotor_packet.so"
    # The header's functions become external (MOTOR_PACKET_API empty) so that ctypes can call them.
    cmd = [gcc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-shared", "-fPIC",
           "-DMOTOR_PACKET_API=", "-x", "c", str(HEADER), "-o", str(out)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    c = ctypes.CDLL(str(out))
    u8p, i16p = ctypes.POINTER(ctypes.c_uint8), ctypes.POINTER(ctypes.c_int16)
    c.motor_crc8.argtypes, c.motor_crc8.restype = [u8p, ctypes.c_uint8], ctypes.c_uint8
    c.motor_packet_encode.argtypes = [ctypes.c_uint8, ctypes.c_int16, ctypes.c_int16, u8p]
    c.motor_packet_decode.argtypes = [u8p, ctypes.c_uint8, u8p, i16p]
    c.motor_packet_decode.restype = ctypes.c_int
    c.motor_link_init.argtypes = [ctypes.c_void_p]
    c.motor_link_receive.argtypes = [ctypes.c_void_p, u8p, ctypes.c_uint8, ctypes.c_uint32]
    c.motor_link_receive.restype = ctypes.c_int
    c.motor_link_output.argtypes = [ctypes.c_void_p, ctypes.c_uint32, i16p]
    c.motor_link_output.restype = ctypes.c_uint8
    c.motor_status_encode.argtypes = [ctypes.c_void_p, u8p]
    return c


def buf(data: bytes):
    return (ctypes.c_uint8 * max(len(data), 1))(*data)


def c_encode(lib, seq, a, b) -> bytes:
    out = (ctypes.c_uint8 * packet.PACKET_SIZE)()
    lib.motor_packet_encode(seq, a, b, out)
    return bytes(out)


def c_decode(lib, data: bytes):
    seq, pwm = ctypes.c_uint8(), (ctypes.c_int16 * 2)()
    code = lib.motor_packet_decode(buf(data), len(data), ctypes.byref(seq), pwm)
    return code, (seq.value, pwm[0], pwm[1])


class Link:
    """A motor_link_t in a buffer comfortably larger than the struct."""

    def __init__(self, lib):
        self.lib = lib
        self.mem = ctypes.create_string_buffer(64)
        lib.motor_link_init(self.mem)

    def receive(self, data: bytes, now: int) -> int:
        return self.lib.motor_link_receive(self.mem, buf(data), len(data), now)

    def output(self, now: int):
        pwm = (ctypes.c_int16 * 2)()
        driving = self.lib.motor_link_output(self.mem, now, pwm)
        return driving, (pwm[0], pwm[1])

    def status(self) -> bytes:
        out = (ctypes.c_uint8 * packet.STATUS_SIZE)()
        self.lib.motor_status_encode(self.mem, out)
        return bytes(out)


def test_header_constants_match_python():
    defines = dict(re.findall(r"#define\s+(MOTOR_\w+)\s+(0x[0-9A-Fa-f]+|\d+)", HEADER.read_text()))
    expected = {
        "MOTOR_PACKET_TYPE": packet.PACKET_TYPE, "MOTOR_PACKET_SIZE": packet.PACKET_SIZE,
        "MOTOR_STATUS_TYPE": packet.STATUS_TYPE, "MOTOR_STATUS_SIZE": packet.STATUS_SIZE,
        "MOTOR_PWM_MAX": packet.PWM_MAX, "MOTOR_WATCHDOG_MS": packet.WATCHDOG_MS,
        "MOTOR_OK": packet.OK, "MOTOR_ERR_LENGTH": packet.ERR_LENGTH, "MOTOR_ERR_TYPE": packet.ERR_TYPE,
        "MOTOR_ERR_CRC": packet.ERR_CRC, "MOTOR_ERR_RANGE": packet.ERR_RANGE,
        "MOTOR_ERR_DUPLICATE": packet.ERR_DUPLICATE, "MOTOR_FLAG_DRIVING": packet.FLAG_DRIVING,
        "MOTOR_FLAG_WATCHDOG": packet.FLAG_WATCHDOG, "MOTOR_FLAG_HAS_COMMAND": packet.FLAG_HAS_COMMAND,
    }
    assert {k: int(defines[k], 0) for k in expected} == expected


def test_crc8_check_value_on_both_ends(lib):
    data = b"123456789"
    assert packet.crc8(data) == lib.motor_crc8(buf(data), len(data)) == 0xF4  # CRC-8/SMBUS check value


def test_round_trip_between_python_and_c(lib):
    rng = np.random.default_rng(0)
    cases = [(0, 0, 0), (255, 255, -255), (1, -255, 255), (128, -1, 1)]
    cases += [(int(s), int(a), int(b)) for s, a, b in zip(rng.integers(0, 256, 200), rng.integers(-255, 256, 200),
                                                          rng.integers(-255, 256, 200), strict=True)]
    for seq, a, b in cases:
        data = packet.encode_command(seq, a, b)
        assert data == c_encode(lib, seq, a, b)
        assert c_decode(lib, data) == (packet.OK, (seq, a, b))
        assert packet.decode_command(data) == (seq, a, b)


def python_code(data: bytes) -> int:
    try:
        packet.decode_command(data)
    except packet.PacketError as err:
        return err.code
    return packet.OK


def test_corrupt_packets_rejected_for_the_same_reason(lib):
    good = packet.encode_command(7, 120, -35)
    corrupt = [bytes(b ^ (1 << bit) if i == byte else b for i, b in enumerate(good))
               for byte in range(len(good)) for bit in range(8)]  # every single-bit error
    corrupt += [good[:-1], good + b"\x00", b"", bytes([0x00]) + good[1:]]
    for data in corrupt:
        code, _ = c_decode(lib, data)
        assert code != packet.OK, data.hex()
        assert code == python_code(data), data.hex()
    # A PWM beyond 255 with a valid CRC: rejected as out of range, not as corrupt.
    body = bytes([packet.PACKET_TYPE, 3]) + (256).to_bytes(2, "little", signed=True) + (0).to_bytes(2, "little")
    data = body + bytes([packet.crc8(body)])
    assert c_decode(lib, data)[0] == python_code(data) == packet.ERR_RANGE
    with pytest.raises(ValueError, match="pwm_a"):
        packet.encode_command(0, 256, 0)


def test_watchdog_stops_motors_250_ms_after_the_last_valid_packet(lib):
    link = Link(lib)
    assert link.output(0) == (0, (0, 0))  # nothing received: stopped
    assert link.receive(packet.encode_command(1, 100, -100), 1000) == packet.OK
    assert link.output(1000) == (1, (100, -100))
    assert link.output(1249) == (1, (100, -100))
    assert link.output(1250) == (0, (0, 0))
    assert packet.decode_status(link.status()).watchdog_tripped
    assert link.output(1260) == (0, (0, 0))  # stays stopped
    # A corrupt packet does not revive it; the next valid one does.
    good = packet.encode_command(2, 50, 50)
    assert link.receive(good[:-1] + bytes([good[-1] ^ 0xFF]), 1300) == packet.ERR_CRC
    assert link.output(1300) == (0, (0, 0))
    assert link.receive(packet.encode_command(2, 50, 50), 1300) == packet.OK
    assert link.output(1540) == (1, (50, 50))
    assert link.output(1550) == (0, (0, 0))


def test_repeated_packet_does_not_feed_the_watchdog(lib):
    link = Link(lib)
    data = packet.encode_command(9, 80, 80)
    assert link.receive(data, 0) == packet.OK
    assert link.receive(data, 200) == packet.ERR_DUPLICATE
    assert link.output(249) == (1, (80, 80))
    assert link.output(250) == (0, (0, 0))
    # A late retry of the same packet does not restart what the watchdog stopped; a new one does.
    assert link.receive(data, 300) == packet.ERR_DUPLICATE
    assert link.output(300) == (0, (0, 0))
    assert link.receive(packet.encode_command(10, 80, 80), 310) == packet.OK
    assert link.output(310) == (1, (80, 80))


def test_first_packet_is_accepted_whatever_its_sequence_number(lib):
    for seq in (0, 1, 255):
        link = Link(lib)
        assert link.receive(packet.encode_command(seq, 5, 5), 0) == packet.OK


def test_watchdog_across_millis_wraparound(lib):
    link = Link(lib)
    start = 2**32 - 100
    assert link.receive(packet.encode_command(1, 10, 20), start) == packet.OK
    assert link.output((start + 249) % 2**32) == (1, (10, 20))  # 149 ms after the wrap
    assert link.output((start + 250) % 2**32) == (0, (0, 0))
    # After the trip the command is gone: nothing revives it when millis() comes round again.
    assert link.output(start + 10) == (0, (0, 0))


def test_status_round_trip_and_counters(lib):
    link = Link(lib)
    link.receive(packet.encode_command(4, 30, 0), 0)
    link.receive(b"\x01\x02", 10)  # wrong length
    link.receive(packet.encode_command(5, 0, -30), 20)
    status = packet.decode_status(link.status())
    assert status == packet.MotorStatus(last_seq=5, driving=True, watchdog_tripped=False, has_command=True,
                                        accepted=2, rejected=1)
    assert packet.encode_status(status) == link.status()
    with pytest.raises(packet.PacketError, match="CRC"):
        packet.decode_status(link.status()[:-1] + bytes([link.status()[-1] ^ 0xFF]))


def test_driver_packets_are_accepted_by_the_firmware_logic(lib):
    """Every packet MotorDriver sends, including resends and the sequence wrap, is a fresh command."""
    driver, bus = MotorDriver.fake(MotorConfig(pwm_limit=85))
    for i in range(300):
        driver.command(i % 171 - 85, 85 - i % 171)
        driver.resend()
    driver.stop()
    for address, sign in ((0x08, 1), (0x09, -1)):
        link = Link(lib)
        writes = [data for _, a, data in bus.writes if a == address]
        assert len(writes) == 601
        for t, data in enumerate(writes):
            assert link.receive(data, 10 * t) == packet.OK
        assert link.output(10 * len(writes)) == (1, (0, 0))  # the stop command in force
        assert packet.decode_command(writes[-3])[1:] == (sign * (299 % 171 - 85),) * 2


# ---------------------------------------------------------------------- the sketch on the ATmega328P
@pytest.mark.parametrize("options", [{}, {"side": 1, "channels": 1, "hw_watchdog": True, "pwm_limit": 85}],
                         ids=["left", "right-1ch-wdt"])
def test_sketch_compiles_for_atmega328p(options):
    """The sketch (warnings as errors) with the Arduino core for the Nano; tests/test_firmware_avr.py
    runs the result on an emulated ATmega328P."""
    require(firmware.missing_tools(), firmware.AVR_PACKAGES, "AVR toolchain or Arduino core")
    build = firmware.build_sketch(firmware.SketchOptions(**options))
    assert build.hex.is_file() and build.elf.is_file()
    assert build.flash <= firmware.FLASH_MAX  # the Nano's flash, less the bootloader
    assert build.ram <= firmware.RAM_MAX - 512  # RAM, leaving room for the stack
