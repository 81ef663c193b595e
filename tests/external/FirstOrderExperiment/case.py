"""x' = 1 - x from x = 2: x = 1 + exp(-t)."""

import numpy as np

MODEL = "FirstOrderExperiment"
STOP_TIME = 8.0
OUTPUTS = ["x"]


def reference(t):
    return {"x": 1 + np.exp(-t)}
