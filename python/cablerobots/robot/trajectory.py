"""Point-to-point platform trajectories (Table 4 of Othman et al. 2018, or a user CSV).

Timing
------
The platform starts at the first waypoint and, for every waypoint in turn,

    dwell there for ``dwell_s`` (default 1 s), then move to the next waypoint,

ending with a dwell at the last waypoint. So a trajectory of n waypoints lasts
``n·dwell_s + sum(move durations)``. Each move follows a quintic blend
s(τ) = 10τ³ - 15τ⁴ + 6τ⁵ (τ = elapsed/duration), which starts and stops with zero velocity
and zero acceleration; position and rpy are interpolated with the same s, rpy linearly in
angle space (fine for the small CABLAR orientations; it is not a geodesic in SO(3)).

A move whose duration is not given lasts

    max(min_move_s, gain · sqrt(distance / 1 m))

with ``min_move_s`` = 1 s. Growing with the square root of the distance keeps short hops
from being sluggish and long ones from being violent (for a quintic the peak speed is
1.875·d/T and the peak acceleration 5.77·d/T², so both grow like sqrt(d) rather than d).
The default ``gain`` is calibrated once so that the 13 points of Table 4 (12 moves, 13
dwells of 1 s) last exactly 70 s, the paper's run length: gain ≈ 3.10 s/sqrt(m), moves of
2.9 s to 6.9 s, peak speed about 1.4 m/s and peak acceleration about 0.6 m/s².

Coordinates
-----------
Table 4 and user CSV files give x relative to the platform's nominal plane (the pulley
plane, x0 = 0.4 m, see :mod:`cablerobots.robot.geometry`). :meth:`Trajectory.from_table4` and
:meth:`Trajectory.from_csv` add ``x_offset_m`` (default x0), so the trajectory they return is
in **world** coordinates, ready for :func:`cablerobots.robot.kinematics.inverse_kinematics`. The
positions of a :class:`Trajectory` built directly are used as given.

User CSV format
---------------
Header row, then one waypoint per row. Columns: ``x, y, z`` (m, required), ``roll, pitch,
yaw`` (deg, optional, 0 when absent), ``duration_s`` (optional: the duration of the move
that *reaches* the row's point; empty = automatic; must be empty on the first row, which no
move reaches) and ``point`` (optional label, ignored). At least 2 rows. Any other column, a
non-numeric or non-finite value, or a non-positive duration is an
:class:`~cablerobots.errors.InputError` naming the file and the row (1 = first data row).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from cablerobots import tables
from cablerobots.errors import InputError
from cablerobots.robot.geometry import NOMINAL_PLANE_X_M

#: The paper's simulation length, s ("simulated for 70 seconds").
PAPER_RUN_DURATION_S = 70.0
#: Default dwell at every waypoint, s.
DEFAULT_DWELL_S = 1.0
#: Default lower bound on an automatic move duration, s.
DEFAULT_MIN_MOVE_S = 1.0

_POSITION_COLUMNS = ("x", "y", "z")
_ANGLE_COLUMNS = ("roll", "pitch", "yaw")
_DURATION_COLUMN = "duration_s"
_LABEL_COLUMN = "point"
_KNOWN_COLUMNS = (*_POSITION_COLUMNS, *_ANGLE_COLUMNS, _DURATION_COLUMN, _LABEL_COLUMN)


@dataclass(frozen=True)
class Waypoint:
    """One trajectory waypoint.

    Attributes
    ----------
    position_m
        Platform position, shape (3,), m.
    rpy_deg
        Orientation (roll, pitch, yaw), deg.
    duration_s
        Duration of the move that reaches this waypoint, s; ``None`` = automatic. Must be
        ``None`` for the first waypoint.
    """

    position_m: tuple[float, float, float]
    rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    duration_s: float | None = None


@dataclass(frozen=True)
class TrajectorySample:
    """Trajectory values at the sample times (shape (3,) per quantity for a scalar time,
    (n, 3) for n times).

    Attributes
    ----------
    time_s
        Sample times, s (as given; times outside [0, total] hold the end points).
    position_m, velocity_m_s, acceleration_m_s2
        Platform position and its derivatives.
    rpy_rad, rpy_rate_rad_s, rpy_acc_rad_s2
        Roll, pitch, yaw and their first and second time derivatives.
    """

    time_s: np.ndarray
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    rpy_rad: np.ndarray
    rpy_rate_rad_s: np.ndarray
    rpy_acc_rad_s2: np.ndarray


def _automatic_duration(distance_m: np.ndarray, gain: float, min_move_s: float) -> np.ndarray:
    return np.maximum(min_move_s, gain * np.sqrt(distance_m))


def _gain_for_total(
    distances_m: np.ndarray,
    fixed_s: float,
    min_move_s: float,
    total_s: float,
) -> float:
    """The gain for which fixed_s + sum(max(min, gain·sqrt(d))) equals total_s.

    The sum is piecewise linear and non-decreasing in the gain: start with every move on the
    sqrt branch, clamp the moves that come out shorter than ``min_move_s`` and re-solve;
    the clamped set only grows, so this ends after at most len(distances) rounds.
    """
    roots = np.sqrt(distances_m)
    clamped = np.zeros(roots.shape, dtype=bool)
    for _ in range(roots.size + 1):
        free_roots = roots[~clamped].sum()
        budget = total_s - fixed_s - min_move_s * clamped.sum()
        if free_roots <= 0.0 or budget <= 0.0:
            break
        gain = budget / free_roots
        newly_clamped = ~clamped & (gain * roots < min_move_s)
        if not newly_clamped.any():
            return float(gain)
        clamped |= newly_clamped
    raise InputError(
        f"cannot time the trajectory to {total_s:g} s: fixed durations and minimum moves "
        f"already take {fixed_s + min_move_s * clamped.sum():g} s"
    )


@lru_cache(maxsize=1)
def default_move_gain_s_per_sqrt_m() -> float:
    """The automatic-move gain (s per sqrt(m)) that makes Table 4 last exactly 70 s."""
    points = tables.trajectory_points()
    distances = np.linalg.norm(np.diff(points, axis=0), axis=1)
    dwell_total = len(points) * DEFAULT_DWELL_S
    return _gain_for_total(distances, dwell_total, DEFAULT_MIN_MOVE_S, PAPER_RUN_DURATION_S)


def _quintic(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s(τ), ds/dτ, d²s/dτ² of the rest-to-rest quintic 10τ³ - 15τ⁴ + 6τ⁵."""
    tau2 = tau * tau
    s = tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2)
    ds = 30.0 * tau2 * (1.0 - 2.0 * tau + tau2)
    dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2)
    return s, ds, dds


class Trajectory:
    """Rest-to-rest quintic moves between waypoints with a dwell at each waypoint.

    Parameters
    ----------
    waypoints
        At least 2 :class:`Waypoint`.
    dwell_s
        Dwell at every waypoint (the first and the last included), s, >= 0.
    min_move_s
        Lower bound of an automatic move duration, s, > 0.
    move_gain_s_per_sqrt_m
        Automatic duration = max(min_move_s, gain·sqrt(distance)); ``None`` = the
        Table-4-to-70-s calibration :func:`default_move_gain_s_per_sqrt_m`.
    total_duration_s
        If given, the gain is instead solved so that the whole trajectory lasts this long
        (explicit durations and dwells are kept).

    Raises
    ------
    InputError
        Fewer than 2 waypoints, non-finite values, a non-positive duration, a duration on the
        first waypoint, or an unreachable ``total_duration_s``.
    """

    def __init__(
        self,
        waypoints: Sequence[Waypoint],
        *,
        dwell_s: float = DEFAULT_DWELL_S,
        min_move_s: float = DEFAULT_MIN_MOVE_S,
        move_gain_s_per_sqrt_m: float | None = None,
        total_duration_s: float | None = None,
    ) -> None:
        if len(waypoints) < 2:
            raise InputError(f"a trajectory needs at least 2 waypoints, got {len(waypoints)}")
        if not (math.isfinite(dwell_s) and dwell_s >= 0.0):
            raise InputError(f"dwell must be >= 0 s, got {dwell_s}")
        if not (math.isfinite(min_move_s) and min_move_s > 0.0):
            raise InputError(f"minimum move duration must be > 0 s, got {min_move_s}")
        positions = np.array([w.position_m for w in waypoints], dtype=float)
        angles_deg = np.array([w.rpy_deg for w in waypoints], dtype=float)
        if positions.shape != (len(waypoints), 3) or angles_deg.shape != (len(waypoints), 3):
            raise InputError("every waypoint needs a 3-component position and rpy")
        for index, (position, angles) in enumerate(zip(positions, angles_deg), start=1):
            if not (np.all(np.isfinite(position)) and np.all(np.isfinite(angles))):
                raise InputError(f"waypoint {index}: position and rpy must be finite")
            problem = angle_problem(angles)
            if problem:
                raise InputError(f"waypoint {index}: {problem}")
        if waypoints[0].duration_s is not None:
            raise InputError(
                "waypoint 1: no move reaches the first waypoint, so it takes no duration"
            )
        given = [w.duration_s for w in waypoints[1:]]
        for index, duration in enumerate(given, start=2):
            if duration is not None and not (math.isfinite(duration) and duration > 0.0):
                raise InputError(f"waypoint {index}: move duration must be > 0 s, got {duration}")

        distances = np.linalg.norm(np.diff(positions, axis=0), axis=1)
        automatic = np.array([d is None for d in given])
        fixed = np.array([0.0 if d is None else float(d) for d in given])
        if total_duration_s is not None and move_gain_s_per_sqrt_m is not None:
            raise InputError("give either a move gain or a total duration, not both")
        if total_duration_s is not None:
            fixed_total = len(waypoints) * dwell_s + fixed.sum()
            gain = _gain_for_total(distances[automatic], fixed_total, min_move_s, total_duration_s)
        elif move_gain_s_per_sqrt_m is not None:
            if not (math.isfinite(move_gain_s_per_sqrt_m) and move_gain_s_per_sqrt_m > 0.0):
                raise InputError(f"move gain must be > 0, got {move_gain_s_per_sqrt_m}")
            gain = float(move_gain_s_per_sqrt_m)
        else:
            gain = default_move_gain_s_per_sqrt_m()
        durations = np.where(automatic, _automatic_duration(distances, gain, min_move_s), fixed)

        self._positions = positions
        self._rpy_rad = np.deg2rad(angles_deg)
        self._durations = durations
        self._dwell = float(dwell_s)
        self._gain = gain
        # Waypoint k is reached at arrival[k] and left at arrival[k] + dwell.
        self._arrivals = np.concatenate([[0.0], np.cumsum(durations + self._dwell)])
        self._move_starts = self._arrivals[:-1] + self._dwell
        self._move_starts.setflags(write=False)
        for array in (self._positions, self._rpy_rad, self._durations, self._arrivals):
            array.setflags(write=False)

    # ------------------------------------------------------------------ properties
    @property
    def positions_m(self) -> np.ndarray:
        """Waypoint positions, shape (n, 3), m."""
        return self._positions

    @property
    def rpy_rad(self) -> np.ndarray:
        """Waypoint orientations, shape (n, 3), rad."""
        return self._rpy_rad

    @property
    def move_durations_s(self) -> np.ndarray:
        """Duration of the move into waypoints 2..n, shape (n-1,), s."""
        return self._durations

    @property
    def dwell_s(self) -> float:
        """Dwell at each waypoint, s."""
        return self._dwell

    @property
    def move_gain_s_per_sqrt_m(self) -> float:
        """Gain used for the automatic move durations, s/sqrt(m)."""
        return self._gain

    @property
    def arrival_times_s(self) -> np.ndarray:
        """Time at which each waypoint is reached (it is held for ``dwell_s``), shape (n,), s."""
        return self._arrivals

    @property
    def total_duration_s(self) -> float:
        """Length of the trajectory, the final dwell included, s."""
        return float(self._arrivals[-1] + self._dwell)

    # ------------------------------------------------------------------ sampling
    def sample(self, time_s: ArrayLike) -> TrajectorySample:
        """Position, orientation and their first two derivatives at the given times.

        Parameters
        ----------
        time_s
            A time or an array of times, s. Before 0 the first waypoint is held, after
            :attr:`total_duration_s` the last one.

        Returns
        -------
        TrajectorySample
            Arrays of shape (3,) for a scalar time, (len(t), 3) for a 1-D array.
        """
        times = np.asarray(time_s, dtype=float)
        if times.ndim > 1:
            raise InputError(f"sample times must be a scalar or 1-D, got shape {times.shape}")
        if not np.all(np.isfinite(times)):
            raise InputError("sample times must be finite")
        flat = np.atleast_1d(times)
        # Index of the move under way (or just finished); -1 before the first move -> 0 at τ=0.
        move = np.searchsorted(self._move_starts, flat, side="right") - 1
        before_first = move < 0
        move = np.clip(move, 0, len(self._durations) - 1)
        duration = self._durations[move]
        tau = np.clip((flat - self._move_starts[move]) / duration, 0.0, 1.0)
        tau = np.where(before_first, 0.0, tau)
        s, ds, dds = _quintic(tau)
        # During dwells τ is clipped to 0 or 1, where ds and dds vanish: velocity is exactly 0.
        rate, curvature = ds / duration, dds / duration**2

        def blend(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            start, step = values[move], values[move + 1] - values[move]
            return (
                start + s[:, None] * step,
                rate[:, None] * step,
                curvature[:, None] * step,
            )

        position, velocity, acceleration = blend(self._positions)
        angles, angle_rates, angle_accs = blend(self._rpy_rad)
        if times.ndim == 0:
            position, velocity, acceleration = position[0], velocity[0], acceleration[0]
            angles, angle_rates, angle_accs = angles[0], angle_rates[0], angle_accs[0]
        return TrajectorySample(
            time_s=times,
            position_m=position,
            velocity_m_s=velocity,
            acceleration_m_s2=acceleration,
            rpy_rad=angles,
            rpy_rate_rad_s=angle_rates,
            rpy_acc_rad_s2=angle_accs,
        )

    def sample_times(self, step_s: float) -> np.ndarray:
        """Uniform times from 0 to :attr:`total_duration_s` (inclusive) at ``step_s``, s."""
        if not (math.isfinite(step_s) and step_s > 0.0):
            raise InputError(f"sample step must be > 0 s, got {step_s}")
        count = math.floor(self.total_duration_s / step_s + 1e-9) + 1
        return np.arange(count) * step_s

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_table4(
        cls, x_offset_m: float = NOMINAL_PLANE_X_M, **timing: float
    ) -> Trajectory:
        """The 13 points of Table 4 in world coordinates (x = x_offset_m + 0), 70 s by default.

        ``timing`` is passed to the constructor (``dwell_s``, ``min_move_s``, ...).
        """
        points = tables.trajectory_points()
        points[:, 0] += x_offset_m
        return cls([Waypoint(tuple(p)) for p in points], **timing)

    @classmethod
    def from_csv(
        cls, path: str | Path, x_offset_m: float = NOMINAL_PLANE_X_M, **timing: float
    ) -> Trajectory:
        """A trajectory from a user CSV (format in the module docstring).

        x in the file is relative to the nominal plane, like Table 4; ``x_offset_m`` (default
        0.4 m) is added. ``timing`` is passed to the constructor.

        Raises
        ------
        InputError
            One line naming the file and, where it applies, the row.
        """
        waypoints = read_waypoints_csv(path)
        shifted = [
            Waypoint(
                (w.position_m[0] + x_offset_m, w.position_m[1], w.position_m[2]),
                w.rpy_deg,
                w.duration_s,
            )
            for w in waypoints
        ]
        return cls(shifted, **timing)


def angle_problem(rpy_deg: Sequence[float] | np.ndarray) -> str | None:
    """Why roll, pitch, yaw (deg) are out of range, or None: roll and yaw within +-180 deg,
    pitch strictly within +-90 deg (at +-90 roll and yaw are not defined)."""
    roll, pitch, yaw = (float(a) for a in rpy_deg)
    for name, value in (("roll", roll), ("yaw", yaw)):
        if abs(value) > 180.0:
            return f"{name} {value:g} deg is out of range (-180 .. 180 deg)"
    if abs(pitch) >= 90.0:
        return f"pitch {pitch:g} deg is out of range (strictly between -90 and 90 deg)"
    return None


def _parse_number(text: str, where: str, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{where}: column '{column}' is not a number: {text!r}") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: column '{column}' must be finite, got {text!r}")
    return value


def read_waypoints_csv(path: str | Path) -> list[Waypoint]:
    """Parse a user waypoint CSV (format in the module docstring) without any offset.

    Raises
    ------
    InputError
        One line naming the file and, where it applies, the row (1 = first data row).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read trajectory CSV ({exc.__class__.__name__})") from None
    rows = [row for row in csv.reader(text.splitlines()) if any(cell.strip() for cell in row)]
    if not rows:
        raise InputError(f"{path}: empty trajectory CSV (need a header x,y,z and 2 rows)")
    header = [name.strip() for name in rows[0]]
    unknown = [name for name in header if name not in _KNOWN_COLUMNS]
    if unknown:
        raise InputError(
            f"{path}: unknown column '{unknown[0]}' (expected x, y, z, optional roll, pitch, "
            "yaw in deg, duration_s, point)"
        )
    duplicated = sorted({name for name in header if header.count(name) > 1})
    if duplicated:
        raise InputError(f"{path}: column '{duplicated[0]}' appears twice")
    missing = [name for name in _POSITION_COLUMNS if name not in header]
    if missing:
        raise InputError(f"{path}: missing column '{missing[0]}' (need x, y, z in m)")

    waypoints = []
    for number, row in enumerate(rows[1:], start=1):
        where = f"{path}: row {number}"
        if len(row) != len(header):
            raise InputError(f"{where}: {len(row)} fields, the header has {len(header)}")
        cells = {name: cell.strip() for name, cell in zip(header, row)}
        x, y, z = (_parse_number(cells[c], where, c) for c in _POSITION_COLUMNS)
        roll, pitch, yaw = (
            _parse_number(cells[c], where, c) if c in cells else 0.0 for c in _ANGLE_COLUMNS
        )
        position, angles = (x, y, z), (roll, pitch, yaw)
        problem = angle_problem(angles)
        if problem:
            raise InputError(f"{where}: {problem}")
        duration_text = cells.get(_DURATION_COLUMN, "")
        duration = None
        if duration_text:
            if number == 1:
                raise InputError(
                    f"{where}: duration_s must be empty on the first row (no move reaches it)"
                )
            duration = _parse_number(duration_text, where, _DURATION_COLUMN)
            if duration <= 0.0:
                raise InputError(f"{where}: duration_s must be > 0 s, got {duration_text}")
        waypoints.append(Waypoint(position, angles, duration))
    if len(waypoints) < 2:
        raise InputError(f"{path}: need at least 2 waypoints, got {len(waypoints)}")
    return waypoints
