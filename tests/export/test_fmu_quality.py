"""The FMUs the builtin exporter writes: valid FMI 2.0, the right variable kinds, units and
descriptions from the source, initialisation after parameters are set, directional
derivatives, and asserts."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model

from cablerobots.errors import SimulationError
from tests.support.fmi_validation import validate_fmu
from tests.support.numeric import assert_close

REPRESENTATIVE = [("Interface", None), ("RCLadder", "RCLadder.Ladder"), ("ScalarFunctions", "ScalarFunctions.Test"),
                  ("InputsOutputs", None), ("ParameterDependentOutputs", None)]


@pytest.fixture(scope="module")
def interface(models):
    fmu = models.fmu("Interface")
    md = read_model_description(str(fmu), validate=True)
    return fmu, md, {v.name: v for v in md.modelVariables}


@pytest.mark.parametrize("stem, model", REPRESENTATIVE, ids=[s for s, _ in REPRESENTATIVE])
def test_fmu_passes_fmpy_validation(models, stem, model):
    fmu = models.fmu(stem, model)
    assert validate_fmu(str(fmu)) == []
    read_model_description(str(fmu), validate=True)


def test_causality_variability_and_initial(interface):
    _, _, v = interface
    kinds = {name: (v[name].causality, v[name].variability, v[name].initial) for name in v}
    assert kinds["L"][:2] == ("parameter", "fixed") and kinds["k"][:2] == ("parameter", "fixed")
    assert kinds["L2"] == ("calculatedParameter", "fixed", "calculated")
    assert kinds["u"][:2] == ("input", "continuous")
    assert kinds["y"] == ("output", "continuous", "calculated")
    assert kinds["v"] == ("local", "continuous", "exact")  # literal start
    assert kinds["x"] == ("local", "continuous", "calculated")  # start from a parameter
    assert kinds["w"] == ("local", "continuous", "calculated")  # initial equation
    assert float(v["L"].start) == 2.0 and float(v["v"].start) == 0.2 and float(v["u"].start) == 0.0
    for state in ("x", "v", "w"):
        assert v[f"der({state})"].derivative is v[state]


def test_model_structure(interface):
    _, md, _ = interface
    structure = md
    assert [u.variable.name for u in structure.outputs] == ["y"]
    assert [u.variable.name for u in structure.derivatives] == ["der(x)", "der(v)", "der(w)"]
    initial = {u.variable.name for u in structure.initialUnknowns}
    assert {"x", "w", "der(x)", "der(v)", "der(w)", "y", "L2"} <= initial
    assert "v" not in initial  # exact start: not an initial unknown


def test_units_descriptions_and_default_experiment(interface):
    _, md, v = interface
    assert md.description == "interface test model"
    assert (v["x"].unit, v["x"].description) == ("m", "position")
    assert (v["L"].unit, v["L"].description) == ("m", "length")
    assert (v["L2"].unit, v["u"].unit, v["y"].unit) == ("m2", "m/s2", "m2")
    assert v["der(x)"].unit == "m/s"
    assert {u.name for u in md.unitDefinitions} >= {"m", "m/s", "m2", "1/s"}
    experiment = md.defaultExperiment
    assert (float(experiment.startTime), float(experiment.stopTime)) == (0.0, 3.0)
    assert float(experiment.tolerance) == 1e-7 and float(experiment.stepSize) == 0.01


@pytest.mark.parametrize("mode", ["me", "cs"])
def test_parameter_dependent_starts_follow_parameters_set_before_initialisation(models, mode):
    result = models.simulate("Interface", None, mode, stop_time=0.5,
                             start_values={"L": 3.0, "x0": 0.5}, outputs=["x", "w", "L2", "y"])
    first = result.iloc[0]
    assert first["x"] == pytest.approx(0.5, rel=1e-12)  # start = x0
    assert first["w"] == pytest.approx(9.0, rel=1e-12)  # initial equation w = L2 = L*L
    assert np.allclose(result["L2"], 9.0, rtol=1e-12)
    assert first["y"] == pytest.approx(1.5, rel=1e-12)


def test_calculated_parameter_follows_in_a_parameter_expression_start(models):
    result = models.simulate("StartParameterExpression", None, "me", stop_time=1.0, start_values={"a": 1.0},
                             outputs=["x", "b"])
    assert np.allclose(result["b"], 4.0, rtol=1e-12)
    assert_close(result["x"], 4 * np.exp(-result["time"]), 1e-6, "x with a = 1")


@pytest.mark.parametrize("mode", ["me", "cs"])
def test_literal_state_start_can_be_set(models, mode):
    result = models.simulate("StartLiteral", None, mode, stop_time=1.0, start_values={"x": 5.0}, outputs=["x"])
    assert_close(result["x"], 5 * np.exp(-1.5 * result["time"]), 1e-6 if mode == "me" else 1e-5, "x from 5")


def test_directional_derivatives_match_finite_differences(interface):
    fmu, md, v = interface
    unzipped = extract(str(fmu))
    model = FMU2Model(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.modelExchange.modelIdentifier,
                      instanceName="dirder")
    model.instantiate()
    try:
        model.setupExperiment(startTime=0.0)
        model.enterInitializationMode()
        model.exitInitializationMode()
        model.enterContinuousTimeMode()
        vr = {name: v[name].valueReference for name in v}
        x0 = np.array([0.3, -0.2, 1.7])
        u0 = 0.4
        unknowns = [vr[n] for n in ("der(x)", "der(v)", "der(w)", "y")]
        knowns = [vr[n] for n in ("x", "v", "w", "u")]

        def evaluate(x, u):
            model.setContinuousStates((ctypes.c_double * len(x))(*x), len(x))
            model.setReal([vr["u"]], [u])
            return np.array(model.getReal(unknowns))

        evaluate(x0, u0)
        for j in range(4):
            seed = np.zeros(4)
            seed[j] = 1.0
            analytic = np.array(model.getDirectionalDerivative(unknowns, knowns, list(seed)))
            h = 1e-6
            dx = seed[:3] * h
            du = seed[3] * h
            fd = (evaluate(x0 + dx, u0 + du) - evaluate(x0 - dx, u0 - du)) / (2 * h)
            evaluate(x0, u0)
            assert np.allclose(analytic, fd, rtol=1e-6, atol=1e-8), (j, analytic, fd)
    finally:
        model.terminate()
        model.freeInstance()


@pytest.mark.parametrize("mode", ["me", "cs"])
def test_violated_parameter_assert_fails_initialisation_with_its_message(models, mode):
    with pytest.raises(SimulationError, match=r"length L must be positive \(Interface.mo:17\)"):
        models.simulate("Interface", None, mode, stop_time=0.1, start_values={"L": -1.0}, outputs=["x"])
