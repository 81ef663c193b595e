"""Heat conduction in a rod of n = 10 lumps with convection to ambient (`T[end]` in the
model): the linear ODE written by hand as a tridiagonal matrix, solved with expm."""

import numpy as np
from scipy.linalg import expm

MODEL = "RodArrayComprehensions"
STOP_TIME = 10.0
OUTPUTS = [f"T[{i}]" for i in range(1, 11)]


def reference(t):
    n, L, R, rho, h, k, C, Tamb, pi = 10, 1.0, 0.1, 2.0, 2.0, 10.0, 10.0, 300.0, 3.14159
    A_c, A_s = pi * R**2, 2 * pi * R * L
    cap = rho * (A_c * L / n) * C
    g = k * A_c / (L / n)
    A = np.zeros((n, n))
    for i in range(n):
        A[i, i] = -h * A_s
        for j in (i - 1, i + 1):
            if 0 <= j < n:
                A[i, i] -= g
                A[i, j] += g
    A /= cap
    b = np.full(n, h * A_s * Tamb / cap)
    steady = -np.linalg.solve(A, b)
    T0 = np.linspace(200, 300, n)
    T = np.array([steady + expm(A * ti) @ (T0 - steady) for ti in t])
    return dict(zip(OUTPUTS, T.T))
