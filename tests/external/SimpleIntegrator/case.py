"""der(x) = 1 from x = 2: x = 2 + t."""

MODEL = "SimpleIntegrator"
STOP_TIME = 1.0
OUTPUTS = ["x", "u"]


def reference(t):
    return {"x": 2 + t, "u": 1 + 0 * t}
