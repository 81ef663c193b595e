"""Lotka-Volterra predator-prey: solve_ivp on the two equations written out by hand."""

from scipy.integrate import solve_ivp

MODEL = "LotkaVolterra"
STOP_TIME = 40.0
OUTPUTS = ["x", "y"]


def reference(t):
    alpha, beta, gamma, delta = 0.1, 0.02, 0.4, 0.02

    def f(_, s):
        x, y = s
        return [x * (alpha - beta * y), y * (delta * x - gamma)]

    sol = solve_ivp(f, (0, t[-1]), [10.0, 10.0], t_eval=t, method="DOP853", rtol=1e-10, atol=1e-12)
    return {"x": sol.y[0], "y": sol.y[1]}
