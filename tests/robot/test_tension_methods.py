"""Tension distribution methods (robot/tension_methods.py) against independent computations:
linprog for feasibility, scipy's SLSQP for the QP, scipy's half-space intersection for the
barycentre, hand-solved 1-DOF cases for the closed forms, and Table 4 of the paper.

Hypothesis runs are derandomized and keep no example database (as tests/robot/test_robot_properties.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.linalg import null_space
from scipy.optimize import minimize
from scipy.spatial import ConvexHull, HalfspaceIntersection

from cablerobots import tables
from cablerobots.errors import InfeasiblePoseError, InputError
from cablerobots.robot.geometry import (
    NOMINAL_PLANE_X_M,
    angular_acceleration_from_rpy_rates,
    angular_velocity_from_rpy_rates,
)
from cablerobots.robot.kinematics import inverse_kinematics_many
from cablerobots.robot.robot_file import cablar
from cablerobots.robot.tension import distribute_tensions, required_wrench, required_wrenches
from cablerobots.robot.tension_methods import (
    COMPLETE_METHODS,
    TENSION_METHODS,
    distribute,
    distribute_many,
)
from cablerobots.robot.trajectory import Trajectory
from tests.support.linear_programs import lp_interior

PROPERTIES = settings(max_examples=40, deadline=None, derandomize=True, database=None)
CABLAR = cablar()
T_MIN, T_MAX = 6.0, 500.0
WEIGHT = required_wrench()
TABLE4_WORLD = (tables.trajectory_points() + [NOMINAL_PLANE_X_M, 0.0, 0.0])
# CABLAR poses around the pulley plane (pulleys at y = +-5.1 m, z = 0.5 .. 4.8 m)
positions = st.tuples(st.floats(0.3, 0.5), st.floats(-4.5, 4.5), st.floats(0.7, 4.5))
angles = st.tuples(*[st.floats(-0.3, 0.3)] * 3)
# mostly inside CABLAR's static workspace (the pulley plane, moderate tilts)
inner_positions = st.tuples(st.floats(0.38, 0.42), st.floats(-3.0, 3.0), st.floats(1.2, 3.5))
small_angles = st.tuples(*[st.floats(-0.1, 0.1)] * 3)


def lp_interior_slack(a: np.ndarray, w: np.ndarray, t_min: float, t_max: float) -> float:
    return lp_interior(a, w, t_min, t_max)[0]


def cablar_matrix(position, rpy) -> np.ndarray:
    return inverse_kinematics_many(np.array([position]), np.array([rpy]), CABLAR).structure_matrix[0]


# --------------------------------------------------------------------------------------
# hand-solved cases (1 degree of freedom, d = 1)
# --------------------------------------------------------------------------------------
def test_closed_form_is_the_mean_tension_plus_the_pseudoinverse_correction():
    # A = [1, -1], w = 10 N, [0, 100] N: t_m = 50, T = 50 + [1/2, -1/2]·10
    tensions = distribute("closed-form", [[1.0, -1.0]], [10.0], 0.0, 100.0)
    np.testing.assert_allclose(tensions, [55.0, 45.0], rtol=1e-12)


def test_improved_closed_form_fixes_the_violating_cable_at_its_bound():
    # A = [1, 2, -1], w = 28 N, [0, 10] N. Closed form 5 + 18/6·[1, 2, -1] = [8, 11, 2]
    # puts cable 2 above 10 N; fixing it at 10 N leaves 8 N for [1, -1]: [9, 1].
    a, w = [[1.0, 2.0, -1.0]], [28.0]
    with pytest.raises(InfeasiblePoseError, match=r"pose 1 is wrench-feasible .* but the closed-form method finds "
                       r"no tensions in \[0, 10\] N: cable 2 would need 11 N, above the 10 N limit"):
        distribute("closed-form", a, w, 0.0, 10.0)
    np.testing.assert_allclose(distribute("improved-closed-form", a, w, 0.0, 10.0), [9.0, 10.0, 1.0], rtol=1e-12)


def test_puncture_stops_where_the_minimum_norm_line_enters_the_box():
    # minimum norm [5, -5], closed form [55, 45]; T_2 = -5 + 50 s reaches 0 at s = 0.1
    np.testing.assert_allclose(distribute("puncture", [[1.0, -1.0]], [10.0], 0.0, 100.0), [10.0, 0.0],
                               atol=1e-12)


def test_barycentre_of_a_segment_is_its_middle():
    # T = [10 + λ, λ], λ in [0, 90]
    np.testing.assert_allclose(distribute("barycentre", [[1.0, -1.0]], [10.0], 0.0, 100.0), [55.0, 45.0],
                               rtol=1e-12)


def test_barycentre_of_a_triangle_is_its_centroid():
    # T_1 = T_2 + T_3 with all in [0, 1]: (T_2, T_3) in the triangle (0,0), (1,0), (0,1)
    np.testing.assert_allclose(distribute("barycentre", [[1.0, -1.0, -1.0]], [0.0], 0.0, 1.0),
                               [2 / 3, 1 / 3, 1 / 3], rtol=1e-12)


def test_barycentre_of_a_tetrahedron_is_its_centroid():
    # T_1 = T_2 + T_3 + T_4 in [0, 1]: (T_2, T_3, T_4) in the corner tetrahedron, centroid 1/4
    np.testing.assert_allclose(distribute("barycentre", [[1.0, -1.0, -1.0, -1.0]], [0.0], 0.0, 1.0),
                               [3 / 4, 1 / 4, 1 / 4, 1 / 4], rtol=1e-9)


def test_square_system_has_the_one_solution():
    a = np.array([[2.0, -1.0], [1.0, 1.0]])
    for method in TENSION_METHODS:
        np.testing.assert_allclose(distribute(method, a, [1.0, 5.0], 0.0, 10.0), [2.0, 3.0], rtol=1e-9)


# --------------------------------------------------------------------------------------
# random problems against linprog and an independent QP
# --------------------------------------------------------------------------------------
@PROPERTIES
@given(positions, angles, st.floats(-150.0, 150.0), st.floats(-150.0, 150.0), st.floats(0.0, 300.0))
def test_complete_methods_agree_with_linprog_on_feasibility_away_from_the_border(position, rpy, fx, fy, fz):
    """qp and barycentre find tensions exactly where linprog does (|slack| > 1e-3 N); every
    method's tensions, when found, lie within the bounds and produce the wrench."""
    a = cablar_matrix(position, rpy)
    w = WEIGHT + np.array([fx, fy, fz, 0.0, 0.0, 0.0])
    slack = lp_interior_slack(a, w, T_MIN, T_MAX)
    assume(abs(slack) > 1e-3)
    for method in TENSION_METHODS:
        result = distribute_many(method, a[None], w, T_MIN, T_MAX, raise_infeasible=False)
        if method in COMPLETE_METHODS:
            assert bool(result.found[0]) == (slack > 0.0), (method, slack)
        if result.found[0]:
            assert slack > 0.0, (method, slack)  # no method finds tensions where there are none
            tensions = result.tensions_n[0]
            assert np.all(tensions >= T_MIN) and np.all(tensions <= T_MAX)
            np.testing.assert_allclose(a @ tensions, w, atol=1e-8 * (1 + np.abs(w).max()))


@PROPERTIES
@given(st.integers(7, 10), st.integers(0, 2**32 - 1))
def test_complete_methods_agree_with_linprog_on_random_matrices(n, seed):
    """Random 6 x n structure matrices (7 to 10 cables, r = 1 to 4) and random wrenches."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(6, n))
    assume(np.linalg.cond(a) < 1e3)
    w = a @ rng.uniform(-2.0, 12.0, n)  # sometimes inside [0, 10]^n's image, sometimes not
    slack = lp_interior_slack(a, w, 0.0, 10.0)
    assume(abs(slack) > 1e-3)
    for method in COMPLETE_METHODS:
        result = distribute_many(method, a[None], w, 0.0, 10.0, raise_infeasible=False)
        assert bool(result.found[0]) == (slack > 0.0), (method, slack)
        if result.found[0]:
            np.testing.assert_allclose(a @ result.tensions_n[0], w, atol=1e-8 * (1 + np.abs(w).max()))


@PROPERTIES
@given(inner_positions, small_angles, st.sampled_from(["floor", "mid"]))
def test_qp_method_is_the_minimum_of_an_independent_qp(position, rpy, reference):
    a = cablar_matrix(position, rpy)
    assume(lp_interior_slack(a, WEIGHT, T_MIN, T_MAX) > 1e-3)
    target = T_MIN if reference == "floor" else 0.5 * (T_MIN + T_MAX)
    tensions = distribute("qp", a, WEIGHT, T_MIN, T_MAX, t_ref=reference)
    np.testing.assert_array_equal(tensions, distribute_tensions(a, WEIGHT, T_MIN, T_MAX, reference))
    check = minimize(lambda t: np.sum((t - target) ** 2) / 1e3, x0=np.full(8, 200.0),
                     jac=lambda t: 2 * (t - target) / 1e3, bounds=[(T_MIN, T_MAX)] * 8,
                     constraints=[{"type": "eq", "fun": lambda t: a @ t - WEIGHT, "jac": lambda t: a}],
                     method="SLSQP", options={"maxiter": 500, "ftol": 1e-12})
    assert check.success
    assert np.sum((tensions - target) ** 2) <= np.sum((check.x - target) ** 2) * (1 + 1e-6) + 1e-6


@PROPERTIES
@given(inner_positions, small_angles)
def test_barycentre_is_the_area_centroid_of_the_feasible_polygon(position, rpy):
    """The polygon from scipy's half-space intersection in another null-space basis, its
    centroid by a triangle fan; mapped back to tensions (the centroid does not depend on the
    basis)."""
    a = cablar_matrix(position, rpy)
    slack, inner = lp_interior(a, WEIGHT, T_MIN, T_MAX)
    assume(slack > 1.0)
    basis = null_space(a) @ np.array([[2.0, 1.0], [-0.5, 1.5]])  # not orthonormal on purpose
    particular = np.linalg.lstsq(a, WEIGHT, rcond=None)[0]
    # T_MIN <= p + B·λ <= T_MAX as halfspaces [normal, offset]·[λ, 1] <= 0
    halfspaces = np.vstack([np.hstack([-basis, (T_MIN - particular)[:, None]]),
                            np.hstack([basis, (particular - T_MAX)[:, None]])])
    inside = np.linalg.lstsq(basis, inner - particular, rcond=None)[0]  # 1 N or more from every bound
    polygon = HalfspaceIntersection(halfspaces, inside).intersections
    ring = polygon[ConvexHull(polygon).vertices]
    anchor = ring[0]
    triangles = [(anchor, ring[i], ring[i + 1]) for i in range(1, len(ring) - 1)]
    areas = np.array([0.5 * abs((q - p)[0] * (r - p)[1] - (q - p)[1] * (r - p)[0]) for p, q, r in triangles])
    centroid = sum(w * (p + q + r) / 3 for w, (p, q, r) in zip(areas, triangles)) / areas.sum()
    expected = particular + basis @ centroid
    np.testing.assert_allclose(distribute("barycentre", a, WEIGHT, T_MIN, T_MAX), expected, atol=1e-7)


def test_vectorised_form_gives_the_per_pose_tensions():
    rng = np.random.default_rng(3)
    points = np.column_stack([np.full(50, 0.4), rng.uniform(-3, 3, 50), rng.uniform(1.2, 4.0, 50)])
    a = inverse_kinematics_many(points, np.zeros_like(points), CABLAR).structure_matrix
    for method in TENSION_METHODS:
        many = distribute_many(method, a, WEIGHT, T_MIN, T_MAX).tensions_n
        one = np.array([distribute(method, a[k], WEIGHT, T_MIN, T_MAX) for k in range(len(a))])
        np.testing.assert_allclose(many, one, rtol=1e-12, atol=1e-9)


# --------------------------------------------------------------------------------------
# Table 4
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("method", TENSION_METHODS)
def test_every_method_holds_the_platform_at_the_13_table4_points(method):
    a = inverse_kinematics_many(TABLE4_WORLD, np.zeros_like(TABLE4_WORLD), CABLAR).structure_matrix
    result = distribute_many(method, a, WEIGHT, T_MIN, T_MAX)
    assert result.found.all()
    assert np.all(result.tensions_n >= T_MIN) and np.all(result.tensions_n <= T_MAX)
    np.testing.assert_allclose(np.einsum("mij,mj->mi", a, result.tensions_n), np.broadcast_to(WEIGHT, (13, 6)),
                               atol=1e-9)


@pytest.fixture(scope="module")
def table4_run():
    """The Table 4 trajectory sampled at the feed-forward rate of the CABLAR study (100 Hz),
    with the inertial wrench, as robot/winch.py builds it."""
    trajectory = Trajectory.from_table4()
    times = np.linspace(0.0, trajectory.total_duration_s, int(round(trajectory.total_duration_s * 100)) + 1)
    sample = trajectory.sample(times)
    omega = angular_velocity_from_rpy_rates(sample.rpy_rad, sample.rpy_rate_rad_s)
    alpha = angular_acceleration_from_rpy_rates(sample.rpy_rad, sample.rpy_rate_rad_s, sample.rpy_acc_rad_s2)
    states = inverse_kinematics_many(sample.position_m, sample.rpy_rad, CABLAR)
    wrenches = required_wrenches(sample.rpy_rad, CABLAR, sample.acceleration_m_s2, omega, alpha,
                                 rotation=states.rotation)
    return states.structure_matrix, wrenches


@pytest.mark.parametrize("method", TENSION_METHODS)
def test_every_method_stays_within_the_bounds_along_the_table4_trajectory(method, table4_run):
    a, wrenches = table4_run
    result = distribute_many(method, a, wrenches, T_MIN, T_MAX)
    assert np.all(result.tensions_n >= T_MIN) and np.all(result.tensions_n <= T_MAX)
    assert np.max(result.residual) < 1e-9


# --------------------------------------------------------------------------------------
# errors
# --------------------------------------------------------------------------------------
def test_an_unreachable_pose_is_named_with_its_limiting_cable():
    a = inverse_kinematics_many(TABLE4_WORLD, np.zeros_like(TABLE4_WORLD), CABLAR).structure_matrix
    # 30 N cannot hold 15 kg at P1: the upper cables (3, 4) would need more
    with pytest.raises(InfeasiblePoseError) as error:
        distribute_many("barycentre", a, WEIGHT, T_MIN, 30.0, positions_m=TABLE4_WORLD)
    assert str(error.value).startswith("pose 1 (0.4, -2.5, 1.36) m is outside the wrench-feasible workspace "
                                       "(capacity margin -")
    assert error.value.pose_index == 0 and error.value.cable is not None
    assert str(error.value).endswith(f"cable {error.value.cable + 1} limits (its upper bound)")
    assert isinstance(error.value, InputError)


def test_printed_table4_with_x_zero_is_outside_for_every_method():
    a = inverse_kinematics_many(tables.trajectory_points(), np.zeros((13, 3)), CABLAR).structure_matrix
    for method in TENSION_METHODS:
        result = distribute_many(method, a, WEIGHT, T_MIN, T_MAX, raise_infeasible=False)
        assert not result.found.any()
        assert np.isnan(result.tensions_n).all()


@pytest.mark.parametrize("kwargs, message", [
    ({"method": "simplex"}, "unknown tension method 'simplex'"),
    ({"t_min_n": 10.0, "t_max_n": 5.0}, "tension bounds must satisfy"),
    ({"wrench": [1.0, 2.0]}, "wrenches must have shape"),
])
def test_bad_arguments_are_input_errors(kwargs, message):
    arguments = {"method": "barycentre", "structure_matrix": cablar_matrix((0.4, 0.0, 2.0), (0, 0, 0)),
                 "wrench": WEIGHT, "t_min_n": T_MIN, "t_max_n": T_MAX} | kwargs
    with pytest.raises(InputError, match=message):
        distribute(**arguments)


def test_per_cable_bounds_are_respected_by_every_method():
    """Bounds given per cable (the floor of cable k is 6 + 3k N, the ceilings 400 .. 470 N)."""
    low = 6.0 + 3.0 * np.arange(8)
    high = 400.0 + 10.0 * np.arange(8)
    a = inverse_kinematics_many(TABLE4_WORLD, np.zeros_like(TABLE4_WORLD), CABLAR).structure_matrix
    for method in TENSION_METHODS:
        result = distribute_many(method, a, WEIGHT, low, high, raise_infeasible=False)
        assert result.found.all(), method
        assert np.all(result.tensions_n >= low - 1e-9) and np.all(result.tensions_n <= high + 1e-9), method
        np.testing.assert_allclose(np.einsum("mij,mj->mi", a, result.tensions_n), np.broadcast_to(WEIGHT, (13, 6)),
                                   atol=1e-9)
    # the QP's floor reference is each cable's own floor: cables at their floor sit exactly on it
    qp = distribute_many("qp", a, WEIGHT, low, high).tensions_n
    assert np.any(np.isclose(qp, low, atol=1e-9) & (low > 6.0))
