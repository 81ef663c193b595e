"""Lotka-Volterra in the book's (nonlinear) ABCD form: x' = diag(alpha - beta x2, delta x1 - gamma) x,
written by hand, solve_ivp."""

from scipy.integrate import solve_ivp

MODEL = "StateSpaceLotkaVolterra.LotkaVolterra"
STOP_TIME = 40.0
OUTPUTS = ["x[1]", "x[2]"]


def reference(t):
    alpha, beta, gamma, delta = 0.1, 0.02, 0.4, 0.02
    sol = solve_ivp(lambda _, s: [s[0] * (alpha - beta * s[1]), s[1] * (delta * s[0] - gamma)], (0, t[-1]),
                    [10.0, 10.0], t_eval=t, method="DOP853", rtol=1e-10, atol=1e-12)
    return dict(zip(OUTPUTS, sol.y))
