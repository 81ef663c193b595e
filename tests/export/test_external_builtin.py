"""Functions declared ``external "builtin"`` (how Modelica.Math declares sin, cos, atan2, exp, ...)
are the builtins of that name; any other external function is refused by name."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cablerobots.errors import ExportError
from cablerobots.fmu import simulate
from tests.support.numeric import assert_close

# As Modelica.Math declares them (Modelica/Math/package.mo), under names of the user's.
FUNCTIONS = """
  function mySin "Modelica.Math.sin"
    input Real u; output Real y;
  external "builtin" y = sin(u);
  end mySin;
  function myAtan2 "Modelica.Math.atan2"
    input Real u1; input Real u2; output Real y;
  external "builtin" y = atan2(u1, u2);
  end myAtan2;
  function myExp "Modelica.Math.exp"
    input Real u; output Real y;
  external "builtin" y = exp(u);
  end myExp;
  function myLog10 "Modelica.Math.log10"
    input Real u; output Real y;
  external "builtin" y = log10(u);
  end myLog10;
"""

MODEL = f"""model ExternalBuiltins
{FUNCTIONS}
  Real x(start = 1, fixed = true);
  output Real y = myLog10(1 + x * x);
equation
  der(x) = mySin(2 * time) + myAtan2(1.0, x) - 0.5 * myExp(-x);
end ExternalBuiltins;
"""


def _reference(t: np.ndarray) -> np.ndarray:
    """x(t) of the same equation with numpy's functions (scipy, rtol 1e-11)."""
    rhs = lambda s, x: [np.sin(2 * s) + np.arctan2(1.0, x[0]) - 0.5 * np.exp(-x[0])]  # noqa: E731
    return solve_ivp(rhs, (0, t[-1]), [1.0], t_eval=t, rtol=1e-11, atol=1e-13).y[0]


@pytest.mark.parametrize("mode, rtol", [("me", 1e-6), ("cs", 1e-5)])
def test_external_builtin_math_functions_are_the_builtins(export_text, mode, rtol):
    fmu = export_text(MODEL, "ExternalBuiltins")
    result = simulate(fmu, mode, stop_time=3.0, output_interval=0.05, outputs=["x", "y"],
                      relative_tolerance=1e-9)
    t = result["time"].to_numpy()
    x = _reference(t)
    assert_close(result["x"].to_numpy(), x, rtol, f"x ({mode})")
    assert_close(result["y"].to_numpy(), np.log10(1 + x * x), rtol, f"y = log10(1 + x^2) ({mode})")


def test_an_external_c_function_is_refused_by_name(export_text):
    text = """model ExternalC
  function f
    input Real u; output Real y;
  external "C" y = myCFunction(u);
  end f;
  Real x(start = 1, fixed = true);
equation
  der(x) = f(x);
end ExternalC;
"""
    with pytest.raises(ExportError, match=r"external function ExternalC\.f .*ExternalC\.mo:\d+"):
        export_text(text, "ExternalC")
