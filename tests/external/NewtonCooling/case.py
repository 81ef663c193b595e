"""Newton's law of cooling: T(t) = T_inf + (T0 - T_inf) exp(-h A t / (m c_p))."""

import numpy as np

MODEL = "NewtonCooling"
STOP_TIME = 1.0
OUTPUTS = ["T"]


def reference(t):
    T_inf, T0, h, A, m, c_p = 298.15, 363.15, 0.7, 1.0, 0.1, 1.2
    return {"T": T_inf + (T0 - T_inf) * np.exp(-h * A * t / (m * c_p))}
