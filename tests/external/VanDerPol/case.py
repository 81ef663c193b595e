"""Van der Pol oscillator, lambda = 0.3: solve_ivp on the two equations written by hand."""

from scipy.integrate import solve_ivp

MODEL = "VanDerPol"
STOP_TIME = 20.0
OUTPUTS = ["x", "y"]


def reference(t):
    lam = 0.3
    sol = solve_ivp(lambda _, s: [s[1], -s[0] + lam * (1 - s[0] ** 2) * s[1]], (0, t[-1]), [1.0, 1.0],
                    t_eval=t, method="DOP853", rtol=1e-10, atol=1e-12)
    return {"x": sol.y[0], "y": sol.y[1]}
