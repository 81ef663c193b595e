"""The independent answer to "can tensions within the bounds hold this wrench?": scipy's linprog."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog


def lp_interior(a: np.ndarray, w: np.ndarray, t_min: float, t_max: float) -> tuple[float, np.ndarray]:
    """max s such that A·T = w with t_min + s <= T <= t_max - s (linprog), and its T: s > 0
    inside the feasible tensions, < 0 when there are none; |s| is the distance in N from the
    border."""
    n = a.shape[1]
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    ones = np.ones((n, 1))
    upper = np.vstack([np.hstack([-np.eye(n), ones]), np.hstack([np.eye(n), ones])])
    bound = np.concatenate([np.full(n, -t_min), np.full(n, t_max)])
    result = linprog(cost, A_ub=upper, b_ub=bound, A_eq=np.hstack([a, np.zeros((a.shape[0], 1))]), b_eq=w,
                     bounds=[(None, None)] * (n + 1), method="highs")
    assert result.status == 0, result.message
    return -result.fun, result.x[:n]
