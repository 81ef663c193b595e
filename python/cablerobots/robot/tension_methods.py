"""Tension distribution methods: tensions T with A·T = w and t_min <= T <= t_max.

A (d x n, n > d for a redundant robot) is the structure matrix of a pose
(:mod:`cablerobots.robot.kinematics`), w the wrench the cables must apply. The solutions form
the polytope P = {T_p + N·λ : t_min <= T_p + N·λ <= t_max}, T_p = A⁺·w and N an orthonormal
basis of the null space of A (r = n - d columns). The methods pick different points of P:

``"qp"``
    The quadratic program of :mod:`cablerobots.robot.tension` (today's default): T closest to
    a reference t_ref in the 2-norm (``"floor"``: t_ref = t_min, the minimum 2-norm above the
    floor), solved with quadprog, one pose at a time. Complete: finds tensions whenever P is
    not empty. Continuous but not smooth: its active set changes along a path.
``"closed-form"``
    Pott, Bruckmann and Mikelsons 2009, "Closed-form force distribution for parallel wire
    robots", Computational Kinematics (CK2009), Springer, 25-34:
    T = t_m + A⁺·(w - A·t_m), t_m = (t_min + t_max)/2, the point of the solution space
    nearest the middle of the box. Smooth and vectorised, but only valid when that point
    lies in the box: incomplete near the border of the workspace.
``"improved-closed-form"``
    Pott 2014, "An improved force distribution algorithm for over-constrained cable-driven
    parallel robots", Computational Kinematics (CK2013), Mechanisms and Machine Science 15,
    Springer, 139-146: the closed form, then, while a tension is out of bounds, the most
    violating cable is fixed at its bound, its force moved to the wrench and the closed form
    repeated on the remaining cables, until the tensions are in bounds or fewer than d
    cables are left. Covers much more of the workspace than the closed form (still not all
    of it); continuous except where the set of fixed cables changes.
``"puncture"``
    Müller, Reichert and Bruckmann 2015, "Analysis of a real-time capable cable force
    computation method", Cable-Driven Parallel Robots (CableCon 2014), Mechanisms and
    Machine Science 32, Springer, 227-238: from the minimum-norm solution A⁺·w move along the
    straight line towards the closed-form solution and stop where the line enters
    ("punctures") the box. Lower tensions than the closed form, the same coverage.
``"barycentre"``
    Mikelsons, Bruckmann, Hiller and Schramm 2008, "A real-time capable force calculation
    algorithm for redundant tendon-based parallel manipulators", IEEE ICRA 2008, 3869-3874
    (for n = d + 2 also Gouttefarde, Lamaury, Reichert and Bruckmann 2015, IEEE Trans.
    Robotics 31(6) 1444-1457): the centroid of P, computed from its vertices (every choice of
    r tensions at a bound). Complete, continuous, and as far from the bounds as P allows in
    the mean. r = 0: the unique solution; r = 1: the middle of the segment; r = 2: the area
    centroid of the polygon (vectorised over poses); r >= 3: the volume centroid of the
    polytope (scipy, one pose at a time).

:func:`distribute` solves one pose and raises :class:`~cablerobots.errors.InfeasiblePoseError`;
:func:`distribute_many` solves m poses (vectorised for all methods but ``"qp"``) and either
raises for the first pose without tensions or returns NaN tensions for them. The error says
whether the pose itself is outside the wrench-feasible workspace (its capacity margin,
:mod:`cablerobots.robot.wrench_sets`, is negative; the limiting cable is named) or only the
method failed there (a feasible pose where a closed form finds no tensions).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations, product
from typing import Literal, cast

import numpy as np
from numpy.typing import ArrayLike

from cablerobots.errors import InfeasiblePoseError, InputError
from cablerobots.robot.tension import _Infeasible, _reference_tensions, _solve_qp
from cablerobots.robot.wrench_sets import capacity_margins

TensionMethod = Literal["qp", "closed-form", "improved-closed-form", "puncture", "barycentre"]
#: The names accepted by :func:`distribute`.
TENSION_METHODS: tuple[TensionMethod, ...] = ("qp", "closed-form", "improved-closed-form", "puncture", "barycentre")
#: Methods that find tensions whenever the pose is wrench-feasible.
COMPLETE_METHODS: tuple[str, ...] = ("qp", "barycentre")

# Tensions may leave the bounds by rounding only, N (as in robot/tension.py).
_BOUND_ATOL_N = 1e-7
# ||A·T - w||_inf / (1 + ||w||_inf) above this: ill-conditioned pose, no solution.
_RESIDUAL_RTOL = 1e-7
# Singular values below this times the largest: A is rank-deficient.
_RANK_RTOL = 1e-10
# Poses per vectorised call.
_CHUNK = 1024


@dataclass(frozen=True)
class Distribution:
    """Tensions of m poses (:func:`distribute_many`).

    Attributes
    ----------
    tensions_n
        T, shape (m, n), N; NaN where the method found none.
    found
        Shape (m,): tensions within the bounds that produce the wrench were found.
    residual
        max |A·T - w| per pose, shape (m,); NaN where not found.
    slack_n
        min_i min(T_i - t_min_i, t_max_i - T_i), the distance of the tensions to the nearest
        bound, shape (m,), N; NaN where not found.
    limiting_cable
        Shape (m,), 0-based: where found, the cable nearest a bound; elsewhere the cable most
        outside its bounds in the method's last iterate.
    """

    tensions_n: np.ndarray
    found: np.ndarray
    residual: np.ndarray
    slack_n: np.ndarray
    limiting_cable: np.ndarray


# --------------------------------------------------------------------------------------
# input checks
# --------------------------------------------------------------------------------------
def as_tension_method(name: str) -> TensionMethod:
    """``name`` as a :data:`TensionMethod`; an unknown one is refused, naming the known ones."""
    if name not in TENSION_METHODS:
        raise InputError(f"unknown tension method {name!r}: choose one of {', '.join(TENSION_METHODS)}")
    return cast(TensionMethod, name)


def _as_problem(structure_matrices: ArrayLike, wrenches: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(structure_matrices, dtype=float)
    if a.ndim != 3 or a.shape[2] < a.shape[1]:
        raise InputError(f"structure matrices must have shape (m, d, n) with n >= d, got {a.shape}")
    m, d, _ = a.shape
    w = np.asarray(wrenches, dtype=float)
    if w.shape == (d,):
        w = np.broadcast_to(w, (m, d))
    if w.shape != (m, d):
        raise InputError(f"wrenches must have shape ({d},) or ({m}, {d}), got {w.shape}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(w))):
        raise InputError("structure matrices and wrenches must be finite")
    return a, w


def _as_bounds(t_min_n: ArrayLike, t_max_n: ArrayLike, n: int) -> tuple[np.ndarray, np.ndarray]:
    low = np.broadcast_to(np.asarray(t_min_n, dtype=float), (n,))
    high = np.broadcast_to(np.asarray(t_max_n, dtype=float), (n,))
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high)) and np.all(low >= 0.0)
            and np.all(low <= high)):
        raise InputError(f"tension bounds must satisfy 0 <= t_min <= t_max, got "
                         f"[{np.min(low):g}, {np.max(high):g}] N")
    return low, high


# --------------------------------------------------------------------------------------
# the methods, each on (m, d, n) matrices and (m, d) wrenches; they return (T, found, last
# iterate) with T meaningful where found
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Decomposition:
    """SVD pieces shared by the methods: A⁺ (m, n, d), the null-space basis N (m, n, r) and
    whether A has full row rank."""

    pinv: np.ndarray
    null: np.ndarray
    full_rank: np.ndarray


def _decompose(a: np.ndarray) -> _Decomposition:
    d = a.shape[1]
    u, sigma, vt = np.linalg.svd(a)
    full_rank = sigma[:, -1] > _RANK_RTOL * np.maximum(sigma[:, 0], np.finfo(float).tiny)
    with np.errstate(divide="ignore"):
        inverse = np.where(sigma > _RANK_RTOL * sigma[:, :1], 1.0 / sigma, 0.0)
    pinv = np.swapaxes(vt[:, :d], 1, 2) @ (inverse[:, :, None] * np.swapaxes(u, 1, 2))
    return _Decomposition(pinv=pinv, null=np.swapaxes(vt[:, d:], 1, 2), full_rank=full_rank)


def _within(t: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    return np.all((t >= low - _BOUND_ATOL_N) & (t <= high + _BOUND_ATOL_N), axis=-1)


def _apply(matrices: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """matrices (m, i, j) times vectors (m, j) -> (m, i)."""
    return (matrices @ vectors[..., None])[..., 0]


def _closed_form(a, w, low, high, dec):
    middle = 0.5 * (low + high)
    t = middle + _apply(dec.pinv, w - a @ middle)
    return t, dec.full_rank & _within(t, low, high), t


def _puncture(a, w, low, high, dec):
    minimum_norm = _apply(dec.pinv, w)
    closed, closed_ok, _ = _closed_form(a, w, low, high, dec)
    step = closed - minimum_norm
    # the part of the line T(s) = T_0 + s·(T_cf - T_0) inside [t_min, t_max], cable by cable
    with np.errstate(divide="ignore", invalid="ignore"):
        s_low = (low - minimum_norm) / step
        s_high = (high - minimum_norm) / step
    moving = np.abs(step) > 1e-12 * (1.0 + np.abs(minimum_norm))
    entry = np.where(moving, np.minimum(s_low, s_high), -np.inf)
    s = np.clip(np.max(entry, axis=-1), 0.0, 1.0)
    t = minimum_norm + s[:, None] * step
    found = closed_ok & _within(t, low, high)
    return np.where(found[:, None], t, closed), found, np.where(found[:, None], t, closed)


def _improved_closed_form(a, w, low, high, dec):
    m, d, n = a.shape
    middle = np.broadcast_to(0.5 * (low + high), (m, n))
    free = np.ones((m, n), dtype=bool)
    fixed = np.zeros((m, n))
    t, _, _ = _closed_form(a, w, low, high, dec)
    done = dec.full_rank & _within(t, low, high)
    failed = ~dec.full_rank
    for _ in range(n - d + 1):
        active = ~(done | failed)
        if not np.any(active):
            break
        # fix the most violating free cable of every active pose at its bound
        below, above = low - t, t - high
        violation = np.where(free, np.maximum(below, above), -np.inf)
        worst = np.argmax(violation, axis=-1)
        rows = np.flatnonzero(active)
        cable = worst[rows]
        at_upper = above[rows, cable] > below[rows, cable]
        fixed[rows, cable] = np.where(at_upper, high[cable], low[cable])
        free[rows, cable] = False
        too_few = active & (free.sum(axis=-1) < d)
        failed |= too_few
        active &= ~too_few
        if not np.any(active):
            break
        rows = np.flatnonzero(active)
        mask = free[rows]
        sub = a[rows] * mask[:, None, :]
        remaining = w[rows] - _apply(a[rows], fixed[rows] * ~mask)
        start = middle[rows] * mask
        sub_pinv = np.linalg.pinv(sub, rcond=_RANK_RTOL)
        t_free = start + _apply(sub_pinv, remaining - _apply(sub, start))
        t[rows] = np.where(mask, t_free, fixed[rows])
        done[rows] = _within(t[rows], low, high)
    found = done & ~failed
    return t, found, t


def _barycentre(a, w, low, high, dec):
    m, d, n = a.shape
    r = n - d
    particular = _apply(dec.pinv, w)
    if r == 0:
        return particular, dec.full_rank & _within(particular, low, high), particular
    null = dec.null  # (m, n, r)
    if r == 1:
        # low - T_p <= N·λ <= high - T_p, per cable an interval of λ
        coef = null[..., 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            ends = np.stack([(low - particular) / coef, (high - particular) / coef])
        flat = np.abs(coef) <= 1e-12
        lower = np.where(flat, -np.inf, ends.min(axis=0)).max(axis=-1)
        upper = np.where(flat, np.inf, ends.max(axis=0)).min(axis=-1)
        centre = 0.5 * (lower + upper)
        t = particular + coef * centre[:, None]
        ok = dec.full_rank & np.isfinite(centre) & (lower <= upper + 1e-12) & _within(t, low, high)
        return t, ok, t
    vertices, valid = _polytope_vertices(particular, null, low, high)
    if r == 2:
        centre, ok = _polygon_centroids(vertices, valid)
    else:
        centre, ok = _polytope_centroids(vertices, valid)
    t = particular + _apply(null, np.nan_to_num(centre))
    ok &= dec.full_rank & _within(t, low, high)
    # where P is empty, report the minimum-norm solution about the box middle (closed form)
    closed, _, _ = _closed_form(a, w, low, high, dec)
    return t, ok, np.where(ok[:, None], t, closed)


def _polytope_vertices(particular, null, low, high):
    """Every point where r tensions sit at a bound, (m, V, r), and whether it satisfies all
    the other bounds, (m, V). V = C(n, r)·2^r."""
    m, n, r = null.shape
    cables = np.array(list(combinations(range(n), r)))  # (C, r)
    choices = np.array(list(product((0, 1), repeat=r)))  # (2^r, r): 0 lower, 1 upper
    bounds = np.stack([low, high])  # (2, n)
    system = null[:, cables]  # (m, C, r, r)
    rhs = bounds[choices[None, :, :], cables[:, None, :]]  # (C, 2^r, r)
    rhs = rhs[None] - particular[:, cables][:, :, None, :]  # (m, C, 2^r, r)
    scale = np.prod(np.linalg.norm(system, axis=-1), axis=-1)
    if r == 2:  # Cramer's rule: numpy's batched solve costs more than the 2 x 2 algebra
        (p, q), (u, v) = np.moveaxis(system, (-2, -1), (0, 1))
        det = p * v - q * u
        regular = np.abs(det) > 1e-10 * np.maximum(scale, 1e-300)
        inverse = np.where(regular, 1.0 / np.where(regular, det, 1.0), 0.0)[..., None]
        b0, b1 = rhs[..., 0], rhs[..., 1]
        lam = np.stack([(v[..., None] * b0 - q[..., None] * b1) * inverse,
                        (p[..., None] * b1 - u[..., None] * b0) * inverse], axis=-1)
    else:
        det = np.linalg.det(system)
        regular = np.abs(det) > 1e-10 * np.maximum(scale, 1e-300)
        safe = np.where(regular[..., None, None], system, np.eye(r))
        lam = np.linalg.solve(safe[:, :, None], rhs[..., None])[..., 0]  # (m, C, 2^r, r)
    lam = lam.reshape(m, -1, r)
    regular = np.repeat(regular, choices.shape[0], axis=1)
    tensions = particular[:, None, :] + lam @ np.swapaxes(null, 1, 2)  # (m, V, n)
    tolerance = 1e-9 * (1.0 + np.max(np.abs(high)))
    inside = np.all((tensions >= low - tolerance) & (tensions <= high + tolerance), axis=-1)
    return lam, regular & inside


def _polygon_centroids(vertices, valid):
    """Area centroid of each convex polygon given by unordered vertices (m, V, 2) of which
    ``valid`` (m, V) are real; the vertex mean where the polygon has no area."""
    count = valid.sum(axis=1)
    ok = count > 0
    weights = valid / np.maximum(count, 1)[:, None]
    mean = np.einsum("mv,mvk->mk", weights, vertices)
    angle = np.arctan2(vertices[..., 1] - mean[:, None, 1], vertices[..., 0] - mean[:, None, 0])
    order = np.argsort(np.where(valid, angle, np.inf), axis=1)  # valid first, counter-clockwise
    ring = np.take_along_axis(vertices, order[..., None], axis=1)
    position = np.arange(vertices.shape[1])[None, :]
    following = np.where(position + 1 < count[:, None], position + 1, 0)
    nxt = np.take_along_axis(ring, following[..., None], axis=1)
    used = position < count[:, None]
    x0, y0 = ring[..., 0] - mean[:, None, 0], ring[..., 1] - mean[:, None, 1]
    x1, y1 = nxt[..., 0] - mean[:, None, 0], nxt[..., 1] - mean[:, None, 1]
    cross = np.where(used, x0 * y1 - x1 * y0, 0.0)
    area = 0.5 * cross.sum(axis=1)
    cx = np.sum((x0 + x1) * cross, axis=1)
    cy = np.sum((y0 + y1) * cross, axis=1)
    extent = np.max(np.where(valid[..., None], np.abs(vertices - mean[:, None]), 0.0), axis=(1, 2))
    has_area = area > 1e-12 * np.maximum(extent, 1e-300) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = np.stack([cx, cy], axis=-1) / (6.0 * area[:, None])
    centre = mean + np.where(has_area[:, None], offset, 0.0)
    return np.where(ok[:, None], centre, np.nan), ok


def _polytope_centroids(vertices, valid):
    """Volume centroid of each convex polytope (r >= 3) from its vertices, one pose at a time
    (scipy Delaunay); the vertex mean when it has no volume."""
    from scipy.spatial import Delaunay, QhullError

    m, _, r = vertices.shape
    centre = np.full((m, r), np.nan)
    ok = valid.any(axis=1)
    for k in np.flatnonzero(ok):
        points = np.unique(np.round(vertices[k][valid[k]], 12), axis=0)
        try:
            simplices = points[Delaunay(points).simplices]  # (s, r+1, r)
        except (QhullError, ValueError):
            centre[k] = points.mean(axis=0)
            continue
        volumes = np.abs(np.linalg.det(simplices[:, 1:] - simplices[:, :1]))
        centre[k] = (volumes[:, None] * simplices.mean(axis=1)).sum(axis=0) / volumes.sum()
    return centre, ok


def _reference(t_ref: str | float | ArrayLike, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The QP's reference tensions: ``"floor"`` t_min, ``"mid"`` the middle, or newtons."""
    if isinstance(t_ref, str) and t_ref == "floor":
        return low.copy()
    if isinstance(t_ref, str) and t_ref == "mid":
        return 0.5 * (low + high)
    return _reference_tensions(t_ref, float(np.min(low)), float(np.max(high)), low.size)


def _qp(a, w, low, high, reference):
    m, _, n = a.shape
    t = np.full((m, n), np.nan)
    found = np.zeros(m, dtype=bool)
    for k in range(m):
        try:
            t[k] = _solve_qp(a[k], w[k], low, high, reference)
            found[k] = True
        except (_Infeasible, ValueError):
            pass
    return t, found, t


# --------------------------------------------------------------------------------------
# entry points
# --------------------------------------------------------------------------------------
def distribute_many(
    method: TensionMethod,
    structure_matrices: ArrayLike,
    wrenches: ArrayLike,
    t_min_n: ArrayLike,
    t_max_n: ArrayLike,
    *,
    t_ref: str | float | ArrayLike = "floor",
    raise_infeasible: bool = True,
    positions_m: ArrayLike | None = None,
) -> Distribution:
    """Tensions for m poses with one of :data:`TENSION_METHODS` (module docstring).

    Parameters
    ----------
    method
        ``"qp"``, ``"closed-form"``, ``"improved-closed-form"``, ``"puncture"`` or
        ``"barycentre"``.
    structure_matrices
        A, shape (m, d, n).
    wrenches
        The wrenches the cables must apply, (m, d) or (d,) for all poses, [N; N·m].
    t_min_n, t_max_n
        Tension bounds, scalars or (n,), N.
    t_ref
        Reference tensions of ``"qp"`` (see :func:`cablerobots.robot.tension.distribute_tensions`);
        ignored by the other methods.
    raise_infeasible
        Raise :class:`~cablerobots.errors.InfeasiblePoseError` for the first pose without
        tensions (default); else return NaN tensions there.
    positions_m
        Optional (m, 3) platform positions, only to name a failing pose in the message.

    Returns
    -------
    Distribution
    """
    as_tension_method(method)
    a, w = _as_problem(structure_matrices, wrenches)
    m, _, n = a.shape
    low, high = _as_bounds(t_min_n, t_max_n, n)
    if method == "qp":
        t, found, last = _qp(a, w, low, high, _reference(t_ref, low, high))
    else:
        solver = {"closed-form": _closed_form, "improved-closed-form": _improved_closed_form,
                  "puncture": _puncture, "barycentre": _barycentre}[method]
        t, found, last = np.empty((m, n)), np.empty(m, dtype=bool), np.empty((m, n))
        for start in range(0, m, _CHUNK):  # chunks that stay in the cache: 1.6x faster than all at once
            part = slice(start, start + _CHUNK)
            t[part], found[part], last[part] = solver(a[part], w[part], low, high, _decompose(a[part]))
    t = np.clip(t, low, high)
    residual = np.max(np.abs(_apply(a, np.nan_to_num(t)) - w), axis=-1)
    found &= residual <= _RESIDUAL_RTOL * (1.0 + np.max(np.abs(w), axis=-1))
    slack = np.minimum(t - low, high - t)
    outside = np.maximum(low - last, last - high)
    limiting = np.where(found, np.argmin(np.nan_to_num(slack, nan=np.inf), axis=-1),
                        np.argmax(np.nan_to_num(outside, nan=-np.inf), axis=-1))
    if raise_infeasible and not np.all(found):
        k = int(np.argmin(found))
        raise _infeasible_error(method, k, a[k], w[k], low, high, last[k], positions_m)
    t = np.where(found[:, None], t, np.nan)
    return Distribution(
        tensions_n=t,
        found=found,
        residual=np.where(found, residual, np.nan),
        slack_n=np.where(found, slack.min(axis=-1), np.nan),
        limiting_cable=limiting,
    )


def distribute(
    method: TensionMethod,
    structure_matrix: ArrayLike,
    wrench: ArrayLike,
    t_min_n: ArrayLike,
    t_max_n: ArrayLike,
    *,
    t_ref: str | float | ArrayLike = "floor",
    position_m: ArrayLike | None = None,
) -> np.ndarray:
    """Tensions T (n,), N, with A·T = w within [t_min, t_max] for one pose.

    Parameters are those of :func:`distribute_many` for a single (d, n) matrix and (d,)
    wrench; ``position_m`` (3,) only names the pose in the error.

    Raises
    ------
    InfeasiblePoseError
        No tensions found: the message says whether the pose is outside the wrench-feasible
        workspace (negative capacity margin) or only the method failed, and names the
        limiting cable.
    InputError
        Unknown method, malformed arrays or bounds.
    """
    a = np.asarray(structure_matrix, dtype=float)
    if a.ndim != 2:
        raise InputError(f"a structure matrix must have shape (d, n), got {a.shape}")
    positions = None if position_m is None else np.asarray(position_m, dtype=float)[None]
    return distribute_many(method, a[None], np.asarray(wrench, dtype=float)[None], t_min_n, t_max_n,
                           t_ref=t_ref, positions_m=positions).tensions_n[0]


def _pose_name(k: int, positions_m: ArrayLike | None) -> str:
    if positions_m is None:
        return f"pose {k + 1}"
    x, y, z = np.asarray(positions_m, dtype=float)[k]
    return f"pose {k + 1} ({x:.4g}, {y:.4g}, {z:.4g}) m"


def _infeasible_error(method, k, a, w, low, high, last, positions_m) -> InfeasiblePoseError:
    """The one-line error for pose k: outside the workspace (by its capacity margin), or the
    method's own failure at a feasible pose."""
    pose = _pose_name(k, positions_m)
    bounds = f"[{np.min(low):g}, {np.max(high):g}] N"
    margin = capacity_margins(a[None], w, low, high)
    if not margin.full_rank[0]:
        return InfeasiblePoseError(
            f"{pose}: the structure matrix has rank < {a.shape[0]} (a singular pose): the cables "
            "cannot balance every wrench there", k, None)
    value, cable = float(margin.margin[0]), int(margin.limiting_cable[0])
    if value < 0.0:
        limit = "its upper bound" if margin.upper_bound[0] else "going slack"
        return InfeasiblePoseError(
            f"{pose} is outside the wrench-feasible workspace (capacity margin {value:.3g} N): "
            f"no tensions in {bounds} produce the wrench; cable {cable + 1} limits ({limit})", k, cable)
    if not np.all(np.isfinite(last)):  # the QP leaves no iterate: show the closed form's
        middle = 0.5 * (low + high)
        last = middle + np.linalg.pinv(a) @ (w - a @ middle)
    worst = int(np.argmax(np.maximum(low - last, last - high)))
    need = last[worst]
    side = f"below the {low[worst]:g} N floor" if need < low[worst] else f"above the {high[worst]:g} N limit"
    return InfeasiblePoseError(
        f"{pose} is wrench-feasible (capacity margin {value:.3g} N) but the {method} method finds no "
        f"tensions in {bounds}: cable {worst + 1} would need {need:.4g} N, {side}; use 'barycentre' or 'qp'",
        k, worst)
