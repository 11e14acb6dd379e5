"""The motor firmware as it would be flashed: built for the Nano, run on an emulated ATmega328P.

The sketch is built with the Arduino core for both sides (ELF and HEX); the HEX runs on simavr's
ATmega328P behind the bench in hardware/emulator/motor_bench.c, which plays the Jetson as I2C master
with the bytes of sacnav.robot.packet and records the pins. Checked on the real binary: the duty and
direction of both L298N channels for commands on both sides and in the wiring variants, rejected
packets, the 250 ms watchdog, the status read, and the robot runtime's 5 Hz loop against two
emulated boards, down to the pins going to zero when it stops.

The tests need gcc-avr, avr-libc, arduino-core-avr, simavr and libsimavr-dev; `make test` installs
them where apt is available as root. Elsewhere they skip, saying so; with SACNAV_REQUIRE_AVR=1 (CI)
a missing tool fails instead.
"""

import errno
import itertools
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from avr_tools import require

from sacnav.config import ConfigError, env_config_from_dict
from sacnav.envs.observation import ObservationBuilder
from sacnav.robot import emulator, firmware, packet
from sacnav.robot.calibration import PwmCalibration
from sacnav.robot.clock import FakeClock
from sacnav.robot.config import RuntimeConfig, SafetyConfig
from sacnav.robot.emulator import WIRING, Board, Channel, EmulatedMotorBus, expected_duty
from sacnav.robot.exported import NumpyPolicy, PolicyMetadata
from sacnav.robot.lidar import Recording, ReplayScanSource
from sacnav.robot.loop import ControlLoop
from sacnav.robot.motors import MotorBusError, MotorConfig
from sacnav.robot.pose import ReplayPose
from sacnav.robot.runtime import main

ROOT = Path(__file__).resolve().parents[1]
ENV = env_config_from_dict({"world": "two_rooms", "control_hz": 5})
WATCHDOG = packet.WATCHDOG_MS / 1000
# millis() advances in steps of 1.024 ms (one Timer0 overflow), with a double step every 42 or 43
# of them; the firmware's "250 ms" is 250 millis() counts, so it ends within a tick of 250 ms.
WATCHDOG_SLACK = 1.2e-3


@pytest.fixture(scope="session")
def toolchain():
    require(firmware.missing_tools() + emulator.missing_tools(), firmware.AVR_PACKAGES + emulator.SIMAVR_PACKAGES,
            "AVR toolchain or simavr")


@pytest.fixture(scope="session")
def build(toolchain):
    """``build(side=..., **options)``: the sketch built once per set of options."""
    cache = {}

    def make(**options):
        key = firmware.SketchOptions(**options)
        if key not in cache:
            cache[key] = firmware.build_sketch(key)
        return cache[key]

    return make


def boot(build, **options) -> Board:
    board = Board(build(**options))
    board.boot()
    return board


def expected(options: firmware.SketchOptions, a: int, b: int) -> tuple[Channel, Channel]:
    """What the sketch's documentation promises for the command (a, b): limit, inversion, the
    one-channel wiring, braking (enable high, inputs low) or coasting (enable low) at zero."""
    limit = 255 if options.pwm_limit is None else options.pwm_limit
    brake = True if options.brake is None else options.brake
    values = [-a if options.invert_a else a, -b if options.invert_b else b]
    if options.channels == 1:
        values[1] = 0
    wiring = WIRING[options.side]
    result = []
    for value, pin in zip(values, (wiring.en_a, wiring.en_b), strict=True):
        value = max(-limit, min(limit, value))
        if value == 0:
            result.append(Channel(1.0 if brake else 0.0, 0, 0))
        else:
            result.append(Channel(expected_duty(pin, value), int(value > 0), int(value < 0)))
    return result[0], result[1]


def measure(board: Board, t0: float, periods: int = 2) -> tuple[Channel, Channel]:
    """Both channels, each enable pin over whole periods of its own PWM from t0."""
    wiring = WIRING[board.side]
    board.run_until(t0)
    channels = []
    for en, ia, ib in ((wiring.en_a, wiring.in1, wiring.in2), (wiring.en_b, wiring.in3, wiring.in4)):
        t1 = t0 + periods * (board.period(en, t0) or 2e-3)  # a digital enable: any window
        board.run_until(t1)
        steady = [board.duty(p, t0, t1) for p in (ia, ib)]
        assert all(d in (0.0, 1.0) for d in steady), f"direction pins {ia}, {ib} changed within the window"
        channels.append(Channel(board.duty(en, t0, t1), int(steady[0]), int(steady[1])))
    return channels[0], channels[1]


def assert_channels(measured, wanted, context):
    for name, m, w in zip("AB", measured, wanted, strict=True):
        assert (m.in_a, m.in_b) == (w.in_a, w.in_b), f"{context}: channel {name} direction {m} != {w}"
        assert m.duty == pytest.approx(w.duty, abs=1e-4), f"{context}: channel {name} duty {m} != {w}"


# ---------------------------------------------------------------------- the build
@pytest.mark.parametrize("side", [0, 1])
def test_sketch_builds_for_the_nano_as_elf_and_hex(build, side):
    fw = build(side=side)
    assert 1000 < fw.flash <= firmware.FLASH_MAX
    assert fw.ram <= firmware.RAM_MAX - 512  # the rest is the stack's
    # The HEX is the ELF's program image byte for byte (.text then .data), from address 0.
    binary = fw.elf.with_suffix(".test.bin")
    subprocess.run(["avr-objcopy", "-O", "binary", "-R", ".eeprom", str(fw.elf), str(binary)], check=True)
    image = firmware.read_hex(fw.hex)
    assert sorted(image) == list(range(fw.flash))
    assert bytes(image[a] for a in range(fw.flash)) == binary.read_bytes()
    binary.unlink()
    # The sketch's default address for the side is the one hardware/README.md and MotorConfig use.
    default = MotorConfig().left_address if side == 0 else MotorConfig().right_address
    assert build(side=side, address=default).hex.read_bytes() == fw.hex.read_bytes()
    assert build(side=side, address=0x30).hex.read_bytes() != fw.hex.read_bytes()


def test_the_elf_runs_exactly_like_the_hex(build):
    fw = build(side=1)
    runs = []
    for image in ("hex", "elf"):
        board = Board(fw, image=image)
        board.boot()
        for seq, (a, b) in enumerate(COMMANDS, 1):
            board.send(seq, a, b)
            board.run_for(0.02)
        runs.append(([board.segments(p) for p in WIRING[1].motor_pins], board.status(), board.time))
    assert runs[0] == runs[1]
    assert len(runs[0][0][0]) > len(COMMANDS) // 2  # the pins did move


def test_sketch_options_are_checked():
    with pytest.raises(ValueError, match="side"):
        firmware.SketchOptions(side=2).validate()
    with pytest.raises(ValueError, match=r"pwm_limit.*300"):
        firmware.SketchOptions(pwm_limit=300).defines()
    with pytest.raises(ValueError, match=r"address.*0x7"):
        firmware.SketchOptions(address=0x7F).validate()
    assert firmware.SketchOptions(side=1, invert_b=True).defines() == ["-DMOTOR_NODE_SIDE=1", "-DMOTOR_INVERT_B=1"]


# ---------------------------------------------------------------------- commands to pins
@pytest.mark.parametrize("side", [0, 1])
def test_every_pwm_value_drives_both_channels(build, side):
    """All 511 values on channel A, the mirror image on B, each command a fresh packet."""
    board = boot(build, side=side)
    options = firmware.SketchOptions(side=side)
    for seq, value in enumerate(range(-255, 256)):
        transfer = board.send(seq % 256, value, -value)
        assert_channels(measure(board, transfer.stop + 2.5e-3), expected(options, value, -value),
                        f"side {side} PWM ({value}, {-value})")
    status = board.status()
    assert (status.accepted, status.rejected, status.watchdog_tripped) == (511 % 256, 0, False)


VARIANTS = {
    "left-inverted-a": {"side": 0, "invert_a": True},
    "right-inverted-b": {"side": 1, "invert_b": True},
    "left-one-channel": {"side": 0, "channels": 1},
    "right-one-channel": {"side": 1, "channels": 1},
    "right-limit-85-coast": {"side": 1, "pwm_limit": 85, "brake": False},
}
COMMANDS = [(0, 0), (1, -1), (37, 200), (128, -128), (254, 255), (255, -255), (-1, 100), (-100, 0), (-255, 254),
            (85, -86), (0, 0)]


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_wiring_variants_drive_the_pins_they_promise(build, variant):
    options = firmware.SketchOptions(**VARIANTS[variant])
    board = boot(build, **VARIANTS[variant])
    for seq, (a, b) in enumerate(COMMANDS, 1):
        transfer = board.send(seq, a, b)
        t0 = transfer.stop + 2.5e-3
        assert_channels(measure(board, t0, periods=4), expected(options, a, b), f"{variant} PWM ({a}, {b})")
        # The LED shows a nonzero command in force (channel B's value ignored with one channel).
        led = int(a != 0 or (b != 0 and options.channels != 1))
        assert board.level(emulator.LED_PIN, board.time) == led, f"{variant} LED for ({a}, {b})"


def test_timer0_pwm_model_matches_simavrs_own_waveform(build):
    """simavr emulates Timer0's fast PWM itself; the bench's model of the pin must agree with it."""
    board = boot(build, side=0)
    pin = WIRING[0].en_b
    for seq, value in enumerate((1, 50, 100, 128, 200, 254), 1):
        transfer = board.send(seq, 0, value)
        t0 = transfer.stop + 2.5e-3
        board.run_until(t0)
        t1 = t0 + 10 * board.period(pin, t0)
        board.run_until(t1)
        assert board.duty(pin, t0, t1) == pytest.approx(board.raw_duty(pin, t0, t1), abs=2e-4), value
        assert board.duty(pin, t0, t1) == pytest.approx((value + 1) / 256, abs=1e-4)


def test_motors_stay_stopped_from_power_on_until_a_command(build):
    board = Board(build(side=0))
    board.run_until(0.2)
    wiring = WIRING[0]
    pins = (wiring.in1, wiring.in2, wiring.in3, wiring.in4)
    for t in [0.0, *board.changes(pins, 0.0, board.time)]:
        assert board.drive_at(t) == (0, 0), f"a motor input pair drove at {t:.6f} s after power-on"
    a, b = board.channels(0.1, 0.2)
    assert a == b == Channel(1.0, 0, 0)  # braked
    # The pins float (inputs) only until setup() makes them outputs, well under a millisecond.
    driven = [next(s.t for s in board.segments(p) if s.kind != emulator.K_INPUT) for p in wiring.motor_pins]
    assert max(driven) < 1e-3
    assert board.status() == packet.MotorStatus(0, False, False, False, 0, 0)


@pytest.mark.parametrize("pullups", [None, True])
def test_i2c_pullups_to_5v_are_off_unless_asked_for(build, pullups):
    board = Board(build(side=0, i2c_pullups=pullups))
    board.boot()
    board.run_for(0.01)
    for pin in (emulator.SDA_PIN, emulator.SCL_PIN):
        last = board.segments(pin)[-1]
        assert last.kind == emulator.K_INPUT
        assert last.level == (1 if pullups else 0), f"pin {pin} pull-up"


# ---------------------------------------------------------------------- packets the firmware refuses
def test_bad_crc_short_packet_and_repeated_sequence_change_nothing(build):
    board = boot(build, side=1)
    address = board.address
    good = packet.encode_command(7, 120, -60)
    transfer = board.write(address, good)
    board.run_for(0.01)
    settled = board.time
    before = measure(board, settled)
    range_body = bytes([packet.PACKET_TYPE, 8]) + (256).to_bytes(2, "little", signed=True) + bytes(2)
    bad = {
        "bad CRC": good[:-1] + bytes([good[-1] ^ 0x5A]),
        "short": good[:-1],
        "long": good + b"\x00",
        "wrong type": bytes([0xA2]) + good[1:-1] + bytes([packet.crc8(bytes([0xA2]) + good[1:-1])]),
        "PWM out of range": range_body + bytes([packet.crc8(range_body)]),
        "empty write": b"",
        "repeated sequence number": packet.encode_command(7, -200, 200),  # valid, but seq 7 again
    }
    for data in bad.values():
        board.write(address, data)
        board.run_for(0.01)
    assert_channels(measure(board, board.time), before, "after the bad packets")
    assert board.changes(WIRING[1].motor_pins, settled, board.time) == []  # not a single pin moved
    status = board.status()
    assert (status.last_seq, status.accepted, status.rejected) == (7, 1, len(bad) - 1)  # duplicates are not errors
    assert status.driving and not status.watchdog_tripped
    # None of them fed the watchdog: the motors stop 250 ms after the one good packet.
    board.run_until(transfer.stop + 0.3)
    assert board.stopped_since(transfer.stop) - transfer.stop == pytest.approx(WATCHDOG, abs=WATCHDOG_SLACK)


def test_a_repeated_packet_does_not_keep_the_motors_running(build):
    board = boot(build, side=0)
    data = packet.encode_command(9, 90, 90)
    first = board.write(board.address, data)
    for _ in range(5):  # a bus retry every 50 ms
        board.run_for(0.05)
        board.write(board.address, data)
    board.run_until(first.stop + 0.3)
    assert board.stopped_since(first.stop) - first.stop == pytest.approx(WATCHDOG, abs=WATCHDOG_SLACK)
    assert board.status().accepted == 1


def test_a_board_ignores_other_addresses(build):
    board = boot(build, side=0)
    with pytest.raises(OSError) as err:
        board.write(0x09, packet.encode_command(1, 100, 100))
    assert err.value.errno == errno.ENXIO
    with pytest.raises(OSError, match="address"):
        board.read(0x09, 6)
    board.run_for(0.01)
    assert board.status() == packet.MotorStatus(0, False, False, False, 0, 0)
    assert board.drive_at(board.time) == (0, 0)


def test_the_board_answers_again_after_an_oversized_write(build):
    """Arduino's Wire refuses the 34th byte of a write by clearing TWEA, which leaves the TWI deaf
    to its own address; the firmware's loop re-arms it, and the refused write is not a command."""
    board = boot(build, side=0)
    with pytest.raises(OSError) as err:
        board.write(0x08, bytes(40))  # Wire's buffer holds 32 bytes; the 33rd is acknowledged and dropped
    assert err.value.errno == errno.EREMOTEIO and "(33 acknowledged)" in str(err.value)
    refused_at = board.time
    board.run_for(0.01)
    assert board.status() == packet.MotorStatus(0, False, False, False, 0, 0)  # answers, nothing taken
    transfer = board.send(1, 10, 10)
    assert transfer.stop - refused_at < 0.02
    board.run_for(0.01)
    status = board.status()
    assert status.accepted == 1 and status.has_command and status.driving


# ---------------------------------------------------------------------- the watchdog
@pytest.mark.parametrize("side", [0, 1])
def test_watchdog_stops_the_motors_250_ms_after_the_last_valid_packet(build, side):
    board = boot(build, side=side)
    delays = emulator.watchdog_trials(board, 25, seed=side)
    assert all(abs(d - WATCHDOG) < WATCHDOG_SLACK for d in delays), [round(1e3 * d, 3) for d in delays]
    assert max(delays) - min(delays) > 0.5e-3  # the trials did land at different millis() phases
    status = board.status()
    assert status.watchdog_tripped and not status.has_command and not status.driving
    # Stopped means braked: both inputs low, enable high.
    t = board.time
    assert board.channels(t - 0.02, t) == (Channel(1.0, 0, 0), Channel(1.0, 0, 0))
    # A new valid packet drives again, within a fraction of a millisecond.
    transfer = board.send(200, -60, 60)
    board.run_for(0.02)
    started = board.changes(WIRING[side].motor_pins, transfer.stop, board.time)[0]
    assert started - transfer.stop < 0.5e-3
    assert board.drive_at(board.time) == (-1, 1)
    assert board.status().driving


# ---------------------------------------------------------------------- the status read
def test_status_read_reports_what_the_firmware_counted(build):
    board = boot(build, side=0)
    address = board.address
    board.send(3, 50, 50)
    board.write(address, b"\xa1\x04")  # too short
    board.send(4, 0, -20)
    board.send(4, 0, -20)  # a retry: not counted at all
    board.write(address, b"")
    board.run_for(0.005)
    raw = board.read(address, packet.STATUS_SIZE)
    assert packet.crc8(raw[:-1]) == raw[-1]
    assert packet.decode_status(raw) == packet.MotorStatus(last_seq=4, driving=True, watchdog_tripped=False,
                                                           has_command=True, accepted=2, rejected=2)
    # Reading past the status: the slave stops transmitting, the bus reads ones.
    longer = board.read(address, 9)
    assert longer[:6] == raw and longer[6:] == b"\xff\xff\xff"
    # The counters saturate (rejected) and wrap (accepted) as the header says.
    for seq in range(5, 5 + 300):
        board.send(seq % 256, 10, 10)
        board.write(address, b"\xa1")
    board.run_for(0.005)
    status = board.status()
    assert (status.accepted, status.rejected) == ((2 + 300) % 256, 255)
    board.run_for(0.3)
    assert board.status() == packet.MotorStatus(last_seq=(5 + 299) % 256, driving=False, watchdog_tripped=True,
                                                has_command=False, accepted=(2 + 300) % 256, rejected=255)


def test_hardware_watchdog_variant_runs_without_resets(build):
    board = boot(build, side=1, hw_watchdog=True)
    wdtcsr = board.peek(0x60)
    assert wdtcsr & 0x08 and (wdtcsr & 0x27) == 0x05  # WDE, prescaler WDP2|WDP0: 0.5 s
    for seq in range(1, 13):  # 1.2 s of commands at 10 Hz
        board.send(seq, 70, 70)
        board.run_for(0.1)
    assert board.resets == 0 and board.drive_at(board.time) == (1, 1)


# ---------------------------------------------------------------------- the runtime end to end
def small_policy(seed=0, gain=0.5, forward=1.0):
    """A numpy policy with random weights in the exporter's layout, biased to drive forward."""
    rng = np.random.default_rng(seed)
    sizes = [ObservationBuilder.from_env_config(ENV).size, 32, 16]
    trunk = [(rng.normal(0, 1 / math.sqrt(a), (b, a)), rng.normal(0, 0.1, b)) for a, b in itertools.pairwise(sizes)]
    head = (gain * rng.normal(0, 1 / math.sqrt(sizes[-1]), (4, sizes[-1])), np.array([forward, 0.0, 0.0, 0.0]))
    limit = ENV.robot.max_wheel_speed
    return Failing(trunk, head, PolicyMetadata(sizes[0], 2, sizes[1:], [-limit] * 2, [limit] * 2, ENV))


class Failing(NumpyPolicy):
    """Raises ``fail_at[n]`` at its n-th call, or calls ``hook[n]()`` first."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.calls = 0
        self.fail_at: dict[int, BaseException] = {}
        self.hook: dict[int, object] = {}

    def __call__(self, obs):
        n, self.calls = self.calls, self.calls + 1
        if n in self.hook:
            self.hook[n]()
        if n in self.fail_at:
            raise self.fail_at[n]
        return super().__call__(obs)


@pytest.fixture(scope="module")
def recording():
    return Recording.load(ROOT / "hardware/data/sim_scans_two_rooms.npz")


@pytest.fixture(scope="module")
def calibration():
    return PwmCalibration.load(ROOT / "hardware/data/pwm_calibration_synthetic.json")


def emulated_loop(recording, calibration, policy=None, faults=None, max_steps=12):
    clock = FakeClock()
    bus = EmulatedMotorBus(MotorConfig(pwm_limit=max(calibration.limits)), clock.now)
    scans = ReplayScanSource(recording, clock.now, faults)
    loop = ControlLoop(policy or small_policy(), calibration, bus.driver(), scans,
                       ReplayPose(recording.poses, lambda: scans.index), recording.goal, recording.mount(),
                       SafetyConfig(), clock, None, max_steps)
    return loop, bus, clock


def commanded(bus):
    """Per side: (board-time STOP, PWM) of every write, in order."""
    result = {"left": [], "right": []}
    for (_, address, data), (side, transfer) in zip(bus.writes, bus.transfers, strict=True):
        assert address == (bus.config.left_address if side == "left" else bus.config.right_address)
        result[side].append((transfer.stop, packet.decode_command(data)[1]))
    return result


def test_runtime_loop_drives_the_emulated_pins(toolchain, recording, calibration):
    loop, bus, clock = emulated_loop(recording, calibration)
    result = loop.run()
    assert result.status == "max_steps" and result.driven_steps == 12 and result.motors_stopped
    bus.advance(clock.now() + 0.01)
    nonzero = 0
    for side, writes in commanded(bus).items():
        board = bus.boards[side]
        options = board.firmware.options
        for (stop, pwm), (following, _) in itertools.pairwise(writes):  # the last is the final stop, checked below
            if following - stop < 0.01:
                continue  # the start-up stop, followed at once by the first command
            measured = measure(board, stop + 2.5e-3)
            assert_channels(measured, expected(options, pwm, pwm), f"{side} at {stop:.3f} s PWM {pwm}")
            nonzero += pwm != 0
        final_stop = writes[-1][0]
        assert board.drive_at(board.time) == (0, 0) and board.stopped_since(final_stop) - final_stop < 0.5e-3
    assert nonzero > 10  # it did drive
    # Every command that changed the outputs was on the pins within one PWM period of its STOP.
    latencies = bus.latencies()
    assert latencies and max(settled for _, _, settled in latencies) < 2.3e-3
    assert not any(board.status().watchdog_tripped for board in bus.boards.values())


@pytest.mark.parametrize("stop", ["ctrl-c", "exception", "stale scan"])
def test_runtime_stops_put_the_emulated_pins_to_zero(toolchain, recording, calibration, stop):
    policy = small_policy()
    faults = None
    if stop == "ctrl-c":
        policy.fail_at[6] = KeyboardInterrupt()
    elif stop == "exception":
        policy.fail_at[6] = RuntimeError("policy crashed")
    else:
        faults = {5: None, 6: None, 7: None}  # no new scan: stale (older than 0.5 s) at step 7
    loop, bus, clock = emulated_loop(recording, calibration, policy, faults)
    if stop == "exception":
        with pytest.raises(RuntimeError, match="policy crashed"):
            loop.run()
    else:
        result = loop.run()
        assert result.status == ("interrupted" if stop == "ctrl-c" else "max_steps")
    bus.advance(clock.now() + 0.05)
    for side, writes in commanded(bus).items():
        board = bus.boards[side]
        stops = [i for i, (_, pwm) in enumerate(writes) if pwm == 0 and i > 0 and writes[i - 1][1] != 0]
        assert stops, f"{side}: no stop after driving"
        t_stop = writes[stops[0]][0]
        assert measure(board, t_stop - 0.03)[0].drive != 0  # it was driving just before
        assert board.stopped_at(t_stop) - t_stop < 0.5e-3  # and stopped at once
        assert measure(board, t_stop + 2.5e-3) == (Channel(1.0, 0, 0), Channel(1.0, 0, 0))
        if stop == "stale scan":  # the loop goes on, and drives again with the next fresh scan
            again = next(t for t, pwm in writes[stops[0]:] if pwm != 0)
            assert board.drive_at(again + 2.5e-3) != (0, 0)
        else:
            assert all(pwm == 0 for _, pwm in writes[stops[0]:])
        assert board.drive_at(board.time) == (0, 0)


def test_pulled_i2c_cable_stops_the_motors_by_the_firmware_watchdog(toolchain, recording, calibration):
    """No stop command can get through: the boards' own watchdogs stop the motors."""
    policy = small_policy()
    loop, bus, clock = emulated_loop(recording, calibration, policy, max_steps=20)
    policy.hook[6] = bus.disconnect
    with pytest.raises(MotorBusError, match="failed after 2 attempt"):
        loop.run()
    bus.advance(clock.now() + 0.4)
    for side, board in bus.boards.items():
        last = max(t.stop for s, t in bus.transfers if s == side)
        assert measure(board, last - 0.03)[0].drive != 0  # driving when the cable went
        assert board.stopped_since(last) - last == pytest.approx(WATCHDOG, abs=WATCHDOG_SLACK)
        assert board.status().watchdog_tripped


def test_dry_run_cli_on_the_emulated_boards(toolchain, tmp_path, capsys):
    path = small_policy(seed=5).save(tmp_path / "policy.npz")
    code = main([f"policy={path}", "dry_run=true", "motor_bus=emulated", f"log_dir={tmp_path / 'logs'}",
                 "max_steps=10", "quiet=true"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "emulated bus" in out and "emulated Nanos" in out and "command STOP to the first motor-pin change" in out
    for side, address in (("left", 0x08), ("right", 0x09)):
        line = next(x for x in out.splitlines() if x.strip().startswith(f"{side} 0x{address:02X}"))
        assert "rejected 0" in line and "never tripped" in line and "drive A +0.000, B +0.000" in line


def test_motor_bus_option_is_checked():
    with pytest.raises(ConfigError, match=r"motor_bus.*serial"):
        RuntimeConfig(policy="p.npz", dry_run=True, motor_bus="serial").validate()
    with pytest.raises(ConfigError, match="dry runs"):
        RuntimeConfig(policy="p.npz", calibration="c.json", goal=[1, 0], motor_bus="emulated").validate()
