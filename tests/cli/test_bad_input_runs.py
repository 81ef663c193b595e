"""Runs that go wrong: a solver failure (the time reached and the FMU's message), parameters
the model's ``assert``s refuse, missing tools (gcc, omc), and Ctrl-C during a build and
during a simulation, which leaves no partial FMU, CSV, JSON or PNG behind."""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cablerobots.errors import SimulationError
from cablerobots.fmu import simulate
from cablerobots.studies import cablar
from tests.support.cli import (
    INTERRUPTED,
    TOOL_MISSING,
    assert_one_line_error,
    cli,
    cli_process,
    export_source,
    leftovers,
)
from tests.support.library_fmus import fmu_dir

BLOW_UP = """
model BlowUp "x reaches infinity at t = 1/x0 = 0.5 s"
  Real x(start = 2, fixed = true);
equation
  der(x) = x^2;
end BlowUp;
"""


@pytest.fixture(scope="module")
def blow_up_fmu(tmp_path_factory) -> Path:
    return export_source(tmp_path_factory.mktemp("blowup"), "BlowUp", BLOW_UP)


@pytest.mark.parametrize("mode", ["me", "cs"])
def test_solver_failure_reports_the_time_reached(blow_up_fmu, mode):
    with pytest.raises(SimulationError) as err:
        simulate(blow_up_fmu, mode, stop_time=1.0, output_interval=0.01, outputs=["x"])
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"BlowUp.fmu ({mode}) failed at t = "), text
    reached = float(text.split("failed at t = ")[1].split(" s")[0])
    assert 0.3 < reached <= 0.5, text  # the solution leaves every bound just before t = 0.5 s


@pytest.mark.parametrize("name, value, words", [
    ("cable.E", -1.0, ["Young's modulus E must be positive"]),
    ("cable.diam", 0.0, ["the diameter diam must be positive"]),
    ("mSpec", -0.01, ["mSpec and rho must not be negative"]),
    ("L", 0.0, ["the cable length l0", "ExtensibleCable.mo:"]),
])
def test_parameters_refused_by_the_models_asserts(cable_fmus, name, value, words):
    """Through FMU start values: the Modelica assert of ExtensibleCable is the one line."""

    fmu = cable_fmus.fmu("CableDrop")
    for mode in ("me", "cs"):
        with pytest.raises(SimulationError) as err:
            simulate(fmu, mode, stop_time=0.1, start_values={name: value})
        text = str(err.value)
        assert "\n" not in text and all(w in text for w in words), text


def test_gcc_missing(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("CC", "no-such-gcc")
    (tmp_path / "Tiny.mo").write_text("model Tiny\n  Real x(start = 1, fixed = true);\nequation\n"
                                      "  der(x) = -x;\nend Tiny;\n")
    code, err = cli(capsys, "export", "--library", tmp_path / "Tiny.mo", "--model", "Tiny", "--out",
                    tmp_path / "out", "--backend", "builtin")
    assert_one_line_error(code, err, TOOL_MISSING, "C compiler 'no-such-gcc' not found on PATH", "install gcc")
    assert leftovers(tmp_path / "out") == []


@pytest.mark.skipif(shutil.which("omc") is not None, reason="omc is installed here")
def test_openmodelica_backend_without_omc(tmp_path, capsys):
    (tmp_path / "Tiny.mo").write_text("model Tiny\n  Real x = 1;\nend Tiny;\n")
    code, err = cli(capsys, "export", "--library", tmp_path / "Tiny.mo", "--model", "Tiny", "--out",
                    tmp_path / "out", "--backend", "openmodelica")
    assert_one_line_error(code, err, TOOL_MISSING, "backend openmodelica needs omc", "--backend builtin")


def _with_python_sigint() -> None:
    """In the child before exec: SIGINT at its default, so that Python installs its Ctrl-C handler
    as it does under a terminal (a background job of a script, as CI may run the suite, starts
    with SIGINT ignored, which the child would inherit and keep)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt_when(process: subprocess.Popen, marker: str, timeout: float = 600) -> list[str]:
    """Send Ctrl-C (SIGINT) once ``marker`` appears on the process's stderr; its stderr lines."""
    lines: list[str] = []
    deadline = time.monotonic() + timeout
    for line in process.stderr:
        lines.append(line.rstrip("\n"))
        if marker in line:
            time.sleep(0.2)
            process.send_signal(signal.SIGINT)
            break
        assert time.monotonic() < deadline, lines
    rest = process.communicate(timeout=timeout)[1]
    return lines + rest.splitlines()


def test_ctrl_c_during_a_build_leaves_no_fmu_and_the_next_export_builds_it(tmp_path):
    (tmp_path / "src").mkdir()
    source = tmp_path / "src" / "Chain.mo"
    source.write_text("model Chain\n  Real x[40](each start = 1, each fixed = true);\nequation\n"
                      "  der(x) = -x;\nend Chain;\n")
    out = tmp_path / "out"
    command = [sys.executable, "-m", "cablerobots.cli", "export", "--library", str(source), "--model", "Chain",
               "--out", str(out), "--backend", "builtin", "-v"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=_with_python_sigint)
    err = _interrupt_when(process, "translate (CasADi)")
    assert process.returncode == INTERRUPTED, err
    assert err[-1].startswith("interrupted") and not any("Traceback" in line for line in err), err
    assert leftovers(out) == []
    again = cli_process("export", "--library", source, "--model", "Chain", "--out", out, "--backend", "builtin")
    assert again.returncode == 0, again.stderr
    assert leftovers(out) == ["Chain.fmu"]


def test_ctrl_c_during_a_simulation_leaves_no_results(tmp_path):
    """``cablerobots cablar --mode me`` interrupted while CVode integrates (the signal lands in
    the solver's Python right-hand side): exit 130, no results.csv, summary.json or PNG."""

    cablar.cablar_fmu(fmu_dir=fmu_dir())  # built (or found) here, so the CLI below only simulates
    trajectory = tmp_path / "move.csv"
    trajectory.write_text("x,y,z\n0,0,1.36\n0,0.3,1.6\n")
    out = tmp_path / "out"
    command = [sys.executable, "-m", "cablerobots.cli", "cablar", "--trajectory", str(trajectory), "--mode", "me",
               "--out", str(out), "--fmus", str(fmu_dir())]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=_with_python_sigint)
    err = _interrupt_when(process, "CABLAR me")
    assert process.returncode == INTERRUPTED, err
    assert err[-1].startswith("interrupted") and not any("Traceback" in line for line in err), err
    assert leftovers(out) == []

