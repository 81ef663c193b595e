"""Dynamics of the extensible cable: axial natural frequency, slack free fall, energy
conservation, and Model Exchange against Co-Simulation.

Expectations are computed here in numpy/scipy (``tests/support/physics.py``) from the parameters the
tests set as start values; the FMUs run in ME (fmpy's CVode) and CS (the FMU's Rosenbrock).
"""

from __future__ import annotations

import numpy as np
import pytest

from cablerobots.stiffness import StiffnessRule
from tests.support.physics import (
    G,
    area,
    axial_chain_frequencies,
    chain_energy,
    element_masses,
    element_stiffness,
    oscillation_frequency,
    positions,
    spring_tensions,
    vector_names,
    velocities,
)

MODES = ["me", "cs"]
N = 5

# ---------------------------------------------------------------------------------------------
# 4. First axial natural frequency
# ---------------------------------------------------------------------------------------------

# (rule, E): the paper's rule at the paper's E, and the series rule with a softer cable so that
# both oscillate at about 40-50 Hz (the series rule at 125 GPa would be 250 Hz).
FREQUENCY_RTOL = 3e-4
FREQUENCY_CASES = [(StiffnessRule.paper, 125e9), (StiffnessRule.series, 5e9)]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("rule,E", FREQUENCY_CASES, ids=["paper-eq8", "series"])
def test_first_axial_natural_frequency_of_a_hanging_load(cable_fmus, rule, E, mode):
    """Released from the unstretched cable without damping, the load oscillates about its
    static position. Its frequency must be the first eigenfrequency of the axial chain (the
    nElm element masses and the load on nElm+1 springs k_elm in series, the top fixed), from
    scipy's generalised eigenproblem K·x = ω²·M·x, within 0.03 % (measured: ~3e-5): gravity only
    shifts the equilibrium, and the pull-only springs stay taut (the stretch returns to zero
    only at the top of each swing, where the smooth slack law differs from Hooke's by ~1 mN).
    The tolerance sees the cable's own mass: without it (the load on the series stiffness alone)
    the frequency is ~0.2 % higher, several tolerances away."""
    L, m_load, m_spec, diam = 1.0, 1.0, 0.012, 0.005
    EA = E * area(diam)
    k_elm = element_stiffness(rule, N, EA, L)
    f = axial_chain_frequencies(N, k_elm, m_spec * L / N, m_load)
    fmu = cable_fmus.fmu("CableDrop", nElm=N, stiffnessRule=rule)
    start = {"L": L, "mLoad": m_load, "mSpec": m_spec, "cable.E": E, "cable.diam": diam,
             "dAxial": 0.0, "dRot": 0.0}
    stop = 20 / f[0]  # twenty periods
    df = cable_fmus.simulate(fmu, mode, stop_time=stop, start_values=start, outputs=["zLoad"],
                             output_interval=1 / (200 * f[0]),
                             relative_tolerance=1e-9)
    measured, crossings = oscillation_frequency(df["time"].to_numpy(), df["zLoad"].to_numpy())
    assert crossings >= 39
    assert measured == pytest.approx(f[0], rel=FREQUENCY_RTOL), (measured, f[:3])
    massless = np.sqrt(k_elm / (N + 1) / m_load) / (2 * np.pi)
    assert abs(massless / f[0] - 1) > 3 * FREQUENCY_RTOL, "the tolerance cannot tell the cable's mass"
    # the amplitude: twice the static drop peak to peak, i.e. the motion is about equilibrium
    static = G * (m_load + np.arange(N + 1) * m_spec * L / N).sum() / k_elm
    assert np.ptp(df["zLoad"].to_numpy()) == pytest.approx(2 * static, rel=0.02)


# ---------------------------------------------------------------------------------------------
# 5. A slack cable carries no force
# ---------------------------------------------------------------------------------------------

Z_DROP = 0.05


@pytest.mark.parametrize("mode", MODES)
def test_slack_cable_carries_no_force_and_the_load_falls_freely(cable_fmus, mode):
    """CableDrop with zDrop > 0: the load starts zDrop above the reach of the unstretched cable,
    the chain straight but compressed, i.e. slack. Checked:

    - every spring whose stretch (computed here from the recorded positions) is below -1 µm
      carries less than 1e-6 N;
    - the load falls freely, z = zDrop - g·t²/2 (to 1e-7 m), until the load's own spring
      becomes taut, and carries less than 1e-6 N while it is above the cable's reach (z > 0);
    - the first element mass falls freely until the top spring is taut, after it has fallen
      zDrop/(nElm+1), at t = sqrt(2·zDrop/((nElm+1)·g)), and then hangs on it;
    - the cable then catches the load: its tension exceeds the load's weight right after.

    The axial damping is heavy (1000 N·s/m) so that each element is caught without bouncing:
    with the default 10 N·s/m the caught elements rebound (restitution ≈ 0.6) and jerk the load
    taut 1.9 mm above its reach (0.36 mm at 100 N·s/m), which is the lumped chain's physics."""
    L, m_load, m_spec = 1.0, 1.0, 0.012
    fmu = cable_fmus.fmu("CableDrop", nElm=N, stiffnessRule=StiffnessRule.paper)
    start = {"L": L, "mLoad": m_load, "mSpec": m_spec, "zDrop": Z_DROP, "dAxial": 1000.0}
    bodies = element_masses(N) + ["load.body"]
    tensions = spring_tensions(N)
    df = cable_fmus.simulate(fmu, mode, stop_time=0.13, start_values=start,
                             outputs=vector_names(bodies, "r") + tensions + ["tension", "zLoad"],
                             output_interval=1e-4, relative_tolerance=1e-9)
    t = df["time"].to_numpy()
    r = positions(df, bodies)
    nodes = np.concatenate([np.broadcast_to([0.0, 0.0, L], (len(t), 1, 3)), r], axis=1)
    stretch = np.linalg.norm(np.diff(nodes, axis=1), axis=2) - L / (N + 1)
    T = df[tensions].to_numpy()
    slack = stretch < -1e-6
    assert slack[0].all()  # the whole cable starts slack
    assert np.max(T[slack]) < 1e-6

    z = df["zLoad"].to_numpy()
    tension = df["tension"].to_numpy()
    np.testing.assert_array_equal(tension, T[:, -1])
    assert np.max(tension[z > 0]) < 1e-6
    taut = np.argmax(tension > 1e-6)
    t_reach = np.sqrt(2 * Z_DROP / G)  # the free fall reaches z = 0
    assert t_reach - 2e-4 < t[taut] < t_reach + 2e-4, (t[taut], t_reach)
    free = t < t[taut]
    assert np.max(np.abs(z[free] - (Z_DROP - G * t[free] ** 2 / 2))) < 1e-7
    # the top spring catches the first mass after it has fallen zDrop/(n+1)
    t1 = np.sqrt(2 * Z_DROP / (N + 1) / G)
    z1 = df["cable.cable.elm[1].mass.r[3]"].to_numpy()
    z1_start = L - (L - Z_DROP) / (N + 1)
    before = t < t1 - 1e-4
    assert np.max(np.abs(z1[before] - (z1_start - G * t[before] ** 2 / 2))) < 1e-7
    assert np.max(T[before, 0]) < 1e-6
    # ... and from then on holds it: at least its weight (the masses below are still falling)
    m_elm = m_spec * L / N
    assert np.min(T[(t > t1 + 1e-4) & (t < t1 + 1e-3), 0]) > 0.9 * m_elm * G
    # caught: within 2 ms the cable pulls harder than the load's weight
    assert np.max(tension[(t > t[taut]) & (t < t[taut] + 2e-3)]) > m_load * G


# ---------------------------------------------------------------------------------------------
# 7. Energy conservation without damping; 8. ME against CS
# ---------------------------------------------------------------------------------------------

ENERGY = dict(L=1.0, m_load=1.0, m_spec=0.012, E=1e9, diam=0.005, c_rot=5.0, v_load=(0.5, 0.3))
ENERGY_STOP = 1.0
ENERGY_RTOL = 1e-10


def _pendulum_start():
    """Start values of the undamped swinging chain: the load and the element masses get
    horizontal velocities in x and y, the elements a bent profile (a sine over the chain plus
    a rigid rotation), so that the chain bends in both transverse directions."""
    p = ENERGY
    start = {"L": p["L"], "mLoad": p["m_load"], "mSpec": p["m_spec"], "cable.E": p["E"],
             "cable.diam": p["diam"], "cRot": p["c_rot"], "dAxial": 0.0, "dRot": 0.0,
             "cable.dDrag": 0.0, "load.dDrag": 0.0,
             "load.body.v_start[1]": p["v_load"][0], "load.body.v_start[2]": p["v_load"][1]}
    for i in range(1, N + 1):
        s = i / (N + 1)
        start[f"cable.cable.elm[{i}].mass.v_start[1]"] = p["v_load"][0] * (np.sin(np.pi * s) + s)
        start[f"cable.cable.elm[{i}].mass.v_start[2]"] = -p["v_load"][1] * np.sin(2 * np.pi * s)
    return start


def _pendulum(cable_fmus, mode):
    fmu = cable_fmus.fmu("CableDrop", nElm=N, stiffnessRule=StiffnessRule.paper)
    bodies = element_masses(N) + ["load.body"]
    df = cable_fmus.simulate(fmu, mode, stop_time=ENERGY_STOP, start_values=_pendulum_start(),
                             outputs=vector_names(bodies, "r") + vector_names(bodies, "vel"),
                             output_interval=1e-3, relative_tolerance=ENERGY_RTOL)
    return df, bodies


@pytest.mark.parametrize("mode", MODES)
def test_energy_is_conserved_without_damping(cable_fmus, mode):
    """CableDrop with dAxial = dRot = dDrag = 0 and cRot > 0, released from the unstretched
    straight cable with horizontal velocities (it swings, bends in both transverse directions and
    oscillates axially). The total energy computed here from the recorded positions and
    velocities, Σ ½·m·v² + Σ m·g·z + Σ ½·k_elm·max(s, 0)² + Σ cRot·(1 - e1·e2) over the bending
    springs at masses 1..nElm-1 (CableDrop's pulley end is not clamped, the load end is a pin),
    must stay constant to 1e-5 of the largest kinetic energy (measured: 2e-8 to 4e-8). The smooth
    slack law changes the elastic energy by ~fSmooth²/k_elm, far below that. The bending energy
    reaches ~0.6 % of the scale, so bending forces that were not the exact gradient of
    cRot·(1 - cos θ) (a wrong factor, sign or projection) would show ~500 times over."""
    p = ENERGY
    df, bodies = _pendulum(cable_fmus, mode)
    n_t = len(df)
    r = np.concatenate([np.broadcast_to([0.0, 0.0, p["L"]], (n_t, 1, 3)), positions(df, bodies)],
                       axis=1)
    v = np.concatenate([np.zeros((n_t, 1, 3)), velocities(df, bodies)], axis=1)
    masses = np.array([0.0] + [p["m_spec"] * p["L"] / N] * N + [p["m_load"]])
    k_elm = element_stiffness(StiffnessRule.paper, N, p["E"] * area(p["diam"]), p["L"])
    bend = [(i - 1, i, i + 1) for i in range(1, N)]  # node 0 is the top, node N+1 the load
    energy = chain_energy(r, v, masses, k_elm, p["L"] / (N + 1), bend, p["c_rot"])
    scale = energy["kinetic"].max()
    drift = np.max(np.abs(energy["total"] - energy["total"][0])) / scale
    assert drift < 1e-5, f"energy drift {drift:.3g} of the largest kinetic energy ({mode})"
    # the check is sensitive to every term: leaving one out (or, for bending, doubling it) makes
    # the total drift by far more than the tolerance
    assert energy["elastic"].max() > 0.1 * scale  # the axial oscillation
    for term in ("kinetic", "gravity", "elastic", "bending"):
        assert np.ptp(energy["total"] - energy[term]) / scale > 100 * 1e-5, term


CLAMPED = dict(L=1.9, T=6.0, m_spec=0.013466, E=1e8, diam=0.005, c_rot=1.0)


@pytest.mark.parametrize("mode", MODES)
def test_energy_is_conserved_without_damping_with_a_clamped_end(cable_fmus, mode):
    """SagTest without any damping (dAxial = dRot = dDrag = 0, a frictionless slider), released
    straight with transverse velocities in y and z: the clamp at frame_a (its bending spring acts
    against the world direction x, through ClampReference's virtual point L/(nElm+1) behind it)
    and the dead weight on the slider take part. Total energy: the masses' kinetic and
    gravitational energy, the slider's ½·m_s·vx² with m_s = T/9.81 and its potential -T·x,
    the springs' ½·k_elm·max(s, 0)², and cRot·(1 - e1·e2) at the clamp and at masses
    1..nElm-1. It must stay constant to 1e-5 of the largest kinetic energy (measured ~1.4e-7);
    the clamp's term alone is ~5 % of that scale."""
    p = CLAMPED
    fmu = cable_fmus.fmu("SagTest", nElm=N, stiffnessRule=StiffnessRule.series)
    start = {"L": p["L"], "T": p["T"], "mSpec": p["m_spec"], "E": p["E"], "diam": p["diam"],
             "cRot": p["c_rot"], "dRot": 0.0, "dAxial": 0.0, "dDrag": 0.0, "slider.d": 0.0}
    for i in range(1, N + 1):
        start[f"cable.cable.elm[{i}].mass.v_start[2]"] = 0.3 * np.sin(np.pi * i / (N + 1))
        start[f"cable.cable.elm[{i}].mass.v_start[3]"] = 0.2 * np.sin(2 * np.pi * i / (N + 1))
    bodies = element_masses(N)
    df = cable_fmus.simulate(fmu, mode, stop_time=1.0, start_values=start,
                             outputs=vector_names(bodies, "r") + vector_names(bodies, "vel")
                             + ["slider.x", "slider.vx"],
                             output_interval=1e-3, relative_tolerance=1e-10)
    n_t = len(df)
    x, vx = df["slider.x"].to_numpy(), df["slider.vx"].to_numpy()
    zeros = np.zeros((n_t, 1, 3))
    slider_r = np.stack([x, 0 * x, 0 * x], axis=1)[:, None, :]
    slider_v = np.stack([vx, 0 * vx, 0 * vx], axis=1)[:, None, :]
    lever = p["L"] / (N + 1)
    # nodes: 0 the clamp's virtual point, 1 the clamped end, 2..N+1 the masses, N+2 the slider
    r = np.concatenate([np.broadcast_to([-lever, 0.0, 0.0], (n_t, 1, 3)), zeros,
                        positions(df, bodies), slider_r], axis=1)
    v = np.concatenate([zeros, zeros, velocities(df, bodies), slider_v], axis=1)
    masses = np.array([0.0, 0.0] + [p["m_spec"] * p["L"] / N] * N + [0.0])
    k_elm = element_stiffness(StiffnessRule.series, N, p["E"] * area(p["diam"]), p["L"])
    bend = [(i - 1, i, i + 1) for i in range(1, N + 1)]  # the clamp, then masses 1..N-1
    energy = chain_energy(r, v, masses, k_elm, p["L"] / (N + 1), bend, p["c_rot"],
                          first_spring_node=1)
    m_slider = p["T"] / 9.81
    slider = 0.5 * m_slider * vx**2 - p["T"] * x
    total = energy["total"] + slider
    scale = (energy["kinetic"] + 0.5 * m_slider * vx**2).max()
    drift = np.ptp(total) / scale
    assert drift < 1e-5, f"energy drift {drift:.3g} of the largest kinetic energy ({mode})"
    e1, e2 = r[:, 1] - r[:, 0], r[:, 2] - r[:, 1]
    clamp = p["c_rot"] * (1 - np.sum(e1 * e2, axis=1)
                          / (np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)))
    assert np.ptp(total - clamp) / scale > 100 * 1e-5  # the clamp's energy is needed
    assert np.ptp(total - slider) / scale > 100 * 1e-5


def test_model_exchange_and_co_simulation_agree(cable_fmus):
    """The undamped swinging chain of the energy test, integrated by CVode (ME) and by the
    FMU's Rosenbrock method (CS) at rtol 1e-10: over the whole second (a quarter swing and
    ~100 periods of the undamped axial modes) all positions and the load's velocity agree
    within 1e-4 of their ranges (measured: ≤ 1.2e-5, the load ≤ 3e-7). The element masses'
    axial velocities, dominated by undamped modes of a few hundred Hz whose phase errors
    accumulate, agree within 1e-3 (measured: 1.5e-4 to 3e-4)."""
    me, bodies = _pendulum(cable_fmus, "me")
    cs, _ = _pendulum(cable_fmus, "cs")
    assert np.allclose(me["time"], cs["time"])
    for quantity in ("r", "vel"):
        for name in vector_names(bodies, quantity):
            a, b = me[name].to_numpy(), cs[name].to_numpy()
            axial_element_velocity = quantity == "vel" and name.endswith("[3]") and "elm" in name
            rtol = 1e-3 if axial_element_velocity else 1e-4
            assert np.max(np.abs(a - b)) <= rtol * np.ptp(a), name
