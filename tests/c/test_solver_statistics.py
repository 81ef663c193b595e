"""The Co-Simulation solver's counters through the FMU (cablerobots_solver_statistics, the
CABLEROBOTS_SOLVER_STATS file) and its optional Jacobian reuse (cablerobots_solver_reuse)."""

from __future__ import annotations

import ctypes
import json

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from cablerobots.errors import InputError
from cablerobots.fmu import simulate


def _run(fmu, jac_reuse: int | None, stop: float = 2.0, dt: float = 0.01, method: int | None = None):
    """doStep loop on a fresh instance; returns the final states' outputs and the counters."""
    md = read_model_description(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="stats")
    dll = slave.dll
    dll.cablerobots_solver_statistics.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
    dll.cablerobots_solver_reuse.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double]
    slave.instantiate()
    if method is not None:
        dll.cablerobots_solver_method.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_double]
        assert dll.cablerobots_solver_method(slave.component, method, jac_reuse or 0, 0.0) == 0
        assert dll.cablerobots_solver_method(slave.component, 7, 0, 0.0) == -1  # no such method
    elif jac_reuse is not None:
        assert dll.cablerobots_solver_reuse(slave.component, jac_reuse, 0.0) == 0
    slave.setupExperiment(tolerance=1e-8, startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    vrs = [v.valueReference for v in md.modelVariables if v.name in ("x", "y[1]", "y[2]")]
    for k in range(int(round(stop / dt))):
        slave.doStep(k * dt, dt)
    values = np.array(slave.getReal(vrs))
    counters = (ctypes.c_long * 7)()
    assert dll.cablerobots_solver_statistics(slave.component, counters) == 7
    slave.terminate()
    slave.freeInstance()
    return values, list(counters)


def test_counters_of_the_plain_method(models):
    _, (steps, accepted, rejected, rhs, jacobians, lus, fallbacks) = _run(models.fmu("StiffLinear"), None)
    assert steps == accepted + rejected and accepted >= 200  # at least one step per doStep
    assert jacobians == accepted and lus == steps  # fresh J and LU every step: reuse is off
    assert rhs >= 6 * accepted and fallbacks == 0


def test_jacobian_reuse_through_the_fmu(models):
    # a linear model: its Jacobian is constant, so a kept one is exact and is kept for up to
    # 50 steps, across doStep calls; the answer is the plain method's to the tolerance
    fmu = models.fmu("StiffLinear")
    plain, plain_counts = _run(fmu, 0)
    kept, counts = _run(fmu, 50)
    np.testing.assert_allclose(kept, plain, rtol=1e-6)
    exact = np.cos(2.0) + 2.0 * np.exp(-1e4 * 2.0)
    assert abs(kept[0] - exact) < 1e-6
    assert counts[4] <= counts[1] / 40 + 1 < plain_counts[4]  # Jacobians
    assert counts[5] < plain_counts[5]  # factorisations


def test_statistics_file(models, tmp_path, monkeypatch):
    stats = tmp_path / "stats.jsonl"
    monkeypatch.setenv("CABLEROBOTS_SOLVER_STATS", str(stats))
    simulate(models.fmu("StiffLinear"), "cs", stop_time=1.0, output_interval=0.1, relative_tolerance=1e-8)
    line = json.loads(stats.read_text().strip().splitlines()[-1])
    assert line["time"] == 1.0 and line["steps"] == line["accepted"] + line["rejected"]
    assert line["jacobians"] == line["accepted"] and line["jac_reuse"] == 0


def test_w_method_through_the_fmu(models):
    # ROS34PW2 (method 1), chosen at run time: 4 stages instead of 6, and with reuse one
    # Jacobian for up to 50 steps; the same answer as RODAS4 to the tolerance
    fmu = models.fmu("StiffLinear")
    plain, plain_counts = _run(fmu, None)
    w, w_counts = _run(fmu, 0, method=1)
    kept, counts = _run(fmu, 50, method=1)
    np.testing.assert_allclose(w, plain, rtol=1e-6)
    np.testing.assert_allclose(kept, plain, rtol=1e-6)
    assert w_counts[4] == w_counts[1] and w_counts[5] == w_counts[0]  # fresh J and LU every step
    assert w_counts[3] < 6 * w_counts[0]  # fewer than RODAS4's 6 evaluations per step
    assert counts[4] <= counts[1] / 40 + 1 and counts[5] < w_counts[5]


def test_simulate_chooses_the_cs_method(models, tmp_path, monkeypatch):
    # simulate(cs_solver=...): the method and reuse reach the FMU's solver (its counters say
    # method 1, reuse 20), and both methods land on the closed form x = cos t + 2 exp(-1e4 t)
    fmu = models.fmu("StiffLinear")
    stats = tmp_path / "stats.jsonl"
    monkeypatch.setenv("CABLEROBOTS_SOLVER_STATS", str(stats))
    finals = {}
    for name in ("rodas4", "ros34pw2"):
        result = simulate(fmu, "cs", stop_time=1.0, output_interval=0.1, relative_tolerance=1e-8, cs_solver=name)
        finals[name] = result["x"].iloc[-1]
    first, second = (json.loads(line) for line in stats.read_text().strip().splitlines()[-2:])
    assert (first["method"], first["jac_reuse"]) == (0, 0) and (second["method"], second["jac_reuse"]) == (1, 20)
    for value in finals.values():
        assert abs(value - (np.cos(1.0) + 2.0 * np.exp(-1e4))) < 1e-6


def test_simulate_refuses_an_unknown_cs_method(models):
    with pytest.raises(InputError, match="cs_solver 'rk4'"):
        simulate(models.fmu("StiffLinear"), "cs", stop_time=0.1, cs_solver="rk4")
    with pytest.raises(InputError, match="needs mode cs"):
        simulate(models.fmu("StiffLinear"), "me", stop_time=0.1, cs_solver="rodas4")
