"""x' = y, y' = x from x = y = 0.1: x = y = 0.1 e^t."""

import numpy as np

MODEL = "Circle"
STOP_TIME = 2.0
OUTPUTS = ["x", "y", "x_out", "y_out"]


def reference(t):
    e = 0.1 * np.exp(t)
    return {"x": e, "y": e, "x_out": e, "y_out": e}
