"""MSL's translational damper example (three masses on dampers, a spring, a spring-damper, against
the housing), solved by hand: mass 1 obeys v' = -d v, so v = 10 exp(-25 t) and
s = 3 + 10/25 (1 - exp(-25 t)); masses 2 and 3 obey m s'' = -d s' + c (4 - s - s_rel0), with
y = s - 3: y'' + 25 y' + y = 0, y(0) = 0, y'(0) = 10 (expm)."""

import numpy as np
from scipy.linalg import expm

MODEL = "TranslationalDamper.Examples.Damper"
STOP_TIME = 1.0
OUTPUTS = ["mass1.s", "mass1.v", "mass2.s", "mass2.v", "mass3.s", "mass3.v", "damper1.v_rel",
           "damper2.s_rel", "springDamper3.s_rel", "springDamper3.f", "spring2.f"]


def reference(t):
    d, c = 25.0, 1.0
    v1 = 10 * np.exp(-d * t)
    s1 = 3 + 10 / d * (1 - np.exp(-d * t))
    A = np.array([[0.0, 1.0], [-c, -d]])
    y = np.array([expm(A * ti) @ [0.0, 10.0] for ti in t])
    s2, v2 = 3 + y[:, 0], y[:, 1]
    s_rel = 4.5 - (s2 + 0.5)
    return {"mass1.s": s1, "mass1.v": v1, "mass2.s": s2, "mass2.v": v2, "mass3.s": s2, "mass3.v": v2,
            "damper1.v_rel": -v1, "damper2.s_rel": s_rel, "springDamper3.s_rel": s_rel,
            "springDamper3.f": c * (s_rel - 1) - d * v2, "spring2.f": c * (s_rel - 1)}
