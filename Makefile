# CableRobots: `make demo` runs the main job, `make test` runs the test suite.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
JOBS   ?= 2
# The one backend switch (CLI default, tests, CI): builtin or openmodelica (needs omc on PATH).
BACKEND ?= builtin
export CABLEROBOTS_BACKEND := $(BACKEND)
# Oldest Python the pinned set installs on (requires-python in pyproject.toml says the same).
MIN_PYTHON := 3.11
# Non-empty (a one-line message) when a new venv would be made with a Python older than that.
PYTHON_TOO_OLD = $(shell test -x $(BIN)/python || $(PYTHON) -c 'import sys; \
	print("" if sys.version_info >= ($(subst .,$(comma),$(MIN_PYTHON)),) else \
	"CableRobots needs Python >= $(MIN_PYTHON); $(PYTHON) is %d.%d (try make setup PYTHON=python$(MIN_PYTHON))" % sys.version_info[:2])')
comma := ,

.PHONY: setup fmus test test-fast demo regress lint clean

setup: $(STAMP)

$(STAMP): requirements.lock pyproject.toml
	$(if $(PYTHON_TOO_OLD),$(error $(PYTHON_TOO_OLD)))
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --only-binary=:all: -r requirements.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

fmus: setup
	$(BIN)/cablerobots fmus --out fmus

test: setup
	$(BIN)/python -m pytest -n $(JOBS) tests

# The layers where the Python version matters, for CI's second Python (.ci/run).
FAST_TESTS := tests/package tests/fmu tests/export/test_constructs.py
test-fast: setup
	$(BIN)/python -m pytest -n $(JOBS) $(FAST_TESTS)

regress: setup
	$(BIN)/cablerobots regress --out results/regress

demo: setup
	$(BIN)/cablerobots demo --out results

lint: setup
	$(BIN)/ruff check python tests
	$(BIN)/mypy

clean:
	rm -rf results build fmus/*.fmu
