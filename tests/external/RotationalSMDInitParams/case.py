"""Two inertias, two springs, two dampers: the 4-state linear ODE written by hand, solved with expm."""

import numpy as np
from scipy.linalg import expm

MODEL = "RotationalSMDInitParams"
STOP_TIME = 5.0
OUTPUTS = ["phi1", "phi2", "omega1", "omega2"]


def reference(t):
    J1, J2, c1, c2, d1, d2 = 0.4, 1.0, 11.0, 5.0, 0.2, 1.0
    A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                  [-c1 / J1, c1 / J1, -d1 / J1, d1 / J1],
                  [c1 / J2, -(c1 + c2) / J2, d1 / J2, -(d1 + d2) / J2]])
    x = np.array([expm(A * ti) @ [0.0, 1.0, 0.0, 0.0] for ti in t])
    return dict(zip(OUTPUTS, x.T))
