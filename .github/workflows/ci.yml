# CableRobots CI for a hosted runner (GitHub Actions).
#
# THESE JOBS HAVE NEVER RUN. The project's own machines have no GitHub runner, no Docker image
# registry and no OpenModelica; the CI that runs for every change is .ci/run (make test on Python
# 3.11 and 3.13 with the builtin backend). This file is linted by tests/package/test_workflows.py
# (actionlint), nothing more: treat the first run on a hosted runner as its real test.
#
# - builtin: make test and make regress with the builtin backend, on the oldest and newest
#   supported Python; MSL 4.0.0 cloned beside the checkout for tests/msl (its fast examples).
# - openmodelica: in OpenModelica's official container image, exports every example with omc,
#   runs the suite with BACKEND=openmodelica, cablerobots regress --backend openmodelica against
#   the stored references, and the cross-backend comparison (the same cases exported by omc and by
#   the builtin backend, compared in the same tubes); uploads the reports as artifacts.
name: ci

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  builtin:
    name: builtin backend, Python ${{ matrix.python }}
    runs-on: ubuntu-24.04
    timeout-minutes: 90
    strategy:
      fail-fast: false
      matrix:
        python: ["3.11", "3.13"]
    steps:
      - uses: actions/checkout@v5
      - uses: actions/setup-python@v6
        with:
          python-version: ${{ matrix.python }}
      - name: Compiler
        run: sudo apt-get update -qq && sudo apt-get install -y -qq gcc make libtbb12
      - name: Modelica Standard Library 4.0.0 for tests/msl (where ../shared/msl/4.0.0 is on our machines)
        run: git clone --quiet --depth 1 --branch v4.0.0 https://github.com/modelica/ModelicaStandardLibrary.git ../shared/msl/4.0.0
      - name: Test suite
        run: make test BACKEND=builtin PYTHON=python
      - name: Regression against the references
        run: make regress BACKEND=builtin
      - name: Upload the regression report
        if: always()
        uses: actions/upload-artifact@v6
        with:
          name: regress-builtin-python${{ matrix.python }}
          path: results/regress
          if-no-files-found: warn

  openmodelica:
    name: OpenModelica ${{ matrix.openmodelica }}
    runs-on: ubuntu-24.04
    timeout-minutes: 120
    strategy:
      fail-fast: false
      matrix:
        # The OpenModelica releases the openmodelica backend targets (README, "Backends").
        openmodelica: ["v1.24.0", "v1.22.1"]
    container:
      image: openmodelica/openmodelica:${{ matrix.openmodelica }}-minimal
    env:
      CABLEROBOTS_BACKEND: openmodelica
    steps:
      - name: Tools the minimal image lacks
        run: |
          apt-get update -qq
          apt-get install -y -qq --no-install-recommends git gcc make curl ca-certificates
      - uses: actions/checkout@v5
      - name: Python 3.11 (the image's own Python may be older than the package supports)
        uses: actions/setup-python@v6
        with:
          python-version: "3.11"
      - name: omc is there
        run: omc --version
      - name: Set up
        run: make setup PYTHON=python
      - name: Export every example with omc
        run: make fmus BACKEND=openmodelica
      - name: Test suite with the openmodelica backend
        run: make test BACKEND=openmodelica
      - name: Regression of the omc-built FMUs against the references
        run: .venv/bin/cablerobots regress --backend openmodelica --out results/regress-openmodelica
      - name: Cross-backend comparison (omc against builtin, same tubes)
        if: always()
        run: >-
          .venv/bin/cablerobots regress --backend openmodelica --against-backend builtin
          --case 'Examples.*' --case Sag --out results/cross-backend
      - name: Upload the reports
        if: always()
        uses: actions/upload-artifact@v6
        with:
          name: regress-openmodelica-${{ matrix.openmodelica }}
          path: |
            results/regress-openmodelica
            results/cross-backend
          if-no-files-found: warn
