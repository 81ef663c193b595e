"""The robot type of the numpy modules: any cable robot with a rigid platform.

A :class:`CableRobot` holds what ``Robots.CableRobot`` of the Modelica library takes as
parameters, in SI units, as read-only arrays:

* the anchors (pulley exit points) a_i in the world frame, (n, 3), m, and the attachment points
  b_i in the platform frame, (n, 3), m, in the same order (cable i runs from r + R·b_i to a_i);
* the platform's mass (kg), its inertia about the centre of mass in platform axes (3, 3), kg·m2,
  and the centre of mass c in the platform frame, m;
* the home pose (the start pose of a run): the platform frame's origin r (world frame, m) and
  roll, pitch, yaw (deg, R = Rz(yaw)·Ry(pitch)·Rx(roll));
* the cables (:class:`CableProperties`, one value per cable) and the tension bounds, N.

Frames (as everywhere in the package, :mod:`cablerobots.robot.geometry`): world frame with z up
and gravity (0, 0, -9.81) m/s2; a pose is the position r of the platform frame's origin and its
orientation, which need not be the centre of mass.

Robots are read from robot files (TOML, :mod:`cablerobots.robot.robot_file`); the bundled
CABLAR robot (:func:`cablerobots.robot.robot_file.cablar`) carries the paper's Tables 1 and 2.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from cablerobots.errors import InputError
from cablerobots.robot.geometry import GRAVITY_M_S2
from cablerobots.stiffness import StiffnessRule


def _frozen(values: ArrayLike, shape: tuple[int, ...], name: str) -> np.ndarray:
    """A read-only float copy of ``values`` with the given shape, or InputError."""
    array = np.array(values, dtype=float)
    if array.shape != shape:
        raise InputError(f"{name} must have shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"{name} contains non-finite values")
    array.setflags(write=False)
    return array


def _per_cable(values: ArrayLike, n: int, name: str) -> np.ndarray:
    """One value per cable: a number (the same for every cable) or n numbers, read-only."""
    array = np.array(values, dtype=float)
    if array.ndim == 0:
        array = np.full(n, float(array))
    return _frozen(array, (n,), name)


# The cable values of a robot file that leaves them out (per cable, the same for every cable).
CABLE_DEFAULTS: dict[str, float] = {"m_spec_kg_m": 0.012, "diameter_m": 0.005, "youngs_modulus_pa": 125e9,
                                    "d_axial_n_s_m": 10.0, "c_rot_n_m_rad": 1.4652, "d_rot_n_m_s_rad": 0.01}


@dataclass(frozen=True)
class CableProperties:
    """The cables of a robot (``[cable]`` of a robot file), one value per cable.

    Attributes
    ----------
    n_elm
        Elements per cable (structural: an FMU per value).
    stiffness_rule
        How the cable's stiffness is shared among its springs (:mod:`cablerobots.stiffness`).
    m_spec_kg_m, diameter_m, youngs_modulus_pa, d_axial_n_s_m, c_rot_n_m_rad, d_rot_n_m_s_rad
        Specific mass (kg/m), diameter (m), Young's modulus (Pa), axial damping (N·s/m), bending
        stiffness (N·m/rad) and bending damping (N·m·s/rad), shape (n,) each (a number is given
        to every cable).
    """

    n_cables: int
    n_elm: int = 5
    stiffness_rule: StiffnessRule = StiffnessRule.paper
    # given as numbers or n numbers, stored as read-only (n,) arrays (__post_init__)
    m_spec_kg_m: np.ndarray = field(default_factory=lambda: np.array(CABLE_DEFAULTS["m_spec_kg_m"]))
    diameter_m: np.ndarray = field(default_factory=lambda: np.array(CABLE_DEFAULTS["diameter_m"]))
    youngs_modulus_pa: np.ndarray = field(default_factory=lambda: np.array(CABLE_DEFAULTS["youngs_modulus_pa"]))
    d_axial_n_s_m: np.ndarray = field(default_factory=lambda: np.array(CABLE_DEFAULTS["d_axial_n_s_m"]))
    c_rot_n_m_rad: np.ndarray = field(default_factory=lambda: np.array(CABLE_DEFAULTS["c_rot_n_m_rad"]))
    d_rot_n_m_s_rad: np.ndarray = field(default_factory=lambda: np.array(CABLE_DEFAULTS["d_rot_n_m_s_rad"]))

    def __post_init__(self) -> None:
        n = self.n_cables
        for name in ("m_spec_kg_m", "diameter_m", "youngs_modulus_pa", "d_axial_n_s_m", "c_rot_n_m_rad",
                     "d_rot_n_m_s_rad"):
            object.__setattr__(self, name, _per_cable(getattr(self, name), n, name))
        object.__setattr__(self, "stiffness_rule", StiffnessRule.of(self.stiffness_rule))
        for name in ("m_spec_kg_m", "d_axial_n_s_m", "c_rot_n_m_rad", "d_rot_n_m_s_rad"):
            if np.any(getattr(self, name) < 0.0):
                raise InputError(f"cable {name} must not be negative")
        for name in ("diameter_m", "youngs_modulus_pa"):
            if np.any(getattr(self, name) <= 0.0):
                raise InputError(f"cable {name} must be positive")

    @property
    def area_m2(self) -> np.ndarray:
        """Cross-sections pi·d²/4, (n,), m2."""
        return np.pi * self.diameter_m**2 / 4.0

    @property
    def axial_rigidity_n(self) -> np.ndarray:
        """E·A of every cable, (n,), N."""
        return self.youngs_modulus_pa * self.area_m2


@dataclass(frozen=True)
class CableRobot:
    """A cable robot with a rigid platform (module docstring). Arrays are stored read-only.

    Attributes
    ----------
    name
        The robot's name (``name`` of its file).
    anchors_m
        a_i, world frame, (n, 3), m.
    attachments_m
        b_i, platform frame, (n, 3), m.
    mass_kg
        Platform mass, > 0.
    inertia_kg_m2
        Inertia about the centre of mass, platform axes, (3, 3), symmetric positive definite.
    centre_of_mass_m
        Centre of mass in the platform frame, (3,), m.
    home_position_m, home_rpy_deg
        The start pose: the platform frame's origin (world frame, m) and roll, pitch, yaw (deg).
    cable
        :class:`CableProperties` of the n cables (``CableProperties(n)``: the defaults).
    tension_min_n, tension_max_n
        Tension bounds, N, 0 <= min < max.
    gravity_m_s2
        Gravitational acceleration, world frame (z up).
    source
        Where the numbers come from (free text, ``source`` of the file).
    """

    # the arrays may be given as any array-like; they are stored as read-only float arrays (__post_init__)
    name: str
    anchors_m: np.ndarray
    attachments_m: np.ndarray
    mass_kg: float
    inertia_kg_m2: np.ndarray
    cable: CableProperties
    centre_of_mass_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    home_position_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    home_rpy_deg: np.ndarray = field(default_factory=lambda: np.zeros(3))
    tension_min_n: float = 6.0
    tension_max_n: float = 500.0
    gravity_m_s2: np.ndarray = field(default_factory=lambda: np.array(GRAVITY_M_S2))
    source: str = ""

    def __post_init__(self) -> None:
        anchors = np.asarray(self.anchors_m, dtype=float)
        if anchors.ndim != 2 or anchors.shape[1] != 3 or anchors.shape[0] < 1:
            raise InputError(f"anchors must have shape (n, 3), got {anchors.shape}")
        n = anchors.shape[0]
        # frozen dataclass: the normalised fields are stored with object.__setattr__
        set_field = object.__setattr__
        set_field(self, "anchors_m", _frozen(anchors, (n, 3), "anchors"))
        set_field(self, "attachments_m", _frozen(self.attachments_m, (n, 3), "attachments"))
        if not (np.isfinite(self.mass_kg) and self.mass_kg > 0.0):
            raise InputError(f"platform mass must be positive, got {self.mass_kg} kg")
        set_field(self, "mass_kg", float(self.mass_kg))
        set_field(self, "inertia_kg_m2", _frozen(self.inertia_kg_m2, (3, 3), "platform inertia"))
        for name in ("centre_of_mass_m", "home_position_m", "home_rpy_deg", "gravity_m_s2"):
            set_field(self, name, _frozen(getattr(self, name), (3,), name))
        if self.cable.n_cables != n:
            raise InputError(f"cable properties for {self.cable.n_cables} cables, the robot has {n}")
        low, high = float(self.tension_min_n), float(self.tension_max_n)
        if not (np.isfinite(low) and np.isfinite(high) and 0.0 <= low < high):
            raise InputError(f"tension bounds must satisfy 0 <= min < max, got min {low:g} N, max {high:g} N")
        set_field(self, "tension_min_n", low)
        set_field(self, "tension_max_n", high)

    @property
    def n_cables(self) -> int:
        """Number of cables n."""
        return int(self.anchors_m.shape[0])

    @property
    def weight_n(self) -> np.ndarray:
        """Gravity force on the platform, m·g, world frame, N."""
        return self.mass_kg * self.gravity_m_s2

    @property
    def home_rpy_rad(self) -> np.ndarray:
        """The home orientation in rad."""
        return np.deg2rad(self.home_rpy_deg)

    @property
    def attachment_extents_m(self) -> np.ndarray:
        """Extents (max - min) of the attachment points along x, y, z of the platform frame, m."""
        return self.attachments_m.max(axis=0) - self.attachments_m.min(axis=0)


def robot_or_cablar(robot: CableRobot | None) -> CableRobot:
    """``robot``, or CABLAR from its bundled robot file when None (the default of the numpy modules)."""
    if robot is not None:
        return robot
    # robot_file checks what it reads with the kinematics, which default to CABLAR: imported here
    from cablerobots.robot.robot_file import cablar

    return cablar()
