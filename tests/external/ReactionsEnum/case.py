"""Three species A + B <-> X, X + B -> ...: the rate equations written by hand, solve_ivp (Radau)."""

from scipy.integrate import solve_ivp

MODEL = "ReactionsEnum"
STOP_TIME = 10.0
OUTPUTS = ["C[1]", "C[2]", "C[3]"]


def reference(t):
    k1, k2, k3 = 0.1, 0.1, 10.0

    def f(_, c):
        a, b, x = c
        return [-k1 * a * b + k2 * x, -k1 * a * b + k2 * x - k3 * b * x, k1 * a * b - k2 * x - k3 * b * x]

    sol = solve_ivp(f, (0, t[-1]), [1.0, 1.0, 0.0], t_eval=t, method="Radau", rtol=1e-10, atol=1e-14)
    return dict(zip(OUTPUTS, sol.y))
