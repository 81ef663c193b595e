"""Workspaces of a cable robot on a grid of poses, vectorised over the poses.

The robot is given as plain arrays: anchors ``a`` (n, 3), the cables' exit points in the world
frame (CABLAR: the pulley points of Table 1), attachments ``b`` (n, 3) in the platform frame
(Table 2), the platform's mass, centre of mass (platform frame) and the tension bounds. A
pose is a position r (world frame) of the platform frame's origin and a rotation R; cable i
runs from r + R·b_i to a_i and the structure matrix is that of
:mod:`cablerobots.robot.kinematics` (columns [u_i; (R b_i) x u_i]).

Kinds of workspace (all with the capacity margin of :mod:`cablerobots.robot.wrench_sets`)
------------------------------------------------------------------------------------------
``"static"``
    The poses where tensions within [t_min, t_max] hold the platform against gravity alone:
    the required wrench is w = -[m·g; (R·c) x m·g] (c the centre of mass). The static
    workspace; the margin is the capacity margin of w.
``"wrench-feasible"``
    The poses where every wrench of a required wrench set is produced by tensions within the
    bounds (Bouchard, Gosselin and Moore 2010). The set is given by its vertices (a single
    wrench is a set of one); by default it is the static wrench, so that without a set this
    workspace is the static one. The margin is the minimum capacity margin over the set's
    vertices (Guay et al. 2014).
``"wrench-closure"``
    The poses where the cables positively span the wrench space (rank A = d and a strictly
    positive combination of the columns is zero; only possible for n >= d + 1 cables, 7 for a
    spatial platform): any wrench is produced by large enough tensions, whatever the bounds.
    The margin is the closure index of :func:`cablerobots.robot.wrench_sets.closure_indices`.

Per pose the evaluation reports: ``feasible`` (margin >= 0 for the feasible kinds, > 0 for
closure), the margin, the limiting cable (its definition in :mod:`cablerobots.robot.wrench_sets`)
and whether its upper bound limits, and the smallest and largest tension of a tension
distribution (:mod:`cablerobots.robot.tension_methods`, barycentre by default) over the
required wrenches (the static wrench for wrench-closure), NaN where the method finds none.
A pose with a cable of zero length or a structure matrix of rank < d is outside every
workspace (margin -inf, no limiting cable).

For CABLAR, Table 4 lies in the workspace only with the platform in the pulley plane
x = 0.4 m (:mod:`cablerobots.robot.geometry`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from cablerobots.errors import InputError
from cablerobots.robot.geometry import GRAVITY_M_S2, rotation_from_rpy
from cablerobots.robot.kinematics import _MIN_CABLE_LENGTH_M, structure_matrix
from cablerobots.robot.tension_methods import TensionMethod, as_tension_method, distribute_many
from cablerobots.robot.wrench_sets import (
    DEFAULT_CHARACTERISTIC_LENGTH_M,
    Margins,
    capacity_margins,
    closure_indices,
)

WorkspaceKind = Literal["wrench-feasible", "wrench-closure", "static"]
#: The kinds accepted by :func:`evaluate_workspace`.
WORKSPACE_KINDS: tuple[str, ...] = ("wrench-feasible", "wrench-closure", "static")
#: Poses evaluated per chunk (one progress report each).
CHUNK_POSES = 4096
_AXES = ("x", "y", "z")


# --------------------------------------------------------------------------------------
# poses and cables as arrays
# --------------------------------------------------------------------------------------
def _points(values: ArrayLike, name: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim != 2 or array.shape[1] != 3 or array.shape[0] < 1:
        raise InputError(f"{name} must have shape (n, 3), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"{name} must be finite")
    return array


def pose_rotations(
    count: int, rpy_rad: ArrayLike | None = None, rotation: ArrayLike | None = None
) -> np.ndarray:
    """Rotations (count, 3, 3) from rpy (3,) or (count, 3) [rad], or rotation matrices (3, 3)
    or (count, 3, 3); identity when neither is given."""
    if rpy_rad is not None and rotation is not None:
        raise InputError("give the orientation as rpy or as rotation matrices, not both")
    if rotation is not None:
        matrices = np.asarray(rotation, dtype=float)
    elif rpy_rad is not None:
        matrices = rotation_from_rpy(rpy_rad)
    else:
        matrices = np.eye(3)
    if matrices.shape[-2:] != (3, 3) or matrices.ndim not in (2, 3):
        raise InputError(f"rotations must have shape (3, 3) or (m, 3, 3), got {matrices.shape}")
    if matrices.ndim == 3 and matrices.shape[0] != count:
        raise InputError(f"need {count} orientations for {count} positions, got {matrices.shape[0]}")
    if not np.all(np.isfinite(matrices)):
        raise InputError("orientations must be finite")
    return np.broadcast_to(matrices, (count, 3, 3))


@dataclass(frozen=True)
class CableGeometry:
    """Straight cables of m poses (:func:`cable_geometry`).

    Attributes
    ----------
    attachment_points_m
        r + R·b_i, world frame, (m, n, 3).
    lever_arms_m
        R·b_i, (m, n, 3).
    unit_vectors
        From the attachment towards the anchor, (m, n, 3); zero for a cable of zero length.
    lengths_m
        (m, n).
    structure_matrix
        (m, 6, n), zero columns for cables of zero length.
    degenerate
        (m,): a cable of (almost) zero length (the platform point on its anchor).
    """

    attachment_points_m: np.ndarray
    lever_arms_m: np.ndarray
    unit_vectors: np.ndarray
    lengths_m: np.ndarray
    structure_matrix: np.ndarray
    degenerate: np.ndarray


def cable_geometry(
    anchors_m: ArrayLike, attachments_m: ArrayLike, positions_m: ArrayLike, rotations: ArrayLike
) -> CableGeometry:
    """Inverse kinematics of m poses for a robot given as arrays (the same equations as
    :func:`cablerobots.robot.kinematics.inverse_kinematics_many`, with rotation matrices).

    Parameters
    ----------
    anchors_m
        a_i, world frame, (n, 3).
    attachments_m
        b_i, platform frame, (n, 3).
    positions_m
        r, (m, 3).
    rotations
        R, (m, 3, 3) (see :func:`pose_rotations`).
    """
    anchors = _points(anchors_m, "anchors")
    attachments = _points(attachments_m, "platform attachments")
    if anchors.shape != attachments.shape:
        raise InputError(f"need as many attachments as anchors, got {attachments.shape[0]} and {anchors.shape[0]}")
    positions = _points(positions_m, "platform positions")
    rotation = np.asarray(rotations, dtype=float)
    if rotation.shape != (positions.shape[0], 3, 3):
        raise InputError(f"rotations must have shape ({positions.shape[0]}, 3, 3), got {rotation.shape}")
    lever_arms = np.einsum("ij,mkj->mik", attachments, rotation)
    attachment_points = positions[:, None, :] + lever_arms
    vectors = anchors - attachment_points
    lengths = np.linalg.norm(vectors, axis=-1)
    short = lengths < _MIN_CABLE_LENGTH_M
    units = vectors / np.where(short, 1.0, lengths)[..., None]
    units[short] = 0.0
    return CableGeometry(
        attachment_points_m=attachment_points,
        lever_arms_m=lever_arms,
        unit_vectors=units,
        lengths_m=lengths,
        structure_matrix=structure_matrix(units, lever_arms),
        degenerate=short.any(axis=-1),
    )


def static_wrenches(
    mass_kg: float,
    rotations: ArrayLike,
    gravity_m_s2: ArrayLike = GRAVITY_M_S2,
    centre_of_mass_m: ArrayLike = (0.0, 0.0, 0.0),
) -> np.ndarray:
    """The wrench the cables must apply to hold the platform still, (m, 6):
    -[m·g; (R·c) x m·g] about the platform frame's origin, world frame, [N; N·m]."""
    if not (np.isfinite(mass_kg) and mass_kg > 0.0):
        raise InputError(f"platform mass must be positive, got {mass_kg} kg")
    rotation = np.asarray(rotations, dtype=float)
    weight = mass_kg * np.asarray(gravity_m_s2, dtype=float)
    com = np.asarray(centre_of_mass_m, dtype=float)
    if weight.shape != (3,) or com.shape != (3,):
        raise InputError("gravity and the centre of mass must have 3 components")
    arms = rotation @ com
    moments = np.cross(arms, weight)
    return -np.concatenate([np.broadcast_to(weight, moments.shape), moments], axis=-1)


# --------------------------------------------------------------------------------------
# grids
# --------------------------------------------------------------------------------------
def anchor_box(anchors_m: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned bounding box (lower, upper corner) of the anchors, m."""
    anchors = _points(anchors_m, "anchors")
    return anchors.min(axis=0), anchors.max(axis=0)


@dataclass(frozen=True)
class PoseGrid:
    """A regular grid of positions (:func:`position_grid`).

    Attributes
    ----------
    axes
        The values along x, y and z (a single value for a fixed or flat axis), m.
    positions_m
        Every grid point, (m, 3), x slowest, z fastest (``positions.reshape(shape + (3,))``).
    """

    axes: tuple[np.ndarray, np.ndarray, np.ndarray]
    positions_m: np.ndarray

    @property
    def shape(self) -> tuple[int, int, int]:
        """Points along x, y and z."""
        x, y, z = self.axes
        return x.size, y.size, z.size


def position_grid(
    lower_m: ArrayLike,
    upper_m: ArrayLike,
    step_m: float,
    fixed_m: Mapping[str, float] | None = None,
    *,
    max_points: int | None = 50_000_000,
) -> PoseGrid:
    """Positions on a grid of spacing ``step_m`` over the box [lower, upper], with some axes
    held at a value (a slice: ``fixed_m={"x": 0.4}`` gives the y-z plane at x = 0.4 m).

    Each free axis runs from lower to upper in steps of ``step_m`` (upper included when it
    falls on the grid, to 1e-9 of a step). More than ``max_points`` poses are refused (None:
    no limit; the caller has checked).
    """
    lower = np.asarray(lower_m, dtype=float)
    upper = np.asarray(upper_m, dtype=float)
    if lower.shape != (3,) or upper.shape != (3,) or not np.all(np.isfinite(lower) & np.isfinite(upper)):
        raise InputError("the box corners must be finite 3-vectors")
    if np.any(upper < lower):
        raise InputError(f"the box's upper corner {upper.tolist()} is below its lower corner {lower.tolist()}")
    if not (np.isfinite(step_m) and step_m > 0.0):
        raise InputError(f"the grid step must be > 0 m, got {step_m}")
    fixed = dict(fixed_m or {})
    unknown = sorted(set(fixed) - set(_AXES))
    if unknown:
        raise InputError(f"unknown slice axis {unknown[0]!r}: use x, y or z")
    axes = []
    for k, name in enumerate(_AXES):
        if name in fixed:
            value = float(fixed[name])
            if not np.isfinite(value):
                raise InputError(f"slice {name} = {value} is not finite")
            axes.append(np.array([value]))
        else:
            count = int(np.floor((upper[k] - lower[k]) / step_m + 1e-9)) + 1
            axes.append(lower[k] + step_m * np.arange(count))
    if max_points is not None and np.prod([axis.size for axis in axes]) > max_points:
        raise InputError(f"the grid has more than {max_points:.0e} points: use a larger step or a slice")
    mesh = np.meshgrid(*axes, indexing="ij")
    return PoseGrid(axes=(axes[0], axes[1], axes[2]), positions_m=np.stack([g.ravel() for g in mesh], axis=-1))


# --------------------------------------------------------------------------------------
# evaluation
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WorkspaceResult:
    """Per-pose workspace membership and margins (:func:`evaluate_workspace`), m poses.

    Attributes
    ----------
    kind
        The workspace kind.
    positions_m
        (m, 3).
    feasible
        (m,) bool.
    margin
        (m,): capacity margin, N (closure index, N/N, for wrench-closure); -inf for a
        degenerate pose.
    limiting_cable
        (m,), 0-based, -1 for a degenerate pose.
    upper_bound
        (m,): the limiting cable's upper bound limits (else it would go slack).
    tension_min_n, tension_max_n
        (m,): smallest and largest tension of the distribution method over the required
        wrenches, N; NaN where it finds none, outside a wrench-feasible or static workspace
        (no tensions exist there), or when ``method`` was None.
    method
        The tension distribution method used, or None.
    """

    kind: str
    positions_m: np.ndarray
    feasible: np.ndarray
    margin: np.ndarray
    limiting_cable: np.ndarray
    upper_bound: np.ndarray
    tension_min_n: np.ndarray
    tension_max_n: np.ndarray
    method: str | None

    def columns(self) -> dict[str, np.ndarray]:
        """The result as the columns of ``workspace.csv``: x, y, z, feasible, margin,
        limiting_cable (1-based, 0 for none), limiting_bound ("max", "min" or ""),
        tension_min, tension_max."""
        cable = self.limiting_cable + 1
        bound = np.where(cable == 0, "", np.where(self.upper_bound, "max", "min"))
        if self.kind == "wrench-closure":
            bound = np.where(cable == 0, "", "closure")
        return {
            "x": self.positions_m[:, 0],
            "y": self.positions_m[:, 1],
            "z": self.positions_m[:, 2],
            "feasible": self.feasible.astype(int),
            "margin": self.margin,
            "limiting_cable": cable,
            "limiting_bound": bound,
            "tension_min": self.tension_min_n,
            "tension_max": self.tension_max_n,
        }


def _required_wrench_sets(
    kind: str, wrenches: ArrayLike | None, static: np.ndarray
) -> np.ndarray:
    """Required wrenches (m, k, 6) of one chunk: the static wrench, or the given set."""
    if kind != "wrench-feasible" or wrenches is None:
        return static[:, None, :]
    given = np.asarray(wrenches, dtype=float)
    if given.shape == (6,):
        given = given[None]
    if given.ndim != 2 or given.shape[1] != 6 or given.shape[0] < 1 or not np.all(np.isfinite(given)):
        raise InputError(f"the required wrench set must have shape (6,) or (k, 6), finite; got {np.shape(wrenches)}")
    return np.broadcast_to(given, (static.shape[0],) + given.shape)


def evaluate_workspace(
    anchors_m: ArrayLike,
    attachments_m: ArrayLike,
    positions_m: ArrayLike,
    *,
    kind: WorkspaceKind = "wrench-feasible",
    rpy_rad: ArrayLike | None = None,
    rotation: ArrayLike | None = None,
    mass_kg: float,
    t_min_n: ArrayLike,
    t_max_n: ArrayLike,
    wrenches: ArrayLike | None = None,
    centre_of_mass_m: ArrayLike = (0.0, 0.0, 0.0),
    gravity_m_s2: ArrayLike = GRAVITY_M_S2,
    method: TensionMethod | None = "barycentre",
    characteristic_length_m: float = DEFAULT_CHARACTERISTIC_LENGTH_M,
    progress: Callable[[int, int], None] | None = None,
) -> WorkspaceResult:
    """Workspace membership, margin, limiting cable and tension range of m poses.

    Parameters
    ----------
    anchors_m, attachments_m
        a (n, 3) world frame and b (n, 3) platform frame, m.
    positions_m
        Platform positions, (m, 3), world frame, m (e.g. ``position_grid(...).positions_m``).
    kind
        ``"wrench-feasible"``, ``"wrench-closure"`` or ``"static"`` (module docstring).
    rpy_rad, rotation
        The orientation of every pose ((3,) / (3, 3)) or of each ((m, 3) / (m, 3, 3));
        default level (identity).
    mass_kg, centre_of_mass_m, gravity_m_s2
        Platform mass, its centre of mass in the platform frame, gravity (world frame).
    t_min_n, t_max_n
        Tension bounds, scalars or (n,), N.
    wrenches
        ``"wrench-feasible"`` only: the required wrench set, (6,) or its vertices (k, 6),
        world frame, the wrench the cables must apply [N; N·m]; default the static wrench.
    method
        Tension distribution for the tension range, or None to skip it (faster).
    characteristic_length_m
        Moment scale of the margin (:mod:`cablerobots.robot.wrench_sets`).
    progress
        Called with (poses done, poses in all) after each chunk of :data:`CHUNK_POSES`.

    Returns
    -------
    WorkspaceResult
    """
    if kind not in WORKSPACE_KINDS:
        raise InputError(f"unknown workspace kind {kind!r}: choose one of {', '.join(WORKSPACE_KINDS)}")
    if method is not None:
        as_tension_method(method)
    positions = _points(positions_m, "platform positions")
    m = positions.shape[0]
    rotations = pose_rotations(m, rpy_rad, rotation)
    anchors = _points(anchors_m, "anchors")
    n = anchors.shape[0]
    if kind == "wrench-closure" and n < 7:
        raise InputError(f"a wrench-closure workspace needs at least 7 cables for a spatial platform, got {n}")
    feasible = np.empty(m, dtype=bool)
    margin = np.empty(m)
    limiting = np.empty(m, dtype=int)
    upper = np.empty(m, dtype=bool)
    t_low = np.full(m, np.nan)
    t_high = np.full(m, np.nan)
    for start in range(0, m, CHUNK_POSES):
        part = slice(start, min(start + CHUNK_POSES, m))
        cables = cable_geometry(anchors, attachments_m, positions[part], rotations[part])
        a = cables.structure_matrix
        static = static_wrenches(mass_kg, rotations[part], gravity_m_s2, centre_of_mass_m)
        required = _required_wrench_sets(kind, wrenches, static)
        if kind == "wrench-closure":
            found: Margins = closure_indices(a, characteristic_length_m=characteristic_length_m)
            inside = found.margin > 0.0
        else:
            found = capacity_margins(a, required, t_min_n, t_max_n,
                                     characteristic_length_m=characteristic_length_m)
            inside = found.margin >= 0.0
        degenerate = cables.degenerate | ~found.full_rank
        feasible[part] = inside & ~degenerate
        margin[part] = np.where(degenerate, -np.inf, found.margin)
        limiting[part] = np.where(degenerate, -1, found.limiting_cable)
        upper[part] = found.upper_bound & ~degenerate
        if method is not None:
            # no tensions exist outside a wrench-feasible or static workspace: only the poses
            # inside are distributed (the closure workspace says nothing about the weight)
            rows = np.flatnonzero(~degenerate if kind == "wrench-closure" else feasible[part])
            low = np.full(rows.size, np.inf)
            high = np.full(rows.size, -np.inf)
            for k in range(required.shape[1]):
                tensions = distribute_many(method, a[rows], required[rows, k], t_min_n, t_max_n,
                                           raise_infeasible=False).tensions_n
                low = np.minimum(low, tensions.min(axis=-1))  # NaN propagates: a set needs all
                high = np.maximum(high, tensions.max(axis=-1))
            t_low[start + rows] = low
            t_high[start + rows] = high
        if progress is not None:
            progress(part.stop, m)
    return WorkspaceResult(
        kind=kind,
        positions_m=positions,
        feasible=feasible,
        margin=margin,
        limiting_cable=limiting,
        upper_bound=upper,
        tension_min_n=t_low,
        tension_max_n=t_high,
        method=method,
    )
