"""time + 1 = 2 y^2 + 3 y + 1 solved for y at every instant (a nonlinear algebraic equation):
from the start value 2 the root is the larger one, y = (-3 + sqrt(9 + 8 t)) / 4."""

import numpy as np

SKIP = "a nonlinear algebraic loop: the builtin backend refuses it until its Newton solver lands"
MODEL = "ImplicitEvaluation.ImplicitEvaluation"
STOP_TIME = 2.0
OUTPUTS = ["y"]


def reference(t):
    return {"y": (-3 + np.sqrt(9 + 8 * t)) / 4}
