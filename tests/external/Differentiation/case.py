"""der() of algebraic variables (index reduction): yf = yp = t^2 - 2 t + 2, their derivatives 2 t - 2."""

SKIP = "der() of algebraic variables: needs index reduction, not landed yet"
MODEL = "Differentiation.Differentiation1"
STOP_TIME = 2.0
OUTPUTS = ["yf", "yp", "d_yf", "d_yp"]


def reference(t):
    y = t**2 - 2 * t + 2
    return {"yf": y, "yp": y, "d_yf": 2 * t - 2, "d_yp": 2 * t - 2}
