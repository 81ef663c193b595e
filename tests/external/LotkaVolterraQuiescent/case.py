"""Lotka-Volterra started in its non-trivial equilibrium (a nonlinear initialisation problem):
x = gamma/delta, y = alpha/beta for all t."""

import numpy as np

SKIP = "a nonlinear algebraic loop: the builtin backend refuses it until its Newton solver lands"
MODEL = "LotkaVolterraQuiescent.QuiescentModelWithModifications"
STOP_TIME = 10.0
OUTPUTS = ["x", "y"]


def reference(t):
    alpha, beta, gamma, delta = 0.1, 0.02, 0.3, 0.01
    return {"x": np.full_like(t, gamma / delta), "y": np.full_like(t, alpha / beta)}
