"""Robot files: a cable robot described in TOML (docs/robots.md), read into a :class:`CableRobot`.

A robot file holds ``name``, optional ``description`` and ``source`` (where the numbers come
from), and the tables ``[frame]`` (the anchors), ``[platform]`` (mass, inertia, centre of mass,
attachments, home pose), ``[cable]`` and ``[tension]``; :data:`KEYS` lists every key with its unit.
Reading one checks it completely before anything runs, and every problem is one
:class:`~cablerobots.errors.InputError` line naming the file and the key (exit code 3):

* the file: not TOML, a missing or unknown key, a value of the wrong type, NaN or infinite;
* the robot: anchors and attachments of different counts, two anchors at the same point, mass
  <= 0, an inertia that is not symmetric, not positive definite or not that of a rigid body,
  tension min >= max, a non-positive cable diameter or Young's modulus;
* the home pose: an attachment on its anchor (a cable of zero length), a structure matrix of
  rank < 6 (the message names the motion the cables do not constrain), or a pose that no tensions
  within the bounds hold (the message names the cable that limits it).

The robots bundled with the package are the files in ``cablerobots/data/robots``
(:func:`bundled_robots`); ``cablerobots robot list`` lists them.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from cablerobots.errors import InputError
from cablerobots.robot.cable_robot import CABLE_DEFAULTS, CableProperties, CableRobot
from cablerobots.robot.geometry import rotation_from_rpy_deg
from cablerobots.robot.kinematics import inverse_kinematics
from cablerobots.robot.tension import solve_tensions
from cablerobots.robot.trajectory import angle_problem
from cablerobots.robot.workspace import static_wrenches
from cablerobots.robot.wrench_sets import capacity_margins
from cablerobots.stiffness import NAMES as STIFFNESS_RULES
from cablerobots.stiffness import StiffnessRule

_PACKAGE = "cablerobots"
_ROBOTS_DIR = ("data", "robots")
#: Structure-matrix rank of a spatial platform.
WRENCH_DIMENSION = 6

# Two anchors closer than this are one point; an attachment closer than this to its anchor puts a
# cable of (almost) zero length at home, m.
_SAME_POINT_M = 1e-6
# Singular values of the (force, moment/1 m) structure matrix below this, relative to the largest,
# count as zero.
_RANK_RTOL = 1e-9
# Relative asymmetry of the inertia tolerated (rounding of a transcription).
_SYMMETRY_RTOL = 1e-9


@dataclass(frozen=True)
class Key:
    """One key of a robot file: its table ('' for the top level), name, unit, whether it is
    required and its meaning (docs/robots.md lists the same)."""

    table: str
    name: str
    unit: str
    required: bool
    meaning: str

    @property
    def label(self) -> str:
        return f"[{self.table}] {self.name}" if self.table else self.name


KEYS: tuple[Key, ...] = (
    Key("", "name", "", True, "the robot's name"),
    Key("", "description", "", False, "one line shown by `cablerobots robot list`"),
    Key("", "source", "", False, "where the numbers come from (paper, table, model file)"),
    Key("frame", "anchors", "m", True, "pulley exit points [[x, y, z], ...], world frame (z up), one per cable"),
    Key("platform", "mass", "kg", True, "platform mass, > 0"),
    Key("platform", "inertia", "kg m2", True,
        "[[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]] about the centre of mass, platform axes"),
    Key("platform", "center_of_mass", "m", False, "[x, y, z] in the platform frame (default the origin)"),
    Key("platform", "attachments", "m", True, "[[x, y, z], ...] in the platform frame, in the order of the anchors"),
    Key("platform", "home", "m, deg", True,
        "[x, y, z, roll, pitch, yaw]: the start pose of the platform frame's origin, world frame"),
    Key("cable", "nElm", "", False, "elements per cable (default 5)"),
    Key("cable", "mSpec", "kg/m", False, "specific mass (default 0.012)"),
    Key("cable", "diam", "m", False, "diameter (default 0.005)"),
    Key("cable", "E", "Pa", False, "Young's modulus (default 125e9)"),
    Key("cable", "dAxial", "N s/m", False, "axial damping (default 10)"),
    Key("cable", "cRot", "N m/rad", False, "bending stiffness (default 1.4652)"),
    Key("cable", "dRot", "N m s/rad", False, "bending damping (default 0.01)"),
    Key("cable", "stiffnessRule", "", False, "\"paper\" (eq. 8, default) or \"series\""),
    Key("tension", "min", "N", True, "lowest tension a cable may carry, >= 0"),
    Key("tension", "max", "N", True, "highest tension a cable may carry, > min"),
)
_TABLES = ("frame", "platform", "cable", "tension")
# [cable] keys -> CableProperties fields; each takes a number or one number per cable
_CABLE_FIELDS = {"mSpec": "m_spec_kg_m", "diam": "diameter_m", "E": "youngs_modulus_pa",
                 "dAxial": "d_axial_n_s_m", "cRot": "c_rot_n_m_rad", "dRot": "d_rot_n_m_s_rad"}


# --------------------------------------------------------------------------------------
# bundled robots
# --------------------------------------------------------------------------------------
def _robots_folder():
    return resources.files(_PACKAGE).joinpath(*_ROBOTS_DIR)


def bundled_robots() -> list[str]:
    """Names of the robots that come with the package (their files' stems), sorted."""
    return sorted(p.name[:-5] for p in _robots_folder().iterdir() if p.name.endswith(".toml"))


def bundled_robot_text(name: str) -> str:
    """The TOML text of a bundled robot, as shipped."""
    if name not in bundled_robots():
        raise InputError(f"no bundled robot {name!r} (bundled: {', '.join(bundled_robots())}; "
                         "or give a robot file)")
    return _robots_folder().joinpath(f"{name}.toml").read_text(encoding="utf-8")


def bundled_trajectory(name: str) -> Path | None:
    """The example trajectory CSV of a bundled robot (``NAME_trajectory.csv``), if it has one."""
    path = _robots_folder().joinpath(f"{name}_trajectory.csv")
    return Path(str(path)) if path.is_file() else None


def robot_text(name_or_file: str | Path) -> tuple[str, str]:
    """(text, where) of a robot given as a file path or a bundled name: an existing file wins."""
    path = Path(name_or_file)
    if path.suffix == ".toml" or path.exists():
        try:
            return path.read_text(encoding="utf-8"), str(path)
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"{path}: cannot read the robot file ({exc.__class__.__name__}: "
                             f"{getattr(exc, 'strerror', None) or exc})") from None
    name = str(name_or_file)
    return bundled_robot_text(name), f"robot {name}"


def read_robot(name_or_file: str | Path) -> CableRobot:
    """The robot of a robot file or a bundled name, checked completely (module docstring)."""
    text, where = robot_text(name_or_file)
    return parse_robot(text, where)


@lru_cache(maxsize=1)
def cablar() -> CableRobot:
    """CABLAR, the robot of the paper (Tables 1 and 2 and the assumed platform), from its file."""
    return read_robot("CABLAR")


# --------------------------------------------------------------------------------------
# parsing
# --------------------------------------------------------------------------------------
def parse_robot(text: str, where: str = "robot file") -> CableRobot:
    """A :class:`CableRobot` from the TOML ``text``; ``where`` names it in errors."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{where}: not a valid TOML file: {exc}") from None
    _check_keys(data, where)
    reader = _Reader(data, where)
    anchors = reader.points("frame", "anchors")
    attachments = reader.points("platform", "attachments")
    if len(anchors) != len(attachments):
        raise InputError(f"{where}: {len(anchors)} anchors but {len(attachments)} attachments "
                         "([frame] anchors and [platform] attachments need one row per cable, in the same order)")
    n = len(anchors)
    mass = reader.number("platform", "mass")
    if mass <= 0.0:
        raise InputError(f"{where}: [platform] mass must be > 0 kg, got {mass:g}")
    inertia = reader.matrix("platform", "inertia")
    _check_inertia(inertia, where)
    home = reader.vector("platform", "home", 6)
    problem = angle_problem(home[3:])
    if problem:
        raise InputError(f"{where}: [platform] home: {problem}")
    low, high = reader.number("tension", "min"), reader.number("tension", "max")
    if low < 0.0 or low >= high:
        raise InputError(f"{where}: [tension] needs 0 <= min < max, got min {low:g} N, max {high:g} N")
    cable = _cable_properties(reader, n, where)
    _check_distinct_anchors(anchors, where)
    try:
        robot = CableRobot(
            name=reader.text("", "name"), anchors_m=anchors, attachments_m=attachments, mass_kg=mass,
            inertia_kg_m2=inertia, centre_of_mass_m=reader.vector("platform", "center_of_mass", 3, (0.0, 0.0, 0.0)),
            home_position_m=home[:3], home_rpy_deg=home[3:], cable=cable, tension_min_n=low, tension_max_n=high,
            source=reader.text("", "source", ""))
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    check_home(robot, where)
    return robot


def _check_keys(data: dict, where: str) -> None:
    known = {(k.table, k.name) for k in KEYS}
    for name, value in data.items():
        if name in _TABLES:
            if not isinstance(value, dict):
                raise InputError(f"{where}: [{name}] must be a table")
            for key in value:
                if (name, key) not in known:
                    names = ", ".join(k.name for k in KEYS if k.table == name)
                    raise InputError(f"{where}: unknown key [{name}] {key} (known: {names})")
        elif ("", name) not in known:
            top = ", ".join(k.label for k in KEYS if not k.table)
            raise InputError(f"{where}: unknown key {name!r} (known: {top}, "
                             f"tables {', '.join(f'[{t}]' for t in _TABLES)})")
    for key in KEYS:
        table = data.get(key.table, {}) if key.table else data
        if key.required and key.name not in table:
            unit = f" ({key.unit})" if key.unit else ""
            raise InputError(f"{where}: missing key {key.label}{unit}: {key.meaning}")


class _Reader:
    """Typed access to the values of a parsed robot file; every error names the key."""

    def __init__(self, data: dict, where: str) -> None:
        self.data, self.where = data, where

    def _value(self, table: str, name: str, default=None):
        source = self.data.get(table, {}) if table else self.data
        return source.get(name, default)

    def _fail(self, table: str, name: str, why: str) -> InputError:
        label = f"[{table}] {name}" if table else name
        return InputError(f"{self.where}: {label}: {why}")

    def _as_number(self, value, table: str, name: str, what: str = "") -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self._fail(table, name, f"{what}{value!r} is not a number")
        if not math.isfinite(value):
            raise self._fail(table, name, f"{what}{value!r} is not a finite number")
        return float(value)

    def number(self, table: str, name: str, default: float | None = None) -> float:
        value = self._value(table, name, default)
        return self._as_number(value, table, name)

    def text(self, table: str, name: str, default: str | None = None) -> str:
        value = self._value(table, name, default)
        if not isinstance(value, str) or (default is None and not value.strip()):
            raise self._fail(table, name, f"must be a non-empty string, got {value!r}")
        return value

    def vector(self, table: str, name: str, size: int, default=None) -> np.ndarray:
        value = self._value(table, name, default)
        if not isinstance(value, (list, tuple)) or len(value) != size:
            raise self._fail(table, name, f"must be a list of {size} numbers, got {value!r}")
        return np.array([self._as_number(v, table, name, f"entry {k + 1}: ") for k, v in enumerate(value)])

    def points(self, table: str, name: str) -> np.ndarray:
        value = self._value(table, name)
        if not isinstance(value, list) or not value:
            raise self._fail(table, name, "must be a list of [x, y, z] rows, one per cable")
        rows = []
        for k, row in enumerate(value, start=1):
            if not isinstance(row, list) or len(row) != 3:
                raise self._fail(table, name, f"row {k} must be [x, y, z], got {row!r}")
            rows.append([self._as_number(v, table, name, f"row {k}: ") for v in row])
        return np.array(rows)

    def matrix(self, table: str, name: str) -> np.ndarray:
        value = self._value(table, name)
        rows_of_3 = isinstance(value, list) and all(isinstance(r, list) and len(r) == 3 for r in value)
        if not (rows_of_3 and len(value) == 3):
            raise self._fail(table, name, f"must be a 3 x 3 matrix [[..], [..], [..]], got {value!r}")
        return np.array([[self._as_number(v, table, name, f"row {i + 1}: ") for v in row]
                         for i, row in enumerate(value)])

    def per_cable(self, name: str, n: int, default: float) -> np.ndarray:
        value = self._value("cable", name, default)
        if isinstance(value, list):
            if len(value) != n:
                raise self._fail("cable", name, f"needs one number for all cables or {n} numbers, got {len(value)}")
            return np.array([self._as_number(v, "cable", name, f"cable {k + 1}: ") for k, v in enumerate(value)])
        return np.array(self._as_number(value, "cable", name))


def _check_inertia(inertia: np.ndarray, where: str) -> None:
    scale = float(np.max(np.abs(inertia))) or 1.0
    asymmetry = np.abs(inertia - inertia.T)
    if np.max(asymmetry) > _SYMMETRY_RTOL * scale:
        i, j = np.unravel_index(int(np.argmax(asymmetry)), inertia.shape)
        raise InputError(f"{where}: [platform] inertia is not symmetric: entry ({i + 1}, {j + 1}) is "
                         f"{inertia[i, j]:g}, entry ({j + 1}, {i + 1}) is {inertia[j, i]:g} kg m2")
    principal = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
    if principal[0] <= 0.0:
        raise InputError(f"{where}: [platform] inertia is not positive definite (principal moments "
                         f"{', '.join(f'{p:.4g}' for p in principal)} kg m2)")
    # a rigid body's principal moments obey the triangle inequality I1 + I2 >= I3
    if principal[0] + principal[1] < principal[2] * (1.0 - 1e-9):
        raise InputError(f"{where}: [platform] inertia is not that of a rigid body: its principal moments "
                         f"{', '.join(f'{p:.4g}' for p in principal)} kg m2 break I1 + I2 >= I3")


def _cable_properties(reader: _Reader, n: int, where: str) -> CableProperties:
    n_elm = reader._value("cable", "nElm", 5)
    if isinstance(n_elm, bool) or not isinstance(n_elm, int) or n_elm < 1:
        raise InputError(f"{where}: [cable] nElm must be an integer of at least 1, got {n_elm!r}")
    rule = reader._value("cable", "stiffnessRule", StiffnessRule.paper.name)
    if rule not in STIFFNESS_RULES:
        raise InputError(f"{where}: [cable] stiffnessRule must be one of {', '.join(STIFFNESS_RULES)}, got {rule!r}")
    values = {field: reader.per_cable(key, n, CABLE_DEFAULTS[field]) for key, field in _CABLE_FIELDS.items()}
    try:
        return CableProperties(n, n_elm=n_elm, stiffness_rule=StiffnessRule.of(rule), **values)
    except InputError as exc:
        key = next((k for k, f in _CABLE_FIELDS.items() if f in str(exc)), "")
        raise InputError(f"{where}: [cable] {key or 'properties'}: {exc}") from None


def _check_distinct_anchors(anchors: np.ndarray, where: str) -> None:
    gaps = np.linalg.norm(anchors[:, None, :] - anchors[None, :, :], axis=-1)
    gaps[np.tril_indices(len(anchors))] = np.inf
    i, j = np.unravel_index(int(np.argmin(gaps)), gaps.shape)
    if gaps[i, j] < _SAME_POINT_M:
        x, y, z = anchors[i]
        raise InputError(f"{where}: anchors {i + 1} and {j + 1} are the same point ({x:g}, {y:g}, {z:g}) m: "
                         "each cable needs its own pulley exit")


# --------------------------------------------------------------------------------------
# the home pose
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class HomeCheck:
    """The statics of a robot at its home pose (:func:`check_home`).

    Attributes
    ----------
    structure_matrix
        A at home, (6, n).
    rank
        Its rank (6 for a robot that passed).
    capacity_margin_n
        Capacity margin of the platform's weight in the available wrench set, N (> 0: held).
    limiting_cable
        0-based index of the cable that limits the margin.
    limiting_upper
        Whether that cable's upper bound (else its lower bound) limits.
    tensions_n
        The tensions that hold the platform at home: the QP closest to the tension floor, (n,), N.
    """

    structure_matrix: np.ndarray
    rank: int
    capacity_margin_n: float
    limiting_cable: int
    limiting_upper: bool
    tensions_n: np.ndarray


_DIRECTIONS = ("x", "y", "z")


def _motion_text(twist: np.ndarray) -> str:
    """Words for a unit twist [translation; rotation] the cables leave free."""
    translation, rotation = twist[:3], twist[3:]
    vector = translation if np.linalg.norm(translation) >= np.linalg.norm(rotation) else rotation
    vector = vector / np.linalg.norm(vector)
    axis = int(np.argmax(np.abs(vector)))
    along = (f"{_DIRECTIONS[axis]}" if abs(vector[axis]) > 0.999
             else "(" + ", ".join(f"{v:.2f}" for v in vector) + ")")
    if vector is translation:
        return f"translation along {along}"
    return f"rotation about {along}"


def _extreme_tension(a: np.ndarray, wrench: np.ndarray, low: float | None, high: float | None,
                     minimise_the_largest: bool) -> np.ndarray | None:
    """Tensions T with A T = wrench and one bound kept that make the other extreme as mild as possible:
    the smallest largest tension with T >= low, or the largest smallest tension with T <= high (an LP in
    T and the extreme t). None when no tensions within the kept bound balance the wrench."""
    from scipy.optimize import linprog  # only for a robot file that fails; scipy.optimize costs ~0.3 s to import

    n = a.shape[1]
    cost = np.zeros(n + 1)
    cost[-1] = 1.0 if minimise_the_largest else -1.0
    sign = 1.0 if minimise_the_largest else -1.0
    extreme = np.hstack([sign * np.eye(n), -sign * np.ones((n, 1))])  # T_i <= t, or T_i >= t
    bounds = [(low, None)] * n + [(None, None)] if minimise_the_largest else [(None, high)] * n + [(None, None)]
    result = linprog(cost, A_ub=extreme, b_ub=np.zeros(n), A_eq=np.hstack([a, np.zeros((6, 1))]), b_eq=wrench,
                     bounds=bounds, method="highs")
    return result.x[:n] if result.status == 0 else None


def _limiting_text(robot: CableRobot, a: np.ndarray, wrench: np.ndarray) -> str:
    """Which cable limits a pose that no tensions within the bounds hold, and by how much: the cable
    that needs the most tension when only the floor is kept, else the one that must go lowest when
    only the ceiling is kept."""
    low, high = robot.tension_min_n, robot.tension_max_n
    tensions = _extreme_tension(a, wrench, low, None, minimise_the_largest=True)
    if tensions is not None:
        cable = int(np.argmax(tensions))
        return (f"cable {cable + 1} limits it (it would need at least {tensions[cable]:.4g} N, more than "
                f"{high:g} N)")
    tensions = _extreme_tension(a, wrench, None, high, minimise_the_largest=False)
    if tensions is not None:
        cable = int(np.argmin(tensions))
        return f"cable {cable + 1} limits it (it would have to go down to {tensions[cable]:.4g} N, below {low:g} N)"
    return "no tensions at all balance the platform's weight there (it lies outside the cables' reach)"


def check_home(robot: CableRobot, where: str | None = None) -> HomeCheck:
    """Check that ``robot`` can hold its platform at home: no cable of zero length, a structure
    matrix of rank 6, and tensions within the bounds that balance the weight. Raises a one-line
    InputError naming the problem (module docstring)."""
    where = where or f"robot {robot.name}"
    position, rpy = robot.home_position_m, robot.home_rpy_rad
    rotation = rotation_from_rpy_deg(robot.home_rpy_deg)
    cables = robot.anchors_m - (position + robot.attachments_m @ rotation.T)
    lengths = np.linalg.norm(cables, axis=1)
    short = int(np.argmin(lengths))
    if lengths[short] < _SAME_POINT_M:
        raise InputError(f"{where}: at home ([platform] home) attachment {short + 1} lies on anchor {short + 1}: "
                         "cable {0} would have zero length".format(short + 1))
    a = inverse_kinematics(position, rpy, robot).structure_matrix
    singular, vectors = np.linalg.svd(a.T)[1:]
    rank = int(np.sum(singular > _RANK_RTOL * singular[0]))
    if rank < WRENCH_DIMENSION:
        free = vectors[-1]  # a twist with A^T t = 0: no cable changes length to first order
        raise InputError(f"{where}: the structure matrix at home has rank {rank} < {WRENCH_DIMENSION}: the cables do "
                         f"not constrain a {_motion_text(free)} of the platform (a singular pose or geometry)")
    wrench = static_wrenches(robot.mass_kg, rotation[None], robot.gravity_m_s2, robot.centre_of_mass_m)[0]
    margin = capacity_margins(a[None], wrench, robot.tension_min_n, robot.tension_max_n)
    value, cable, upper = float(margin.margin[0]), int(margin.limiting_cable[0]), bool(margin.upper_bound[0])
    if value < 0.0:
        raise InputError(f"{where}: no tensions within [{robot.tension_min_n:g}, {robot.tension_max_n:g}] N hold the "
                         f"platform at home (capacity margin {value:.3g} N): {_limiting_text(robot, a, wrench)}")
    tensions = solve_tensions(position, rpy, robot).tensions_n
    return HomeCheck(a, rank, value, cable, upper, tensions)
