"""A CableRobots model driven by Modelica Standard Library blocks, as an OMEdit user builds it:
``Examples.PayOut``'s winch commanded by ``Modelica.Blocks.Sources.Ramp`` (the speed) and
``Modelica.Blocks.Continuous.Integrator`` (the length paid out), exported from three libraries
(the user's file, CableRobots, the MSL) in ME and CS."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cablerobots.export import ensure_fmu
from cablerobots.fmu import simulate
from cablerobots.library import default_library
from tests.support.numeric import assert_close

from .conftest import msl_libraries

MODELS = Path(__file__).parent / "models"
V_MAX, T_START, T_RAMP = 0.5, 0.4, 0.3  # MSLPayOut.mo's Ramp
E, DIAM, M_SPEC, L0 = 125e9, 0.005, 0.012, 1.0  # ExtensibleCable's defaults, PayOut's L


def _paid_out(t: np.ndarray) -> np.ndarray:
    """The integral of the ramp: 0, then V t'^2 / (2 T), then V (T/2 + t - T_START - T)."""
    tau = np.clip(t - T_START, 0.0, None)
    return np.where(tau < T_RAMP, V_MAX * tau ** 2 / (2 * T_RAMP), V_MAX * (T_RAMP / 2 + tau - T_RAMP))


@pytest.fixture(scope="module")
def payout_fmu(msl, msl_fmu_dir):
    libraries = [MODELS / "MSLPayOut.mo", default_library(), *msl_libraries(msl)]
    return ensure_fmu(libraries, "MSLPayOut", msl_fmu_dir, backend="builtin")


@pytest.mark.msl_slow
@pytest.mark.parametrize("mode", ["me", "cs"])
def test_msl_blocks_pay_out_the_cable_mass_and_stiffness_follow_its_length(payout_fmu, mode):
    """The paper's eqs. (7) and (11): k l = E A and m = mSpec l, for l = L + the integral of
    the MSL ramp."""
    result = simulate(payout_fmu, mode, stop_time=1.2, output_interval=0.01, outputs=["l", "m", "k"],
                      relative_tolerance=1e-9)
    t = result["time"].to_numpy()
    length = L0 + _paid_out(t)
    assert_close(result["l"].to_numpy(), length, 1e-6, f"l = L + integral of the ramp ({mode})")
    assert_close(result["m"].to_numpy(), M_SPEC * length, 1e-6, f"m = mSpec l ({mode})")
    assert_close(result["k"].to_numpy() * result["l"].to_numpy(), np.full_like(t, E * np.pi * DIAM ** 2 / 4),
                 1e-9, f"k l = E A ({mode})")
