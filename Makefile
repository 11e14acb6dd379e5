# Set-up and everyday commands. `make train` installs into .venv and runs the default training
# job; `make test` installs (if needed) and runs the test suite.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
# Pinned so that pip takes the local CPU wheel instead of a multi-GB CUDA build.
TORCH_PIN ?= torch==2.13.0

.PHONY: setup train demo test lint bench-env bench-sac bench-planner hardware-tools firmware bench-firmware \
	robot-dry-run clean

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --upgrade pip

$(VENV)/.installed: $(BIN)/activate setup.cfg pyproject.toml
	$(BIN)/pip install $(TORCH_PIN)
	$(BIN)/pip install -e ".[dev]"
	touch $@

setup: $(VENV)/.installed

train: setup
	$(BIN)/python -m sacnav.train +experiment=action_freq_5hz

demo: setup
	$(BIN)/python -m sacnav.demo

# The AVR toolchain, Arduino core and simavr for the firmware tests: installed with apt when missing
# and run as root; elsewhere a warning, and those tests skip (hardware/README.md).
hardware-tools:
	@bash hardware/scripts/install_hardware_tools.sh

test: setup hardware-tools
	$(BIN)/python -m ruff check .
	$(BIN)/python -m mypy
	$(BIN)/python -m pytest -n 2

lint: setup
	$(BIN)/python -m ruff check .
	$(BIN)/python -m mypy

bench-env: setup
	$(BIN)/python benchmarks/env_throughput.py

bench-sac: setup
	$(BIN)/pip install -e ".[bench]"
	$(BIN)/python benchmarks/sac_throughput.py

bench-planner: setup
	$(BIN)/python benchmarks/planner.py

# The motor firmware for both Nanos (build/avr/), and its figures on the emulated ATmega328P.
firmware: setup hardware-tools
	$(BIN)/python -m sacnav.robot.firmware

bench-firmware: setup hardware-tools
	$(BIN)/python -m sacnav.robot.emulator

# The newest training run's best checkpoint, else the shipped thesis policy, unless
# CHECKPOINT=path/to/best.pt (or a .npz policy) is given.
CHECKPOINT ?= $(or $(lastword $(sort $(wildcard outputs/train/*/*/checkpoints/best.pt))),policies/thesis_5hz_two_rooms.npz)

# MOTOR_BUS=emulated: the firmware on two emulated Nanos instead of the fake bus.
MOTOR_BUS ?= fake

robot-dry-run: setup $(if $(filter emulated,$(MOTOR_BUS)),hardware-tools)
	@test -n "$(CHECKPOINT)" || { echo "no checkpoint: run make train first, or pass CHECKPOINT=path/to/best.pt"; exit 2; }
	$(BIN)/python -m sacnav.export checkpoint=$(CHECKPOINT) format=npz out=outputs/robot/policy.npz
	$(BIN)/python -m sacnav.robot policy=outputs/robot/policy.npz dry_run=true motor_bus=$(MOTOR_BUS)

clean:
	rm -rf $(VENV) outputs multirun .pytest_cache build/avr
