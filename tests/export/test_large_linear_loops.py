"""Linear algebraic loops above 24 unknowns (MSL's CauerLowPassAnalog has one of 25): solved
symbolically where their Jacobian is sparse, refused by size where it is dense."""

from __future__ import annotations

import numpy as np
import pytest

from cablerobots.errors import UnsupportedConstructError
from cablerobots.fmu import simulate
from tests.support.numeric import assert_close

LADDER = """model Ladder "x drives a chain of n unknowns: the tridiagonal system tridiag(-1, 2, -1) z = x e1"
  parameter Integer n = 30;
  Real x(start = 1, fixed = true);
  Real z[n];
equation
  der(x) = -z[n];
  2*z[1] - z[2] = x;
  for i in 2:n-1 loop
    -z[i-1] + 2*z[i] - z[i+1] = 0;
  end for;
  -z[n-1] + 2*z[n] = 0;
end Ladder;
"""


@pytest.mark.parametrize("mode, rtol", [("me", 1e-6), ("cs", 1e-6)])
def test_a_sparse_linear_loop_of_30_unknowns_is_the_inverse_of_its_matrix(export_text, mode, rtol):
    """The inverse of tridiag(-1, 2, -1) of order n: min(i, j) (n + 1 - max(i, j)) / (n + 1), so
    z[n] = x / (n + 1), z[1] = x n / (n + 1) and x = exp(-t / (n + 1))."""
    fmu = export_text(LADDER, "Ladder")
    result = simulate(fmu, mode, stop_time=5.0, output_interval=0.1, outputs=["x", "z[1]", "z[15]"],
                      relative_tolerance=1e-9)
    t, x = result["time"].to_numpy(), result["x"].to_numpy()
    assert_close(x, np.exp(-t / 31), rtol, f"x ({mode})")
    assert_close(result["z[1]"].to_numpy(), x * 30 / 31, 1e-12, f"z[1] ({mode})")
    assert_close(result["z[15]"].to_numpy(), x * 16 / 31, 1e-12, f"z[15] ({mode})")


def test_a_dense_linear_loop_of_30_unknowns_is_refused_by_size(export_text):
    text = """model DenseLoop
  parameter Integer n = 30;
  parameter Real A[n, n] = {{if i == j then n + 1.0 else 1.0 / (i + j) for j in 1:n} for i in 1:n};
  Real x(start = 1, fixed = true);
  Real z[n];
equation
  der(x) = -z[n];
  A * z = fill(x, n);
end DenseLoop;
"""
    with pytest.raises(UnsupportedConstructError, match=r"linear algebraic loop of 30 unknowns.*DenseLoop\.mo:\d+"):
        export_text(text, "DenseLoop")
