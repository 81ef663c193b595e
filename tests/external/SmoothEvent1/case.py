"""u = cos(t) before t = pi/2 and pi/2 - t after (continuous, with a kink: a time event)."""

import numpy as np

MODEL = "SmoothEvent1"
STOP_TIME = 3.0
OUTPUTS = ["u"]
EVENTS = True


def reference(t):
    t = np.asarray(t, dtype=float)
    return {"u": np.where(t < np.pi / 2, np.cos(t), np.pi / 2 - t)}
