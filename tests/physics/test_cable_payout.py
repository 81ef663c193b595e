"""A winch changes the cable length: stiffness, mass and rest lengths follow (eqs. 7-11).

PayOut (a load hanging on a cable whose length is the input ``deltaCable``), in ME and CS. The
inputs start after a short hold (the load is released from the unstretched cable) and are
smooth, with accelerations well below g, so the cable stays taut.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablerobots.fmu import input_signal
from tests.support.physics import area, hanging_chain_drops

N = 5
MODES = ["me", "cs"]
# Non-default values, so the test also checks that they reach the elements. dAxial = 100 N·s/m
# damps the release from the unstretched cable within the hold.
PAYOUT = dict(L=1.2, mLoad=1.5, mSpec=0.015, E=125e9, diam=0.005, rho=1200.0, dAxial=100.0)
HOLD = 0.3


def _start():
    p = PAYOUT
    return {"L": p["L"], "mLoad": p["mLoad"], "mSpec": p["mSpec"], "cable.E": p["E"],
            "cable.diam": p["diam"], "cable.rho": p["rho"], "dAxial": p["dAxial"]}


def _pay_out_and_in():
    """Hold, then pay out 0.15·sin(πs)·sin(πs/2) over s = t - hold in [0, 2]: out to +0.11 m,
    back through 0 and in to -0.11 m, smoothly, at most 0.47 m/s and 1.9 m/s²."""
    s = np.linspace(0, 2, 201)
    return np.r_[0.0, HOLD + s], np.r_[0.0, 0.15 * np.sin(np.pi * s) * np.sin(np.pi * s / 2)]


USE_DENSITY = [pytest.param(False, id="mSpec"), pytest.param(True, id="rho")]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("use_density", USE_DENSITY)
def test_stiffness_times_length_and_mass_per_length_stay_constant_as_the_length_changes(
        cable_fmus, use_density, mode):
    """At every output point, with l = L + deltaCable:

    - l is the commanded length; the nElm+1 rest lengths add up to it, each l/(nElm+1);
    - k·l = E·A (eq. 7); each spring has k/(nElm+1) (eq. 8), so the chain has k/(nElm+1)²;
    - m/l = mSpec (eq. 11), or rho·A with ``useDensity`` (eq. 9); each element mass is m/nElm
      (eq. 10) and they add up to m;
    - the load follows the winch, hanging deltaCable lower and further by the cable's static
      stretch at its current length: within 0.2 mm once the hold is over (measured 0.16 mm in
      ME and CS: the load's acceleration, up to 1.8 m/s², and the axial damping), where the
      stretch itself reaches 0.29 mm, so a cable that did not stretch, or stretched twice as
      much, fails."""

    p = PAYOUT
    modifiers = {"nElm": N}
    if use_density:
        modifiers["cable.useDensity"] = True
    fmu = cable_fmus.fmu("PayOut", **modifiers)
    springs = [f"cable.cable.elm[{i}].spring" for i in range(1, N + 1)] + [
        "cable.cable.springDamperParallel"]
    masses = [f"cable.cable.elm[{i}].mass.m" for i in range(1, N + 1)]
    outputs = (["l", "k", "m", "cable.kElm", "zLoad"] + [f"{s}.lRest" for s in springs]
               + [f"{s}.c" for s in springs] + masses)
    t_in, delta_in = _pay_out_and_in()
    df = cable_fmus.simulate(fmu, mode, stop_time=float(t_in[-1]), start_values=_start(),
                             outputs=outputs, inputs=input_signal(t_in, {"deltaCable": delta_in}),
                             output_interval=0.005, relative_tolerance=1e-9)
    t = df["time"].to_numpy()
    delta = np.interp(t, t_in, delta_in)
    EA = p["E"] * area(p["diam"])
    mass_per_length = p["rho"] * area(p["diam"]) if use_density else p["mSpec"]

    length = df["l"].to_numpy()
    np.testing.assert_allclose(length, p["L"] + delta, rtol=1e-12, atol=1e-12)
    rest = df[[f"{s}.lRest" for s in springs]].to_numpy()
    np.testing.assert_allclose(rest.sum(axis=1), length, rtol=1e-12)
    np.testing.assert_allclose(rest, np.broadcast_to(length[:, None] / (N + 1), rest.shape),
                               rtol=1e-12)

    k = df["k"].to_numpy()
    np.testing.assert_allclose(k * length, EA, rtol=1e-12)
    stiffness = df[[f"{s}.c" for s in springs]].to_numpy()
    np.testing.assert_allclose(stiffness, np.broadcast_to(k[:, None] / (N + 1), stiffness.shape),
                               rtol=1e-12)
    np.testing.assert_allclose(df["cable.kElm"], k / (N + 1), rtol=1e-12)
    series = 1 / np.sum(1 / stiffness, axis=1)
    np.testing.assert_allclose(series, k / (N + 1) ** 2, rtol=1e-12)

    m = df["m"].to_numpy()
    np.testing.assert_allclose(m / length, mass_per_length, rtol=1e-12)
    element = df[masses].to_numpy()
    np.testing.assert_allclose(element, np.broadcast_to(m[:, None] / N, element.shape), rtol=1e-12)
    np.testing.assert_allclose(element.sum(axis=1), m, rtol=1e-12)

    static = np.array([hanging_chain_drops(N, EA / cable_l / (N + 1), mass_per_length * cable_l / N, p["mLoad"])[-1]
                       for cable_l in length])
    moving = t >= HOLD
    assert np.max(static) > 0.25e-3
    assert np.max(np.abs(df["zLoad"].to_numpy() + delta + static)[moving]) < 0.2e-3


V_PAY = 0.5  # m/s
RAMP = 0.3  # s, smooth acceleration to V_PAY after the hold
STEADY_STOP = 1.2


def _steady_pay_out():
    """Hold for 0.4 s, accelerate smoothly (velocity V·(1 - cos(π·s/RAMP))/2) over RAMP, then
    pay out at the constant speed V. Returns time, deltaCable and its rate (the winch speed)."""
    t = np.linspace(0, STEADY_STOP, 241)
    s = np.clip(t - 0.4, 0, None)
    delta = np.where(s < RAMP, V_PAY / 2 * (s - RAMP / np.pi * np.sin(np.pi * s / RAMP)),
                     V_PAY / 2 * RAMP + V_PAY * (s - RAMP))
    rate = np.where(s < RAMP, V_PAY / 2 * (1 - np.cos(np.pi * s / RAMP)), V_PAY)
    return t, delta, rate


@pytest.mark.parametrize("mode", MODES)
def test_steady_pay_out_keeps_the_static_stretch(cable_fmus, mode):
    """Paying out at a constant speed, the load moves at a constant velocity: the forces on it
    balance as at rest, so (the cable's mass growth aside, which the model neglects) the cable's
    stretch is the static one at its current length, Σ T_j/k_elm(l). The axial damping is
    material damping: it acts on the rate of the stretch, which is zero in steady pay-out."""

    p = PAYOUT
    fmu = cable_fmus.fmu("PayOut", nElm=N)
    t_in, delta_in, rate_in = _steady_pay_out()
    df = cable_fmus.simulate(fmu, mode, stop_time=STEADY_STOP, start_values=_start(),
                             outputs=["zLoad", "l"],
                             inputs=input_signal(t_in, {"deltaCable": delta_in, "deltaCableRate": rate_in}),
                             output_interval=0.005, relative_tolerance=1e-9)
    t = df["time"].to_numpy()
    steady = t >= 1.0  # 0.3 s of constant speed: the ramp's transient has decayed
    stretch = -(df["zLoad"].to_numpy() + np.interp(t, t_in, delta_in))[steady]
    EA = p["E"] * area(p["diam"])
    expected = np.array([hanging_chain_drops(N, EA / length / (N + 1), p["mSpec"] * length / N,
                                             p["mLoad"])[-1]
                         for length in df["l"].to_numpy()[steady]])
    np.testing.assert_allclose(stretch, expected, rtol=0.03)
