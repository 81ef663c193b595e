"""Events through the builtin exporter, against exact answers, in Model Exchange (fmpy's CVode
with the FMU's event indicators and time events) and Co-Simulation (the FMU's Rosenbrock
integrator locating the events itself).

Each model records the instants of its events in discrete variables (bounce, switching and
slack times), so ME and CS are compared on the same event times, and both with the analytic
ones. The models are in ``tests/models`` (exported once per session, see ``conftest.py``).
"""

from __future__ import annotations

import importlib.util
import math
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

from cablerobots.export import export_fmu
from cablerobots.fmu import input_signal, simulate
from tests.support.fmi_validation import validate_fmu
from tests.support.numeric import assert_close
from tests.support.paths import EXTERNAL_DIR

EVENT_TIME_TOL = 1e-6  # s: analytic vs ME, analytic vs CS
ME_CS_EVENT_TOL = 1e-6  # s: ME vs CS (each within its tolerance of the exact time)
MODES = ("me", "cs")


def _last_before(times: np.ndarray, instants: np.ndarray, values: np.ndarray, before: float) -> np.ndarray:
    """values[k] of the last instant k <= t for every t (``before`` where there is none)."""
    k = np.searchsorted(instants, times, side="right") - 1
    return np.where(k >= 0, values[np.clip(k, 0, None)], before)


def _away_from(times: np.ndarray, instants: np.ndarray, margin: float) -> np.ndarray:
    """Rows not within ``margin`` of an event instant (where a recorded value may be either
    side of it)."""
    if not len(instants):
        return np.ones(len(times), dtype=bool)
    return np.min(np.abs(times[:, None] - instants[None, :]), axis=1) > margin


def _event_instants(result, name: str) -> np.ndarray:
    """The distinct values a recorded event-time variable took (its events, in order)."""
    values = np.asarray(result[name], dtype=float)
    return np.unique(values[values >= 0])


# -- bouncing ball ------------------------------------------------------------------------------
E, G, H0 = 0.8, 9.81, 1.0


def _bounces(stop: float) -> tuple[np.ndarray, np.ndarray]:
    """Bounce instants and the impact speed before each (restitution e, drop from H0)."""
    t = math.sqrt(2 * H0 / G)
    speed = math.sqrt(2 * G * H0)
    times, speeds = [], []
    while t < stop:
        times.append(t)
        speeds.append(speed)
        speed *= E
        t += 2 * speed / G
    return np.array(times), np.array(speeds)


def _ball_height(t: np.ndarray, times: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    k = np.searchsorted(times, t, side="right") - 1
    free = k < 0
    since = np.where(free, t, t - times[np.clip(k, 0, None)])
    up = E * speeds[np.clip(k, 0, None)]
    return np.where(free, H0 - 0.5 * G * t**2, up * since - 0.5 * G * since**2)


@pytest.mark.parametrize("mode", MODES)
def test_bouncing_ball_bounce_times_and_heights_are_analytic(models, mode):
    stop = 3.0
    r = models.simulate("BouncingBall", None, mode, stop_time=stop, output_interval=0.005,
                        outputs=["h", "v", "bounces", "tBounce", "hApex", "vImpact"])
    times, speeds = _bounces(stop)
    assert len(times) == 6
    t = r["time"].to_numpy()
    found = _event_instants(r, "tBounce")[1:]  # tBounce starts at 0
    assert len(found) == len(times), f"{mode}: bounces at {found}, expected {times}"
    assert np.max(np.abs(found - times)) < EVENT_TIME_TOL
    away = _away_from(t, times, 1e-6)
    assert np.array_equal(r["bounces"].to_numpy()[away], _last_before(t, times, np.arange(1, 7), 0)[away])
    impact = _last_before(t, times, -speeds, 0.0)
    assert_close(r["vImpact"].to_numpy()[away], impact[away], 1e-6, f"{mode} impact velocity")
    # apex k after bounce k: height e^(2k) H0
    apex_times = times + E * speeds / G
    apex = _last_before(t, apex_times, H0 * E ** (2 * np.arange(1, 7)), H0)
    assert_close(r["hApex"].to_numpy()[_away_from(t, apex_times, 1e-6)],
                 apex[_away_from(t, apex_times, 1e-6)], 1e-6, f"{mode} apex heights")
    assert_close(r["h"].to_numpy(), _ball_height(t, times, speeds), 1e-6, f"{mode} height")


def test_bouncing_ball_me_and_cs_give_the_same_event_times(models):
    me, cs = (models.simulate("BouncingBall", None, mode, stop_time=3.0, output_interval=0.005,
                              outputs=["tBounce", "hApex"]) for mode in MODES)
    a, b = _event_instants(me, "tBounce"), _event_instants(cs, "tBounce")
    assert len(a) == len(b) and np.max(np.abs(a - b)) < ME_CS_EVENT_TOL


def test_event_model_declares_its_event_indicators(models):
    with zipfile.ZipFile(models.fmu("BouncingBall")) as archive:
        text = archive.read("modelDescription.xml").decode()
    assert 'numberOfEventIndicators="2"' in text  # h <= 0, v <= 0
    assert 'name="bounces"' in text and 'variability="discrete"' in text


# -- thermostat ---------------------------------------------------------------------------------
def _thermostat_switches(stop: float, low=0.4, high=0.6, t_step=3.0) -> np.ndarray:
    """Switching instants of the hysteresis thermostat on tau*T' = TMax*on - T (tau = 1),
    T(0) = 0, heater on, TMax = 1 before t_step and 2 after: piecewise exponentials."""
    t, temp, on, out = 0.0, 0.0, True, []
    while t < stop:
        full = 2.0 if t >= t_step else 1.0
        target, bound = (full, high) if on else (0.0, low)
        # T(s) = target + (temp - target) e^-(s - t) reaches bound at
        t_hit = t + math.log((temp - target) / (bound - target))
        if t < t_step < t_hit:  # the setpoint changes first (a time event)
            temp = target + (temp - target) * math.exp(-(t_step - t))
            t = t_step
            continue
        t, temp, on = t_hit, bound, not on
        out.append(t)
    return np.array([x for x in out if x < stop])


@pytest.mark.parametrize("mode", MODES)
def test_thermostat_switching_times_are_analytic(models, mode):
    r = models.simulate("Thermostat", None, mode, stop_time=5.0, output_interval=0.01,
                        outputs=["T", "on", "switches", "tSwitch"])
    expected = _thermostat_switches(5.0)
    found = _event_instants(r, "tSwitch")[1:]
    assert len(found) == len(expected), f"{mode}: switchings at {found}, expected {expected}"
    assert np.max(np.abs(found - expected)) < EVENT_TIME_TOL
    t = r["time"].to_numpy()
    away = _away_from(t, expected, 1e-6)
    assert np.array_equal(r["switches"].to_numpy()[away],
                          _last_before(t, expected, np.arange(1, len(expected) + 1), 0)[away])
    on = _last_before(t, expected, np.arange(1, len(expected) + 1) % 2 == 0, 1)
    assert np.array_equal(r["on"].to_numpy()[away], on[away].astype(float))
    assert np.all((r["T"] > 0.4 - 1e-6) | (t < 0.6)) and np.all(r["T"] < 0.6 + 1e-6)


def test_thermostat_me_and_cs_give_the_same_switching_times(models):
    me, cs = (models.simulate("Thermostat", None, mode, stop_time=5.0, outputs=["tSwitch"]) for mode in MODES)
    a, b = _event_instants(me, "tSwitch"), _event_instants(cs, "tSwitch")
    assert len(a) == len(b) and np.max(np.abs(a - b)) < ME_CS_EVENT_TOL


# -- 1 kHz sample and hold ----------------------------------------------------------------------
@pytest.mark.parametrize("mode", MODES)
def test_sample_and_hold_matches_the_exact_discrete_time_solution(models, mode):
    a, b, gain, ts, stop = 1.0, 2.0, 3.0, 1e-3, 1.0
    r = models.simulate("SampleHold", None, mode, stop_time=stop, output_interval=0.0125,
                        outputs=["x", "u", "samples"])
    t = r["time"].to_numpy()
    # x(t) between samples n and n+1: e^{a s} x_n + (e^{a s} - 1)/a b u_n, u_n = -K x_n
    n = np.floor(t / ts + 1e-9).astype(int)
    s = t - n * ts
    x_n = (math.exp(a * ts) + (math.exp(a * ts) - 1) / a * b * -gain) ** n
    x = np.exp(a * s) * x_n + (np.exp(a * s) - 1) / a * b * (-gain * x_n)
    assert_close(r["x"].to_numpy(), x, 1e-6, f"{mode} plant state")
    off_sample = s > 1e-7  # u jumps at the samples: compare it between them
    assert_close(r["u"].to_numpy()[off_sample], -gain * x_n[off_sample], 1e-6, f"{mode} held input")
    assert np.array_equal(r["samples"].to_numpy()[off_sample], n[off_sample] + 1)


# -- a cable going slack: max(0, .) with events against the smooth form -------------------------
M, C, L0, A = 1.0, 100.0, 1.0, 0.2


def _slack_phases(stop: float) -> tuple[np.ndarray, np.ndarray]:
    """Instants the cable goes slack and taut again: taut arcs of the harmonic oscillation around
    the static stretch m g/c with amplitude A, free flight in between."""
    omega = math.sqrt(C / M)
    static = M * G / C
    t_slack = math.acos(-static / A) / omega  # x - l0 = static + A cos(omega t) = 0
    speed = A * omega * math.sin(omega * t_slack)
    flight = 2 * speed / G
    slack, taut = [], []
    t = t_slack
    while t < stop:
        slack.append(t)
        taut.append(t + flight)
        t += flight + 2 * t_slack
    return np.array(slack), np.array([x for x in taut if x < stop])


@pytest.mark.parametrize("mode", MODES)
def test_cable_going_slack_with_max_events_is_analytic_and_matches_the_smooth_form(models, mode):
    stop = 2.0
    r = models.simulate("SlackCable", None, mode, stop_time=stop, output_interval=0.002,
                        outputs=["x", "xs", "T", "Ts", "slack", "tSlack", "tTaut"])
    slack, taut = _slack_phases(stop)
    found_slack, found_taut = _event_instants(r, "tSlack"), _event_instants(r, "tTaut")
    assert len(found_slack) == len(slack) and len(found_taut) == len(taut), (found_slack, found_taut)
    assert np.max(np.abs(found_slack - slack)) < EVENT_TIME_TOL
    assert np.max(np.abs(found_taut - taut)) < EVENT_TIME_TOL
    t = r["time"].to_numpy()
    edges = np.sort(np.concatenate([slack, taut]))
    away = _away_from(t, edges, 1e-6)
    in_flight = _last_before(t, edges, (np.arange(len(edges)) % 2 == 0).astype(float), 0.0)
    assert np.array_equal(r["slack"].to_numpy()[away], in_flight[away])
    assert np.all(r["T"].to_numpy()[away & (in_flight == 1)] == 0.0)  # exactly no force when slack
    # the smooth form (force width 1e-4 N) follows the event form closely
    assert_close(r["xs"].to_numpy(), r["x"].to_numpy(), 1e-4, f"{mode} smooth vs event form")


# -- event operators ----------------------------------------------------------------------------
@pytest.mark.parametrize("mode", MODES)
def test_time_events_edge_change_initial_and_pre(models, mode):
    r = models.simulate("EventOperators", None, mode, stop_time=1.0, output_interval=0.01,
                        outputs=["x", "y", "late", "edges", "changes", "tInit", "tLate", "tHigh", "xAtHigh"])
    t = r["time"].to_numpy()
    assert_close(r["x"].to_numpy(), np.maximum(0.0, t - 0.5), 1e-9, f"{mode} x after the time event")
    end = r.iloc[-1]
    assert end["tInit"] == 0.0 and end["edges"] == 1 and end["changes"] == 1
    assert end["tLate"] == pytest.approx(0.75, abs=1e-12)  # a time event: exact
    assert end["tHigh"] == pytest.approx(0.6, abs=EVENT_TIME_TOL)  # y = 2 max(0, t - 0.5) = 0.2
    assert end["xAtHigh"] == pytest.approx(0.1, abs=1e-6)
    late = r["late"].to_numpy()[_away_from(t, np.array([0.75]), 1e-9)]
    assert np.array_equal(late, (t[_away_from(t, np.array([0.75]), 1e-9)] >= 0.75).astype(float))


# -- events of inputs ---------------------------------------------------------------------------
@pytest.mark.parametrize("mode", MODES)
def test_relations_and_when_clauses_on_an_input(models, mode):
    # u: 0 -> 1 -> 0 -> 1 (piecewise linear), above 0.5 on (0.5, 1.5) and after 2.5
    signal = input_signal(np.array([0.0, 1.0, 2.0, 3.0]), {"u": np.array([0.0, 1.0, 0.0, 1.0])})
    r = models.simulate("InputEvents", None, mode, stop_time=3.0, inputs=signal, output_interval=0.05,
                        outputs=["x", "y", "n", "tUp"])
    t = r["time"].to_numpy()
    on = np.clip(t - 0.5, 0, 1.0) + np.clip(t - 2.5, 0, None)
    assert_close(r["x"].to_numpy(), on, 1e-6, f"{mode} time switched on")
    end = r.iloc[-1]
    assert end["n"] == 2 and end["tUp"] == pytest.approx(2.5, abs=EVENT_TIME_TOL)


def test_event_fmus_pass_fmpy_validation(models):
    for stem in ("BouncingBall", "Thermostat", "SampleHold", "InputEvents"):
        assert validate_fmu(str(models.fmu(stem))) == [], stem


# -- third-party event models: their discrete signals -------------------------------------------
EXTERNAL = EXTERNAL_DIR


def _discrete_cases() -> list[Path]:
    """Corpus folders (tests/external, layout in its README) whose case.py lists DISCRETE
    signals: piecewise constant, they jump at the events, so they are compared away from them
    (the continuous OUTPUTS are compared by the corpus test)."""
    return sorted(p for p in EXTERNAL.glob("*/case.py") if "DISCRETE" in p.read_text())


def _load_case(path: Path):
    spec = importlib.util.spec_from_file_location(f"event_case_{path.parent.name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("case_file", _discrete_cases(), ids=lambda p: p.parent.name)
def test_external_event_model_discrete_signals_match_their_reference(case_file, tmp_path):
    case = _load_case(case_file)
    name = case_file.parent.name
    source = tmp_path / "src" / f"{name}.mo"
    source.parent.mkdir()
    shutil.copy2(case_file.parent / f"{name}.mo", source)
    fmu = export_fmu(source, case.MODEL, tmp_path / "out", backend="builtin")
    interval = getattr(case, "INTERVAL", case.STOP_TIME / 200)
    for mode, rtol in (("me", 1e-9), ("cs", 1e-8)):
        r = simulate(fmu, mode, stop_time=case.STOP_TIME, outputs=case.OUTPUTS + case.DISCRETE,
                     output_interval=interval, relative_tolerance=rtol)
        t = r["time"].to_numpy()
        expected = {**case.reference(t), **case.discrete_reference(t)}
        # rows at an event (ME records both sides of it) and just around it
        at_event = np.zeros(len(t), dtype=bool)
        for signal in case.DISCRETE:
            jumps = np.flatnonzero(np.diff(expected[signal]) != 0)
            at_event |= ~_away_from(t, np.concatenate([t[jumps], t[jumps + 1]]), 1e-9)
        at_event |= np.concatenate([[False], np.diff(t) == 0]) | np.concatenate([np.diff(t) == 0, [False]])
        for signal in case.OUTPUTS + case.DISCRETE:
            rows = ~at_event if signal in case.DISCRETE else np.ones(len(t), dtype=bool)
            assert_close(r[signal].to_numpy()[rows], expected[signal][rows], 1e-4, f"{name} {mode} {signal}")
