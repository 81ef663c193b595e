"""OpenModelica's bouncing ball with a `flying` flag (e = 0.7): free fall from h = 1 with
analytic bounces until the ball would stop."""

import numpy as np

MODEL = "BouncingBallFlying"
STOP_TIME = 2.0
OUTPUTS = ["h"]
EVENTS = True


def reference(t):
    e, g, h0 = 0.7, 9.81, 1.0
    t = np.asarray(t, dtype=float)
    h = np.empty_like(t)
    start, speed, height = 0.0, 0.0, h0
    bounce = np.sqrt(2 * h0 / g)
    while start <= t[-1]:
        phase = (t >= start) & (t < bounce)
        s = t[phase] - start
        h[phase] = height + speed * s - 0.5 * g * s**2
        impact = np.sqrt(speed**2 + 2 * g * height)
        start, speed, height = bounce, e * impact, 0.0
        bounce = start + 2 * speed / g
    return {"h": h}
