"""Parameters with ``fixed = false`` are computed by the initial equations and held after it
(MSL's Modelica.Thermal.HeatTransfer.Examples.TwoMasses, the coefficients of
Modelica.Blocks.Continuous.Filter)."""

from __future__ import annotations

import numpy as np
import pytest

from cablerobots.errors import ExportError
from cablerobots.fmu import simulate
from tests.support.numeric import assert_close

# TwoMasses written out: two heat capacities C joined by a conductance G.
TWO_MASSES = """model TwoMassesComputed
  parameter Real C = 15;
  parameter Real G = 10;
  parameter Real T_final(fixed = false) "the temperature both approach";
  Real T1(start = 373.15, fixed = true);
  Real T2(start = 273.15, fixed = true);
  output Real gap = T1 - T_final;
initial equation
  T_final = (T1*C + T2*C)/(C + C);
equation
  C*der(T1) = -G*(T1 - T2);
  C*der(T2) = G*(T1 - T2);
end TwoMassesComputed;
"""


@pytest.mark.parametrize("mode, rtol", [("me", 1e-6), ("cs", 1e-5)])
def test_a_fixed_false_parameter_is_the_energy_balance_of_the_start_values(export_text, mode, rtol):
    fmu = export_text(TWO_MASSES, "TwoMassesComputed")
    result = simulate(fmu, mode, stop_time=3.0, output_interval=0.1, outputs=["T1", "T_final", "gap"],
                      relative_tolerance=1e-9)
    t = result["time"].to_numpy()
    # the mean of the start values, then T1 - T_final = 50 exp(-2 G t / C)
    assert_close(result["T_final"].to_numpy(), np.full_like(t, 323.15), 1e-12, f"T_final ({mode})")
    assert_close(result["gap"].to_numpy(), 50 * np.exp(-2 * 10 / 15 * t), rtol, f"T1 - T_final ({mode})")


def test_a_parameter_bound_to_a_computed_one_is_refused(export_text):
    text = TWO_MASSES.replace("  Real T1(", "  parameter Real half = T_final / 2;\n  Real T1(").replace(
        "TwoMassesComputed", "BoundToComputed")
    with pytest.raises(ExportError, match=r"T_final.*BoundToComputed\.mo:\d+"):
        export_text(text, "BoundToComputed")


COMPONENT_LOOP = """model ComputedRates
  block Decay "as Modelica.Blocks.Continuous.Filter: rates computed at initialisation, a for-equation over them"
    parameter Integer n = 2;
    parameter Real r[n](each fixed = false);
    Real x[n](each start = 1, each fixed = true);
  initial equation
    r = {-1.0, -2.0};
  equation
    for i in 1:n loop
      der(x[i]) = r[i]*x[i];
    end for;
  end Decay;
  Decay f;
end ComputedRates;
"""


def test_a_for_equation_of_a_component_over_computed_parameters_decays_at_their_rates(export_text):
    fmu = export_text(COMPONENT_LOOP, "ComputedRates")
    result = simulate(fmu, "me", stop_time=2.0, output_interval=0.1, outputs=["f.x[1]", "f.x[2]"],
                      relative_tolerance=1e-9)
    t = result["time"].to_numpy()
    assert_close(result["f.x[1]"].to_numpy(), np.exp(-t), 1e-6, "x[1] = exp(-t)")
    assert_close(result["f.x[2]"].to_numpy(), np.exp(-2 * t), 1e-6, "x[2] = exp(-2 t)")
