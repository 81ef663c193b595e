"""RLC circuit: C V' = i_L - V/R, L i_L' = Vb - V from rest; the linear ODE solved with expm."""

import numpy as np
from scipy.linalg import expm

MODEL = "RLC"
STOP_TIME = 0.5
OUTPUTS = ["V", "i_L", "i_R", "i_C"]


def reference(t):
    Vb, L, R, C = 24.0, 1.0, 100.0, 1e-3
    A = np.array([[-1 / (R * C), 1 / C], [-1 / L, 0.0]])
    b = np.array([0.0, Vb / L])
    steady = -np.linalg.solve(A, b)
    x = np.array([steady + expm(A * ti) @ (-steady) for ti in t])
    V, i_L = x[:, 0], x[:, 1]
    return {"V": V, "i_L": i_L, "i_R": V / R, "i_C": i_L - V / R}
