"""The book's component Lotka-Volterra (populations connected through reproduction, starvation and
predation components): r' = 0.1 r - 0.02 r f, f' = 0.02 r f - 0.4 f from r = f = 10, by hand, solve_ivp."""

from scipy.integrate import solve_ivp

MODEL = "LotkaVolterraComponents.Examples.ClassicLotkaVolterra"
STOP_TIME = 40.0
OUTPUTS = ["rabbits.population", "foxes.population"]


def reference(t):
    def f(_, s):
        r, x = s
        return [0.1 * r - 0.02 * r * x, 0.02 * r * x - 0.4 * x]

    sol = solve_ivp(f, (0, t[-1]), [10.0, 10.0], t_eval=t, method="DOP853", rtol=1e-10, atol=1e-12)
    return dict(zip(OUTPUTS, sol.y))
