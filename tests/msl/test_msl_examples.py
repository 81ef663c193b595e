"""Examples of the Modelica Standard Library 4.0.0 exported by the builtin backend and simulated
in Model Exchange (fmpy's CVode) and Co-Simulation (the FMU's Rosenbrock), each against an
answer we did not compute with the exporter: the example's documented behaviour (closed form),
or scipy's solve_ivp of the example's equations written out by hand from the MSL components
(Mass: m*a = sum of flange forces, Spring: f = c*(s_rel - s_rel0), ...).

The fast examples run in every CI run; the slow ones (marked ``msl_slow``) with
CABLEROBOTS_MSL_SLOW=1. They skip, saying so, where MSL 4.0.0 is absent (conftest.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cablerobots.errors import UnsupportedConstructError
from cablerobots.fmu import simulate
from tests.support.numeric import assert_close

MODES = [("me", 1e-6), ("cs", 1e-5)]


def _run(fmu, mode: str, stop: float, outputs: list[str], interval: float):
    result = simulate(fmu, mode, stop_time=stop, outputs=outputs, output_interval=interval,
                      relative_tolerance=1e-9)
    return result["time"].to_numpy(), result


def _ode(rhs, x0, t, rtol=1e-11):
    return solve_ivp(rhs, (t[0], t[-1]), x0, t_eval=t, rtol=rtol, atol=1e-12, method="DOP853").y


@pytest.mark.parametrize("mode, rtol", MODES)
def test_sign_convention_a_unit_force_on_a_unit_mass_accelerates_it_at_one(msl_fmu, mode, rtol):
    """Translational.Examples.SignConvention: its documentation says a = 1 m/s2, v = 1 m/s and
    s = 0.5 m after 1 s, in all three systems (pushed at flange_a, pulled at flange_b, pushed
    against a support)."""
    fmu = msl_fmu("Modelica.Mechanics.Translational.Examples.SignConvention")
    names = [f"mass{k}.{q}" for k in (1, 2, 3) for q in ("s", "v")]
    t, result = _run(fmu, mode, 1.0, names, 0.01)
    for k in (1, 2, 3):
        assert_close(result[f"mass{k}.v"].to_numpy(), t, rtol, f"mass{k}.v = t ({mode})")
        assert_close(result[f"mass{k}.s"].to_numpy(), 0.5 * t ** 2, rtol, f"mass{k}.s = t^2/2 ({mode})")


def _oscillator(t: np.ndarray) -> np.ndarray:
    """Translational.Examples.Oscillator by hand: a 1 kg mass whose flange_b (s + L/2) sits on a
    spring c = 1e4 N/m of unstretched length 1 to a wall at 1, pushed by sin(2*pi*15.9155*t) N
    (at resonance, sqrt(c/m) = 100 rad/s); the second one has a damper d = 10 N.s/m in parallel:
    m*s'' = f - c*(s + 0.5) (- d*s')."""
    c, d, w = 1e4, 10.0, 2 * math.pi * 15.9155

    def rhs(time, x):
        force = math.sin(w * time)
        return [x[1], force - c * (x[0] + 0.5), x[3], force - c * (x[2] + 0.5) - d * x[3]]

    return _ode(rhs, [-0.5, 0.0, -0.5, 0.0], t)


@pytest.mark.msl_slow
@pytest.mark.parametrize("mode, rtol", MODES)
def test_oscillator_at_resonance_grows_linearly_and_with_damping_stays_bounded(msl_fmu, mode, rtol):
    fmu = msl_fmu("Modelica.Mechanics.Translational.Examples.Oscillator")
    t, result = _run(fmu, mode, 1.0, ["mass1.s", "mass1.v", "mass2.s", "mass2.v"], 0.002)
    x = _oscillator(t)
    # the undamped amplitude grows as t/(2*m*w) (resonance): 5 mm after 1 s; compare at its scale
    for k, name in enumerate(["mass1.s", "mass1.v", "mass2.s", "mass2.v"]):
        scale = np.max(np.abs(x[k] - (-0.5 if name.endswith(".s") else 0.0)))
        error = np.max(np.abs(result[name].to_numpy() - x[k]))
        assert error <= 20 * rtol * scale, f"{name} ({mode}): {error:.3g} against an amplitude of {scale:.3g}"


def _first(t: np.ndarray) -> np.ndarray:
    """Rotational.Examples.First by hand: a motor inertia 0.1 driven by 10*sin(2*pi*5*t) N.m
    through an ideal gear of ratio 10 (phi1 = 10*phi2: inertia seen at the gear's output
    2 + 0.1*100 = 12), a bearing damper d = 10 on the output, a spring c = 1e4 to the load
    inertia 2: 12*phi2'' = 10*tau - c*(phi2 - phi3) - d*phi2', 2*phi3'' = c*(phi2 - phi3)."""
    c, d, ratio = 1e4, 10.0, 10.0

    def rhs(time, x):
        phi2, w2, phi3, w3 = x
        tau = 10 * math.sin(2 * math.pi * 5 * time)
        return [w2, (ratio * tau - c * (phi2 - phi3) - d * w2) / 12.0, w3, c * (phi2 - phi3) / 2.0]

    return _ode(rhs, [0.0, 0.0, 0.0, 0.0], t)


@pytest.mark.parametrize("mode, rtol", MODES)
def test_first_drive_train_follows_its_hand_written_equations(msl_fmu, mode, rtol):
    fmu = msl_fmu("Modelica.Mechanics.Rotational.Examples.First")
    names = ["inertia2.phi", "inertia2.w", "inertia3.phi", "inertia3.w", "inertia1.phi"]
    t, result = _run(fmu, mode, 1.0, names, 0.002)
    x = _first(t)
    for k, name in enumerate(names[:4]):
        scale = np.max(np.abs(x[k]))
        error = np.max(np.abs(result[name].to_numpy() - x[k]))
        assert error <= 20 * rtol * scale, f"{name} ({mode}): {error:.3g} against {scale:.3g}"
    assert_close(result["inertia1.phi"].to_numpy(), 10 * result["inertia2.phi"].to_numpy(), 1e-9,
                 "the gear: phi1 = 10 phi2")


def _chua(t: np.ndarray) -> np.ndarray:
    """Electrical.Analog.Examples.ChuaCircuit by hand (node n1: L.p, G.p, C2.p; node n2: G.n,
    C1.p, Nr.p; L in series with Ro to ground): L*iL' = v2 - Ro*iL, C2*v2' = -iL - G*(v2 - v1),
    C1*v1' = G*(v2 - v1) - g(v1), Chua's resistor g piecewise linear (Ga inside |v| < Ve, Gb
    outside)."""
    L, Ro, G, C1, C2, Ga, Gb, Ve = 18.0, 12.5e-3, 0.565, 10.0, 100.0, -0.757576, -0.409091, 1.0

    def g(v):
        if v < -Ve:
            return Gb * (v + Ve) - Ga * Ve
        if v > Ve:
            return Gb * (v - Ve) + Ga * Ve
        return Ga * v

    def rhs(time, x):
        i_l, v1, v2 = x
        return [(v2 - Ro * i_l) / L, (G * (v2 - v1) - g(v1)) / C1, (-i_l - G * (v2 - v1)) / C2]

    return _ode(rhs, [0.0, 4.0, 0.0], t, rtol=1e-12)


@pytest.mark.msl_slow
@pytest.mark.parametrize("mode, rtol", MODES)
def test_chua_circuit_follows_its_hand_written_equations(msl_fmu, mode, rtol):
    """Chaotic: compared over the first 200 time units (a few oscillations through both
    outer regions), where two accurate solutions still agree."""
    fmu = msl_fmu("Modelica.Electrical.Analog.Examples.ChuaCircuit")
    names = ["L.i", "C1.v", "C2.v"]
    t, result = _run(fmu, mode, 200.0, names, 0.5)
    x = _chua(t)
    for k, name in enumerate(names):
        scale = np.max(np.abs(x[k]))
        error = np.max(np.abs(result[name].to_numpy() - x[k]))
        assert error <= 100 * rtol * scale, f"{name} ({mode}): {error:.3g} against {scale:.3g}"


@pytest.mark.msl_slow
@pytest.mark.parametrize("mode, rtol", MODES)
def test_two_masses_approach_the_temperature_of_their_energy_balance(msl_fmu, mode, rtol):
    """Thermal.HeatTransfer.Examples.TwoMasses: two 15 J/K capacities at 100 and 0 degC joined
    by 10 W/K; its T_final_K (fixed = false) is computed at initialisation. Closed form:
    T_final = 323.15 K and T1 - T_final = 50 K exp(-2 G t / C)."""
    fmu = msl_fmu("Modelica.Thermal.HeatTransfer.Examples.TwoMasses")
    t, result = _run(fmu, mode, 1.0, ["mass1.T", "mass2.T", "T_final_K"], 0.01)
    assert_close(result["T_final_K"].to_numpy(), np.full_like(t, 323.15), 1e-12, f"T_final_K ({mode})")
    gap = 50 * np.exp(-2 * 10 / 15 * t)
    assert_close(result["mass1.T"].to_numpy() - 323.15, gap, rtol, f"mass1.T - T_final ({mode})")
    assert_close(323.15 - result["mass2.T"].to_numpy(), gap, rtol, f"T_final - mass2.T ({mode})")


def _step_response(numerator, denominator, t: np.ndarray) -> np.ndarray:
    """The Filter example's input (Step: 0.1, then 1.1 from t = 0.1) through a filter that starts
    in steady state: 0.1 + the unit step response delayed by 0.1 s (scipy.signal)."""
    from scipy import signal

    response = np.zeros_like(t)
    after = t >= 0.1
    _, y = signal.step((numerator, denominator), T=np.concatenate([[0.0], t[after] - 0.1]))
    response[after] = y[1:]
    return 0.1 + response


@pytest.mark.msl_slow
@pytest.mark.xfail(raises=UnsupportedConstructError, strict=True,
                   reason="refused: a while loop with a time-varying condition (Continuous.mo:4019): the "
                   "coefficient functions run on fixed = false parameters, symbols of the initialisation")
@pytest.mark.parametrize("mode, rtol", MODES)
def test_filter_low_passes_match_their_analog_prototypes(msl_fmu, mode, rtol):
    """Blocks.Examples.Filter: third-order low passes at f_cut = 2 Hz, normalised to -3 dB at
    f_cut (its filter coefficients are fixed = false parameters computed at initialisation).
    Butterworth and Bessel against scipy.signal.butter / bessel(norm="mag"); critical damping is
    n equal real poles at w_cut / sqrt(2^(1/n) - 1), which puts -3 dB at w_cut."""
    from scipy import signal

    fmu = msl_fmu("Modelica.Blocks.Examples.Filter")
    names = ["Butterworth.y", "Bessel.y", "CriticalDamping.y"]
    t, result = _run(fmu, mode, 0.9, names, 0.002)
    w = 2 * math.pi * 2.0
    w0 = w / math.sqrt(2 ** (1 / 3) - 1)
    prototypes = {"Butterworth.y": signal.butter(3, w, analog=True),
                  "Bessel.y": signal.bessel(3, w, analog=True, norm="mag"),
                  "CriticalDamping.y": ([1.0], np.poly([-w0] * 3) / w0 ** 3)}
    for name, (b, a) in prototypes.items():
        expected = _step_response(b, a, t)
        error = np.max(np.abs(result[name].to_numpy() - expected))
        assert error <= 100 * rtol, f"{name} ({mode}): {error:.3g} off the analog prototype's step response"


def _ptp_speed(t: np.ndarray) -> np.ndarray:
    """KinematicPTP (startTime 0.5, deltaq pi/2, qd_max 1, qdd_max 1) integrated: 1 s of
    acceleration at 1 rad/s2 (0.5 rad), pi/2 - 1 rad at 1 rad/s, 1 s of deceleration."""
    cruise = math.pi / 2 - 1.0
    tau = t - 0.5
    return np.clip(np.minimum(tau, 2.0 + cruise - tau), 0.0, 1.0)


@pytest.mark.msl_slow
@pytest.mark.parametrize("mode", ["me", "cs"])
def test_pid_controller_starts_in_steady_state_and_tracks_until_its_limit(msl_fmu, mode):
    """Blocks.Examples.PID_Controller, as its documentation describes it: the drive starts in
    steady state (no transient: the controller holds the 10 N.m load torque at rest until
    0.5 s; ConstantTorque drives its flange positive, tau = -flange.tau, so PI.y = -10), the
    reference speed is the kinematic point-to-point profile, the motor inertia follows it well
    until the end of the constant-speed phase, and in the deceleration the controller output
    sits at its limit yMax = 12 N.m."""
    fmu = msl_fmu("Modelica.Blocks.Examples.PID_Controller")
    t, result = _run(fmu, mode, 4.0, ["integrator.y", "inertia1.w", "PI.y"], 0.005)
    reference = _ptp_speed(t)
    assert_close(result["integrator.y"].to_numpy(), reference, 1e-6, f"reference speed ({mode})")
    rest = t < 0.5
    assert np.max(np.abs(result["inertia1.w"].to_numpy()[rest])) < 1e-6, "no transient before 0.5 s"
    assert np.max(np.abs(result["PI.y"].to_numpy()[rest] + 10.0)) < 1e-6, "PI.y holds the load torque"
    tracking = (t > 0.5) & (t < 2.0)
    error = np.max(np.abs(result["inertia1.w"].to_numpy()[tracking] - reference[tracking]))
    assert error < 0.05, f"speed error {error:.3g} rad/s until the end of the constant-speed phase ({mode})"
    decelerating = (t > 2.2) & (t < 2.9)
    assert np.max(np.abs(result["PI.y"].to_numpy()[decelerating])) == pytest.approx(12.0, abs=1e-6), \
        f"the controller output reaches its limit yMax while decelerating ({mode})"
    assert np.max(np.abs(result["PI.y"].to_numpy())) <= 12.0 + 1e-6, f"|PI.y| <= yMax ({mode})"
