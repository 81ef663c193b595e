"""The rod in vector notation (`T[end]`, slices; convection at the two ends only, conduction
k*(L/n) as the author wrote it): the tridiagonal linear ODE by hand, solved with expm."""

import numpy as np
from scipy.linalg import expm

MODEL = "RodVectorNotation.RodVectorNotation"
STOP_TIME = 10.0
OUTPUTS = [f"T[{i}]" for i in range(1, 11)]


def reference(t):
    n, L, R, rho, h, k, C, Tamb = 10, 1.0, 0.1, 2.0, 2.0, 10.0, 10.0, 300.0
    cap = rho * (np.pi * R**2 * L / n) * C
    g = k * (L / n)
    A = np.zeros((n, n))
    b = np.zeros(n)
    for i in range(n):
        for j in (i - 1, i + 1):
            if 0 <= j < n:
                A[i, i] -= g
                A[i, j] += g
    for i in (0, n - 1):
        A[i, i] -= h
        b[i] += h * Tamb
    A, b = A / cap, b / cap
    steady = -np.linalg.solve(A, b)
    T0 = np.linspace(200, 300, n)
    T = np.array([steady + expm(A * ti) @ (T0 - steady) for ti in t])
    return dict(zip(OUTPUTS, T.T))
