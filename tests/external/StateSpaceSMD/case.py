"""The rotational spring-mass-damper in the book's state-space (LTI) form: expm of A written by hand."""

import numpy as np
from scipy.linalg import expm

MODEL = "StateSpaceSMD.RotationalSMD"
STOP_TIME = 5.0
OUTPUTS = ["x[1]", "x[2]", "x[3]", "x[4]"]


def reference(t):
    J1, J2, c1, c2, d1, d2 = 0.4, 1.0, 11.0, 5.0, 0.2, 1.0
    A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                  [-c1 / J1, c1 / J1, -d1 / J1, d1 / J1],
                  [c1 / J2, -(c1 + c2) / J2, d1 / J2, -(d1 + d2) / J2]])
    x = np.array([expm(A * ti) @ [0.0, 1.0, 0.0, 0.0] for ti in t])
    return dict(zip(OUTPUTS, x.T))
