# CableRobots: `make demo` runs the main job, `make test` runs the test suite.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
JOBS   ?= 2

.PHONY: setup fmus test demo lint clean

setup: $(STAMP)

$(STAMP): requirements.lock pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --only-binary=:all: -r requirements.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

fmus: setup
	$(BIN)/cablerobots fmus --out fmus

test: setup
	$(BIN)/python -m pytest -n $(JOBS) tests

demo: setup
	$(BIN)/cablerobots demo --out results

lint: setup
	$(BIN)/ruff check python tests

clean:
	rm -rf results build fmus/*.fmu
