"""The book's rotational spring-mass-damper from components (two inertias, springs c = 11, 5,
dampers d = 0.2, 1 with tau = d*der(phi_rel)): the same 4-state linear ODE as its equation form
(RotationalSMDInitParams), written by hand and solved with expm."""

import numpy as np
from scipy.linalg import expm

MODEL = "RotationalSMD.Examples.SMD"
STOP_TIME = 5.0
OUTPUTS = ["inertia1.phi", "inertia2.phi", "inertia1.w", "inertia2.w"]


def reference(t):
    J1, J2, c1, c2, d1, d2 = 0.4, 1.0, 11.0, 5.0, 0.2, 1.0
    A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                  [-c1 / J1, c1 / J1, -d1 / J1, d1 / J1],
                  [c1 / J2, -(c1 + c2) / J2, d1 / J2, -(d1 + d2) / J2]])
    x = np.array([expm(A * ti) @ [0.0, 1.0, 0.0, 0.0] for ti in t])
    return dict(zip(OUTPUTS, x.T))
