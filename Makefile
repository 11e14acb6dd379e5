# Set-up and everyday commands. `make demo` installs into .venv and runs the default job;
# `make test` installs (if needed) and runs the test suite.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
# Pinned so that pip takes the local CPU wheel instead of a multi-GB CUDA build.
TORCH_PIN ?= torch==2.13.0

.PHONY: setup demo test lint bench-env clean

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --upgrade pip

$(VENV)/.installed: $(BIN)/activate setup.cfg pyproject.toml
	$(BIN)/pip install $(TORCH_PIN)
	$(BIN)/pip install -e ".[dev]"
	touch $@

setup: $(VENV)/.installed

demo: setup
	$(BIN)/python -m sacnav.demo

test: setup
	$(BIN)/python -m ruff check .
	$(BIN)/python -m pytest -n 2

lint: setup
	$(BIN)/python -m ruff check .

bench-env: setup
	$(BIN)/python benchmarks/env_throughput.py

clean:
	rm -rf $(VENV) outputs multirun .pytest_cache
