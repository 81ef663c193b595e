"""The classic bouncing ball: free fall from h0, each bounce keeps e of the speed (analytic)."""

import numpy as np

MODEL = "BouncingBallMBE"
STOP_TIME = 3.0
OUTPUTS = ["h"]
EVENTS = True


def reference(t):
    e, g, h0 = 0.8, 9.81, 1.0
    t = np.asarray(t, dtype=float)
    h = np.empty_like(t)
    start, speed = 0.0, 0.0  # time and upward speed at the last bounce (the drop: speed 0 from h0)
    height = h0
    bounce = np.sqrt(2 * h0 / g)
    while start <= t[-1]:
        phase = (t >= start) & (t < bounce)
        s = t[phase] - start
        h[phase] = height + speed * s - 0.5 * g * s**2
        impact = np.sqrt(speed**2 + 2 * g * height)  # speed at the ground
        start, speed, height = bounce, e * impact, 0.0
        bounce = start + 2 * speed / g
    return {"h": h}
