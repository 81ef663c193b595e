"""The RLC circuit in the book's state-space form (x = [V, i_L], y = [i_R, i_C]): expm by hand."""

import numpy as np
from scipy.linalg import expm

MODEL = "StateSpaceRLC.RLC"
STOP_TIME = 0.5
OUTPUTS = ["abcd.x[1]", "abcd.x[2]", "abcd.y[1]", "abcd.y[2]"]


def reference(t):
    Vb, L, R, C = 24.0, 1.0, 100.0, 1e-3
    A = np.array([[-1 / (R * C), 1 / C], [-1 / L, 0.0]])
    b = np.array([0.0, Vb / L])
    steady = -np.linalg.solve(A, b)
    x = np.array([steady + expm(A * ti) @ (-steady) for ti in t])
    V, i_L = x[:, 0], x[:, 1]
    return {"abcd.x[1]": V, "abcd.x[2]": i_L, "abcd.y[1]": V / R, "abcd.y[2]": i_L - V / R}
