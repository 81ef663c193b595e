"""Newton cooling from steady state; the ambient temperature ramps down at 20 K/s from
t = 0.5 (max(0, .) of time: a time event): T = T_inf + (b/k)(1 - exp(-k s)) after it, k = h/(m c_p) (analytic)."""

import numpy as np

MODEL = "NewtonCoolingMaxFunction"
STOP_TIME = 1.0
OUTPUTS = ["T", "T_inf"]
EVENTS = True


def reference(t):
    h, m, c_p, b = 0.7 * 1.0, 0.1, 1.2, 20.0  # h*A, A = 1
    k = h / (m * c_p)
    s = np.maximum(0.0, np.asarray(t, dtype=float) - 0.5)
    T_inf = 298.15 - b * s
    return {"T": T_inf + b / k * (1 - np.exp(-k * s)), "T_inf": T_inf}
