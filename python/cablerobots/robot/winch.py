"""Feed-forward winch commands that compensate the elastic stretch of the cables.

The cable model of Othman et al. 2018 (Section 3) is a chain of nElm elementary elements,
each with an axial spring, plus one more parallel spring: nElm + 1 springs in series.

Stiffness rules
---------------
The stiffness rule (:mod:`cablerobots.stiffness`, ``paper`` or ``series``) makes the whole cable
k_eff(l) = factor·E·A/l with factor = :func:`~cablerobots.stiffness.stiffness_factor`
(1/(nElm + 1)² for ``paper``, 1 for ``series``), where l is the commanded (unstretched) length.

Compensation
------------
Under tension T a cable of unstretched length l reaches L = l + T/k_eff(l)
= l·(1 + T/(factor·E·A)). To have the geometric length L of the inverse kinematics, the winch
must therefore command

    l = L / (1 + T/(factor·E·A)).

Neglected (the cable is treated as a straight elastic line):

* Sag. A sagging cable needs more length than its chord: about w²·s³·cos²θ/(24·T²) for span
  s, inclination θ and weight per length w = ρ·A·g ≈ 0.19 N/m (Table 3). At the 6 N floor a
  horizontal 5 m span needs ~5 mm more (10 cm mid-span sag); at 70 N under 0.05 mm. So the
  slack-side cables of CABLAR are commanded a few mm short; the taut ones are not affected.
* Pulley geometry (the cable leaves from the fixed point bB_i, no wrap-around).
* Cable mass and damping in the force balance of the platform.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from cablerobots.errors import InputError
from cablerobots.robot.cable_robot import CableRobot, robot_or_cablar
from cablerobots.robot.geometry import (
    angular_acceleration_from_rpy_rates,
    angular_velocity_from_rpy_rates,
)
from cablerobots.robot.kinematics import _short_cable_message, inverse_kinematics_many, short_cable
from cablerobots.robot.tension import _robot_bounds, required_wrenches, solve_tensions_many
from cablerobots.robot.tension_methods import as_tension_method, distribute_many
from cablerobots.robot.trajectory import Trajectory
from cablerobots.stiffness import StiffnessRule, stiffness_factor


def _axial_rigidity(
    youngs_modulus_pa: ArrayLike, area_m2: ArrayLike, nelm: int, rule: StiffnessRule | str
) -> float | np.ndarray:
    """factor·E·A, N (a number, or one per cable for per-cable E and A)."""
    modulus, area = np.asarray(youngs_modulus_pa, dtype=float), np.asarray(area_m2, dtype=float)
    if not (np.all(np.isfinite(modulus)) and np.all(modulus > 0.0)):
        raise InputError(f"Young's modulus must be > 0 Pa, got {modulus}")
    if not (np.all(np.isfinite(area)) and np.all(area > 0.0)):
        raise InputError(f"cable cross-section must be > 0 m2, got {area}")
    return stiffness_factor(nelm, rule) * modulus * area


def _lengths_and_tensions(
    lengths_m: ArrayLike, tensions_n: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    lengths = np.asarray(lengths_m, dtype=float)
    tensions = np.asarray(tensions_n, dtype=float)
    if not (np.all(np.isfinite(lengths)) and np.all(lengths > 0.0)):
        raise InputError("cable lengths must be finite and > 0 m")
    if not (np.all(np.isfinite(tensions)) and np.all(tensions >= 0.0)):
        raise InputError("cable tensions must be finite and >= 0 N (a cable cannot push)")
    lengths, tensions = np.broadcast_arrays(lengths, tensions)
    return lengths, tensions


def effective_stiffness(
    commanded_length_m: ArrayLike,
    youngs_modulus_pa: ArrayLike,
    area_m2: ArrayLike,
    nelm: int,
    rule: StiffnessRule | str = StiffnessRule.paper,
) -> np.ndarray:
    """Static axial stiffness k_eff(l) = factor·E·A/l of the modelled cable, N/m."""
    lengths = np.asarray(commanded_length_m, dtype=float)
    if not (np.all(np.isfinite(lengths)) and np.all(lengths > 0.0)):
        raise InputError("cable lengths must be finite and > 0 m")
    return _axial_rigidity(youngs_modulus_pa, area_m2, nelm, rule) / lengths


def commanded_lengths(
    geometric_length_m: ArrayLike,
    tension_n: ArrayLike,
    youngs_modulus_pa: ArrayLike,
    area_m2: ArrayLike,
    nelm: int,
    rule: StiffnessRule | str = StiffnessRule.paper,
) -> np.ndarray:
    """Unstretched lengths l that stretch to L under T: l = L/(1 + T/(factor·E·A)).

    Parameters
    ----------
    geometric_length_m
        L from the inverse kinematics, m (any shape).
    tension_n
        T, N, >= 0 (broadcast against L).
    youngs_modulus_pa, area_m2
        E (Pa) and A (m2) of the cable (Table 3: 109-132 GPa, 19.635e-6 m2), numbers or one per
        cable (broadcast against the last axis of L).
    nelm
        Number of cable elements, >= 1.
    rule
        ``"paper"`` (factor 1/(nelm+1)²) or ``"series"`` (factor 1).

    Returns
    -------
    numpy.ndarray
        l, m, the broadcast shape of L and T.
    """
    lengths, tensions = _lengths_and_tensions(geometric_length_m, tension_n)
    rigidity = _axial_rigidity(youngs_modulus_pa, area_m2, nelm, rule)
    return lengths / (1.0 + tensions / rigidity)


def stretched_lengths(
    commanded_length_m: ArrayLike,
    tension_n: ArrayLike,
    youngs_modulus_pa: ArrayLike,
    area_m2: ArrayLike,
    nelm: int,
    rule: StiffnessRule | str = StiffnessRule.paper,
) -> np.ndarray:
    """Length L = l + T/k_eff(l) reached by a cable of unstretched length l under T, m.

    The inverse of :func:`commanded_lengths`.
    """
    lengths, tensions = _lengths_and_tensions(commanded_length_m, tension_n)
    stiffness = effective_stiffness(lengths, youngs_modulus_pa, area_m2, nelm, rule)
    return lengths + tensions / stiffness


@dataclass(frozen=True)
class WinchCommands:
    """Feed-forward commands along a trajectory (m sample times, n cables).

    Attributes
    ----------
    time_s
        Sample times, shape (m,), s.
    geometric_lengths_m
        L from the inverse kinematics, shape (m, n), m.
    tensions_n
        Tension distribution, shape (m, n), N.
    commanded_lengths_m
        Unstretched lengths to command, shape (m, n), m.
    """

    time_s: np.ndarray
    geometric_lengths_m: np.ndarray
    tensions_n: np.ndarray
    commanded_lengths_m: np.ndarray

    @property
    def stretch_m(self) -> np.ndarray:
        """L - l, the elastic stretch being compensated, shape (m, n), m."""
        return self.geometric_lengths_m - self.commanded_lengths_m


def feedforward_commands(
    trajectory: Trajectory,
    time_s: ArrayLike,
    robot: CableRobot | None = None,
    *,
    nelm: int | None = None,
    rule: StiffnessRule | str | None = None,
    include_inertia: bool = True,
    t_min_n: float | None = None,
    t_max_n: float | None = None,
    t_ref: str | float | ArrayLike = "floor",
    method: str = "qp",
) -> WinchCommands:
    """Inverse kinematics + tension distribution + stretch compensation along a trajectory.

    Parameters
    ----------
    trajectory
        Platform trajectory in **world** coordinates (e.g. ``Trajectory.from_table4()``).
    time_s
        1-D sample times, s.
    robot
        The robot, its cables (E, A of each) and tension bounds; default CABLAR.
    nelm, rule
        The cable model, see :func:`commanded_lengths`; default the robot's ``[cable]``.
    include_inertia
        Add m·a and I·α + ω x I·ω to the required wrench (else quasi-static).
    t_min_n, t_max_n, t_ref
        Tension distribution settings, see :func:`cablerobots.robot.tension.solve_tensions`
        (bounds default to the robot's).
    method
        The tension distribution, one of
        :data:`cablerobots.robot.tension_methods.TENSION_METHODS`: ``"qp"`` (default, with
        ``t_ref``) or a method of :func:`~cablerobots.robot.tension_methods.distribute_many`
        (``t_ref`` ignored).

    Raises
    ------
    InputError
        If a sampled pose is unreachable (the message names the pose) or a parameter is bad.
    """
    as_tension_method(method)
    robot = robot_or_cablar(robot)
    nelm = robot.cable.n_elm if nelm is None else nelm
    rule = robot.cable.stiffness_rule if rule is None else rule
    youngs_modulus, area = robot.cable.youngs_modulus_pa, robot.cable.area_m2
    times = np.asarray(time_s, dtype=float)
    if times.ndim != 1 or times.size == 0:
        raise InputError(f"sample times must be a non-empty 1-D array, got shape {times.shape}")
    # Validate the cable parameters before the (slower) tension loop.
    _axial_rigidity(youngs_modulus, area, nelm, rule)
    samples = trajectory.sample(times)
    omega = angular_velocity_from_rpy_rates(samples.rpy_rad, samples.rpy_rate_rad_s)
    alpha = angular_acceleration_from_rpy_rates(
        samples.rpy_rad, samples.rpy_rate_rad_s, samples.rpy_acc_rad_s2
    )
    motion = {"linear_acceleration_m_s2": samples.acceleration_m_s2 if include_inertia else None,
              "angular_velocity_rad_s": omega if include_inertia else None,
              "angular_acceleration_rad_s2": alpha if include_inertia else None}
    if method == "qp":
        solutions = solve_tensions_many(samples.position_m, samples.rpy_rad, robot, **motion,
                                        t_min_n=t_min_n, t_max_n=t_max_n, t_ref=t_ref)
        lengths, tensions = solutions.cable_states.lengths_m, solutions.tensions_n
    else:
        lengths, tensions = _distributed(method, samples.position_m, samples.rpy_rad, robot, motion,
                                         t_min_n, t_max_n)
    return WinchCommands(
        time_s=times,
        geometric_lengths_m=lengths,
        tensions_n=tensions,
        commanded_lengths_m=commanded_lengths(
            lengths, tensions, youngs_modulus, area, nelm, rule
        ),
    )


def _distributed(method: str, positions_m: np.ndarray, rpy_rad: np.ndarray, robot: CableRobot, motion: dict,
                 t_min_n: float | None, t_max_n: float | None) -> tuple[np.ndarray, np.ndarray]:
    """Cable lengths and the tensions of a :mod:`~cablerobots.robot.tension_methods` method
    (vectorised over the samples) along the sampled poses; the first pose without tensions
    raises its :class:`~cablerobots.errors.InfeasiblePoseError`."""
    states = inverse_kinematics_many(positions_m, rpy_rad, robot, check_lengths=False)
    short = short_cable(states)
    if short is not None:
        raise InputError(_short_cable_message(states.position_m[short[0]], short[1]))
    wrenches = required_wrenches(states.rpy_rad, robot, motion["linear_acceleration_m_s2"],
                                 motion["angular_velocity_rad_s"], motion["angular_acceleration_rad_s2"],
                                 rotation=states.rotation)
    low, high = _robot_bounds(robot, t_min_n, t_max_n)
    found = distribute_many(as_tension_method(method), states.structure_matrix, wrenches, low, high,
                            positions_m=states.position_m)
    return states.lengths_m, found.tensions_n
