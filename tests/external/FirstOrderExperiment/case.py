"""x' = 1 - x from x = 2: x = 1 + exp(-t)."""

import numpy as np

SKIP = ("rumoca 0.9.13 rejects the class annotation placed before `initial equation` (OpenModelica accepts it; "
        "the grammar of the specification puts it last): Modelica syntax error")
MODEL = "FirstOrderExperiment"
STOP_TIME = 8.0
OUTPUTS = ["x"]


def reference(t):
    return {"x": 1 + np.exp(-t)}
