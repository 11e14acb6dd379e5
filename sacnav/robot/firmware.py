"""Build the motor firmware (``hardware/arduino/motor_node``) for the Arduino Nano without the IDE.

The recipe is the Arduino IDE's for board "Arduino Nano", processor "ATmega328P" (Debian's
``arduino-core-avr``, its ``platform.txt``): the core compiled into an archive, the Wire library
and the sketch as objects, ``avr-gcc -Os -flto``, linked with ``--gc-sections``, then
``avr-objcopy`` to Intel HEX (the file avrdude flashes) and ``avr-size`` for flash and RAM.

Builds land in ``build/avr/`` (git-ignored) under a key of every input (sources, flags, compiler
version), so repeated builds, across test workers too, reuse them.

    python -m sacnav.robot.firmware            # both sides: ELF, HEX, flash and RAM use
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SKETCH_DIR = REPO / "hardware" / "arduino" / "motor_node"
DEFAULT_BUILD_ROOT = REPO / "build" / "avr"
ARDUINO_AVR = Path(os.environ.get("SACNAV_ARDUINO_AVR", "/usr/share/arduino/hardware/arduino/avr"))
AVR_PACKAGES = ("gcc-avr", "avr-libc", "arduino-core-avr")
AVR_TOOLS = ("avr-gcc", "avr-g++", "avr-gcc-ar", "avr-objcopy", "avr-size")

MCU = "atmega328p"
F_CPU = 16_000_000  # Hz, the Nano's crystal
FLASH_MAX = 30720  # bytes: 32 KiB less the 2 KiB Optiboot bootloader (boards.txt upload.maximum_size)
RAM_MAX = 2048  # bytes of SRAM
# The IDE's defines for the Nano (ARDUINO=10819: IDE 1.8.19) and its compiler flags.
COMMON = ["-mmcu=" + MCU, f"-DF_CPU={F_CPU}L", "-DARDUINO=10819", "-DARDUINO_AVR_NANO", "-DARDUINO_ARCH_AVR",
          "-Os", "-g", "-flto", "-ffunction-sections", "-fdata-sections"]
C_FLAGS = ["-std=gnu11", "-fno-fat-lto-objects"]
CPP_FLAGS = ["-std=gnu++11", "-fpermissive", "-fno-exceptions", "-fno-threadsafe-statics", "-Wno-error=narrowing"]
LINK_FLAGS = ["-mmcu=" + MCU, "-Os", "-g", "-flto", "-fuse-linker-plugin", "-Wl,--gc-sections"]


class ToolchainMissing(FileNotFoundError):
    """The AVR compiler or the Arduino core is not installed."""


class BuildError(RuntimeError):
    """A compiler step failed; the message holds its command and output."""


def missing_tools() -> list[str]:
    """What is missing to build the sketch: tool names and the Arduino core's path."""
    missing = [tool for tool in AVR_TOOLS if shutil.which(tool) is None]
    if not (ARDUINO_AVR / "cores" / "arduino" / "Arduino.h").is_file():
        missing.append(str(ARDUINO_AVR))
    return missing


def require_toolchain() -> None:
    missing = missing_tools()
    if missing:
        raise ToolchainMissing(f"cannot build the firmware, missing {', '.join(missing)}; on Debian, as root: "
                               f"apt-get install {' '.join(AVR_PACKAGES)} (or make hardware-tools)")


@dataclass(frozen=True)
class SketchOptions:
    """The sketch's compile-time options; ``None`` keeps the default written in the sketch.

    ``side`` 0 is the left board, 1 the right; the rest are ``MOTOR_*`` defines at the top of
    ``motor_node.ino`` (address 7-bit, PWM limit in counts).
    """

    side: int = 0
    address: int | None = None
    channels: int | None = None
    invert_a: bool | None = None
    invert_b: bool | None = None
    pwm_limit: int | None = None
    brake: bool | None = None
    i2c_pullups: bool | None = None
    hw_watchdog: bool | None = None

    def validate(self) -> SketchOptions:
        if self.side not in (0, 1) or isinstance(self.side, bool):
            raise ValueError(f"side must be 0 (left) or 1 (right), got {self.side!r}")
        if self.address is not None and not (isinstance(self.address, int) and 0x08 <= self.address <= 0x77):
            raise ValueError(f"address must be a 7-bit I2C address in 0x08..0x77, got {self.address!r}")
        if self.channels not in (None, 1, 2):
            raise ValueError(f"channels must be 1 or 2, got {self.channels!r}")
        if self.pwm_limit is not None and not (isinstance(self.pwm_limit, int) and 0 <= self.pwm_limit <= 255):
            raise ValueError(f"pwm_limit must be an integer in 0..255 counts, got {self.pwm_limit!r}")
        for name in ("invert_a", "invert_b", "brake", "i2c_pullups", "hw_watchdog"):
            if getattr(self, name) not in (None, True, False):
                raise ValueError(f"{name} must be true, false or None (the sketch's default), got "
                                 f"{getattr(self, name)!r}")
        return self

    def defines(self) -> list[str]:
        """The ``-D`` flags (only for options that are set)."""
        self.validate()
        names = {"address": "MOTOR_NODE_ADDRESS", "channels": "MOTOR_CHANNELS", "invert_a": "MOTOR_INVERT_A",
                 "invert_b": "MOTOR_INVERT_B", "pwm_limit": "MOTOR_PWM_LIMIT", "brake": "MOTOR_BRAKE",
                 "i2c_pullups": "MOTOR_I2C_PULLUPS", "hw_watchdog": "MOTOR_HW_WATCHDOG"}
        flags = [f"-DMOTOR_NODE_SIDE={self.side}"]
        for key, define in names.items():
            value = getattr(self, key)
            if value is not None:
                flags.append(f"-D{define}={int(value)}")
        return flags

    def label(self) -> str:
        parts = ["left" if self.side == 0 else "right"]
        parts += [f"{k}={int(v) if isinstance(v, bool) else v}" for k, v in asdict(self).items()
                  if k != "side" and v is not None]
        return " ".join(parts)


@dataclass(frozen=True)
class Firmware:
    """A built sketch: ELF (symbols, for size and debugging) and HEX (what is flashed), sizes in bytes."""

    options: SketchOptions
    elf: Path
    hex: Path
    text: int
    data: int
    bss: int

    @property
    def flash(self) -> int:
        """Program memory used (.text + .data), as the IDE reports it."""
        return self.text + self.data

    @property
    def ram(self) -> int:
        """Static RAM used (.data + .bss), as the IDE reports it; the stack comes on top."""
        return self.data + self.bss


def _run(cmd: Sequence[str | Path], cwd: Path | None = None) -> str:
    result = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, cwd=cwd)
    if result.returncode != 0:
        raise BuildError(" ".join(map(str, cmd)) + "\n" + result.stdout + result.stderr)
    return result.stdout


def _includes() -> list[str]:
    return [f"-I{ARDUINO_AVR / 'cores/arduino'}", f"-I{ARDUINO_AVR / 'variants/eightanaloginputs'}",
            f"-I{ARDUINO_AVR / 'libraries/Wire/src'}"]


# Core files Debian's avr-gcc 5.4 cannot compile. The IDE archives them with the rest, but the linker
# takes from an archive only what is referenced, and the sketch references none of them.
CORE_SKIPPED = {"WString.cpp": "uses DECIMAL_DIG, which avr-gcc 5.4's <float.h> does not define for C++"}


def _core_sources() -> list[Path]:
    core = ARDUINO_AVR / "cores" / "arduino"
    return sorted(p for p in core.iterdir() if p.suffix in (".c", ".cpp", ".S") and p.name not in CORE_SKIPPED)


def _wire_sources() -> list[Path]:
    wire = ARDUINO_AVR / "libraries" / "Wire" / "src"
    return [wire / "Wire.cpp", wire / "utility" / "twi.c"]


def _digest(*parts: object, files: Sequence[Path] = ()) -> str:
    h = hashlib.sha256()
    for part in parts:
        h.update(repr(part).encode())
    for path in files:
        h.update(str(path).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def _compile(src: Path, obj: Path, extra: Sequence[str] = ()) -> None:
    if src.suffix == ".c":
        cmd = ["avr-gcc", *COMMON, *C_FLAGS]
    elif src.suffix == ".S":
        cmd = ["avr-gcc", *COMMON, "-x", "assembler-with-cpp"]
    else:
        cmd = ["avr-g++", *COMMON, *CPP_FLAGS]
        if src.suffix == ".ino":
            cmd += ["-x", "c++"]
    _run([*cmd, *_includes(), *extra, "-c", src, "-o", obj])


class _Lock:
    """An exclusive lock file, so that parallel test workers build each thing once."""

    def __init__(self, path: Path):
        self.path = path

    def __enter__(self) -> _Lock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = self.path.open("w")
        fcntl.flock(self._file, fcntl.LOCK_EX)
        return self

    def __exit__(self, *exc: object) -> None:
        fcntl.flock(self._file, fcntl.LOCK_UN)
        self._file.close()


def _cached(root: Path, name: str, key: str, make) -> Path:
    """``root/name-key``: made by ``make(tmpdir)`` in a temporary folder, then renamed into place."""
    target = root / f"{name}-{key}"
    if (target / ".complete").exists():
        return target
    with _Lock(root / f".{name}.lock"):
        if (target / ".complete").exists():
            return target
        tmp = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=root))
        try:
            make(tmp)
            (tmp / ".complete").write_text("")
            if target.exists():
                shutil.rmtree(target)
            tmp.rename(target)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return target


def _compiler_version() -> str:
    return _run(["avr-gcc", "--version"]).splitlines()[0]


def build_core(build_root: Path | None = None) -> Path:
    """The Arduino core as ``core.a`` and Wire as objects, for the Nano; returns their folder."""
    require_toolchain()
    root = Path(build_root or DEFAULT_BUILD_ROOT)
    sources = _core_sources() + _wire_sources()
    key = _digest(_compiler_version(), COMMON, C_FLAGS, CPP_FLAGS, files=sources)

    def make(out: Path) -> None:
        objects = []
        for src in _core_sources():
            obj = out / (src.name + ".o")
            _compile(src, obj, ["-w"])
            objects.append(obj)
        _run(["avr-gcc-ar", "rcs", out / "core.a", *objects])
        for obj in objects:
            obj.unlink()
        for src in _wire_sources():
            _compile(src, out / (src.name + ".o"), ["-w"])

    return _cached(root, "core", key, make)


def build_sketch(options: SketchOptions | None = None, build_root: Path | None = None,
                 sketch_dir: Path = SKETCH_DIR) -> Firmware:
    """Compile and link ``motor_node.ino`` with ``options`` (default: the left board as written).

    The sketch is compiled with ``-Wall -Wextra -Werror``; the core and Wire as the IDE does.
    Raises :class:`ToolchainMissing` without the tools, :class:`BuildError` when a step fails.
    """
    options = (options or SketchOptions()).validate()
    root = Path(build_root or DEFAULT_BUILD_ROOT)
    core = build_core(root)
    sources = sorted(p for p in Path(sketch_dir).iterdir() if p.suffix in (".ino", ".h", ".c", ".cpp"))
    key = _digest(core.name, options.defines(), LINK_FLAGS, files=sources)
    ino = Path(sketch_dir) / "motor_node.ino"

    def make(out: Path) -> None:
        obj = out / "motor_node.ino.o"
        _compile(ino, obj, ["-Wall", "-Wextra", "-Werror", *options.defines(), f"-I{sketch_dir}"])
        wire = sorted(core.glob("*.o"))
        elf = out / "motor_node.elf"
        _run(["avr-gcc", *LINK_FLAGS, "-o", elf, obj, *wire, core / "core.a", f"-L{out}", "-lm"])
        _run(["avr-objcopy", "-O", "ihex", "-R", ".eeprom", elf, out / "motor_node.hex"])
        text, data, bss = (int(v) for v in _run(["avr-size", elf]).splitlines()[1].split()[:3])
        (out / "size.json").write_text(json.dumps({"text": text, "data": data, "bss": bss}) + "\n")

    side = "left" if options.side == 0 else "right"
    out = _cached(root, f"motor_node-{side}", key, make)
    size = json.loads((out / "size.json").read_text())
    return Firmware(options, out / "motor_node.elf", out / "motor_node.hex", size["text"], size["data"], size["bss"])


def read_hex(path: str | Path) -> dict[int, int]:
    """The bytes of an Intel HEX file, by address (data and extended-address records only)."""
    memory: dict[int, int] = {}
    base = 0
    for n, line in enumerate(Path(path).read_text().split(), 1):
        if not line.startswith(":"):
            raise ValueError(f"{path} line {n}: not an Intel HEX record: {line[:20]!r}")
        record = bytes.fromhex(line[1:])
        if sum(record) % 256 != 0:
            raise ValueError(f"{path} line {n}: checksum error")
        count, address, kind = record[0], int.from_bytes(record[1:3], "big"), record[3]
        payload = record[4:4 + count]
        if kind == 0:
            for i, byte in enumerate(payload):
                memory[base + address + i] = byte
        elif kind == 2:
            base = int.from_bytes(payload, "big") << 4
        elif kind == 4:
            base = int.from_bytes(payload, "big") << 16
        elif kind == 1:
            break
    return memory


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if args:
        print("usage: python -m sacnav.robot.firmware   (builds both sides into build/avr/)", file=sys.stderr)
        return 2
    try:
        builds = [build_sketch(SketchOptions(side=side)) for side in (0, 1)]
    except ToolchainMissing as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"{_compiler_version()}, Arduino core {ARDUINO_AVR}, board Arduino Nano (ATmega328P, {F_CPU // 10**6} MHz)")
    for fw in builds:
        side = "left (MOTOR_NODE_SIDE 0)" if fw.options.side == 0 else "right (MOTOR_NODE_SIDE 1)"
        print(f"{side}: flash {fw.flash} of {FLASH_MAX} bytes ({100 * fw.flash / FLASH_MAX:.1f} %), RAM {fw.ram} of "
              f"{RAM_MAX} bytes ({100 * fw.ram / RAM_MAX:.1f} %); {fw.hex.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
