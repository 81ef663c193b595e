"""Rabbits, foxes and wolves from the book's components, written out by hand:
r' = 0.1 r - 0.02 r f - 0.02 r w, f' = 0.02 r f - 0.4 f - 0.04 f w, w' = 0.08 f w + 0.01 r w - 0.4 w
from r = 25, f = 2, w = 4; solve_ivp."""

from scipy.integrate import solve_ivp

SKIP = ("rumoca 0.9.13 cannot resolve an import of an enumeration literal "
        "(import ...InitializationOptions.FixedPopulation)")
MODEL = "ThirdSpecies.Examples.ThirdSpecies"
STOP_TIME = 40.0
OUTPUTS = ["rabbits.population", "foxes.population", "wolves.population"]


def reference(t):
    def f(_, s):
        r, x, w = s
        return [0.1 * r - 0.02 * r * x - 0.02 * r * w, 0.02 * r * x - 0.4 * x - 0.04 * x * w,
                0.08 * x * w + 0.01 * r * w - 0.4 * w]

    sol = solve_ivp(f, (0, t[-1]), [25.0, 2.0, 4.0], t_eval=t, method="DOP853", rtol=1e-10, atol=1e-12)
    return dict(zip(OUTPUTS, sol.y))
