"""The vectorised feed-forward (kinematics, structure matrices and wrenches over all samples at
once, one QP per distinct pose) against the straightforward per-sample computation."""

from __future__ import annotations

import numpy as np
import pytest

from cablerobots.errors import InputError
from cablerobots.robot.geometry import (
    angular_acceleration_from_rpy_rates,
    angular_velocity_from_rpy_rates,
)
from cablerobots.robot.kinematics import inverse_kinematics, inverse_kinematics_many
from cablerobots.robot.robot_file import bundled_trajectory, cablar, read_robot
from cablerobots.robot.tension import (
    required_wrench,
    required_wrenches,
    solve_tensions,
    solve_tensions_many,
)
from cablerobots.robot.tension_methods import TENSION_METHODS
from cablerobots.robot.trajectory import Trajectory, Waypoint
from cablerobots.robot.winch import commanded_lengths, feedforward_commands

E_PA, AREA_M2 = 125e9, 1.9634954084936207e-05


def per_sample_feedforward(trajectory, times, nelm, rule, include_inertia=True, **settings):
    """The feed-forward as it was computed before: solve_tensions pose by pose."""
    samples = trajectory.sample(times)
    omega = angular_velocity_from_rpy_rates(samples.rpy_rad, samples.rpy_rate_rad_s)
    alpha = angular_acceleration_from_rpy_rates(samples.rpy_rad, samples.rpy_rate_rad_s,
                                                samples.rpy_acc_rad_s2)
    lengths, tensions = np.empty((times.size, 8)), np.empty((times.size, 8))
    for k in range(times.size):
        solution = solve_tensions(
            samples.position_m[k], samples.rpy_rad[k],
            linear_acceleration_m_s2=samples.acceleration_m_s2[k] if include_inertia else None,
            angular_velocity_rad_s=omega[k] if include_inertia else None,
            angular_acceleration_rad_s2=alpha[k] if include_inertia else None,
            **settings)
        lengths[k], tensions[k] = solution.cable_state.lengths_m, solution.tensions_n
    return lengths, tensions, commanded_lengths(lengths, tensions, E_PA, AREA_M2, nelm, rule)


def _rotating_trajectory() -> Trajectory:
    return Trajectory([Waypoint((0.4, -1.0, 1.5)), Waypoint((0.4, 1.0, 2.0), rpy_deg=(1.0, -0.5, -1.0)),
                       Waypoint((0.41, 0.0, 1.4), rpy_deg=(-0.5, 0.5, 1.0))], dwell_s=0.5)


@pytest.mark.parametrize("case", ["table4", "rotating", "quasi_static_mid"])
def test_vectorised_feedforward_matches_the_per_sample_computation(case):
    if case == "table4":
        trajectory, kwargs = Trajectory.from_table4(), {}
        times = np.linspace(0.0, trajectory.total_duration_s, 1401)  # every 5th sample of the 100 Hz run
    else:
        trajectory = _rotating_trajectory()
        times = trajectory.sample_times(0.01)
        kwargs = {} if case == "rotating" else {"include_inertia": False, "t_ref": "mid"}
    fast = feedforward_commands(trajectory, times, nelm=5, rule="paper", **kwargs)
    lengths, tensions, commanded = per_sample_feedforward(trajectory, times, 5, "paper", **kwargs)
    np.testing.assert_allclose(fast.geometric_lengths_m, lengths, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fast.tensions_n, tensions, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fast.commanded_lengths_m, commanded, rtol=0, atol=1e-12)


def test_inverse_kinematics_and_wrenches_of_many_poses_match_one_at_a_time():
    rng = np.random.default_rng(4)
    positions = np.column_stack([0.4 + rng.uniform(-0.05, 0.05, 200), rng.uniform(-2, 2, 200),
                                 rng.uniform(0.8, 2.2, 200)])
    rpy = rng.uniform(-0.1, 0.1, (200, 3))
    motion = [rng.normal(size=(200, 3)) for _ in range(3)]
    states = inverse_kinematics_many(positions, rpy)
    wrenches = required_wrenches(rpy, None, *motion)
    assert len(states) == 200
    for k in (0, 17, 199):
        one = inverse_kinematics(positions[k], rpy[k])
        for name in ("rotation", "lever_arms_m", "cable_vectors_m", "lengths_m", "unit_vectors",
                     "structure_matrix"):
            np.testing.assert_allclose(getattr(states[k], name), getattr(one, name), rtol=0, atol=1e-14)
        np.testing.assert_allclose(wrenches[k], required_wrench(rpy[k], None, *(m[k] for m in motion)),
                                   rtol=0, atol=1e-12)


def test_many_poses_report_the_first_failing_pose_like_one_at_a_time():
    geometry = cablar()
    positions = np.array([[0.4, 0.0, 1.5], [0.4, 0.5, 1.5], [0.0, -1.0, 1.5],
                          geometry.anchors_m[0] - geometry.attachments_m[0]])
    rpy = np.zeros((4, 3))
    with pytest.raises(InputError) as one:
        for k in range(4):
            solve_tensions(positions[k], rpy[k])
    with pytest.raises(InputError) as many:
        solve_tensions_many(positions, rpy)
    assert str(many.value) == str(one.value)
    assert "unreachable" in str(many.value)
    # with the unreachable pose gone the cable on its pulley is reported, as inverse_kinematics does
    with pytest.raises(InputError) as one:
        inverse_kinematics(positions[3], rpy[3])
    with pytest.raises(InputError) as many:
        solve_tensions_many(positions[[0, 1, 3]], rpy[[0, 1, 3]])
    assert str(many.value) == str(one.value)


def test_repeated_poses_share_one_qp_and_get_identical_tensions():
    positions = np.repeat([[0.4, 0.0, 1.5], [0.4, 0.5, 1.7]], 3, axis=0)
    solutions = solve_tensions_many(positions, np.zeros((6, 3)))
    assert np.array_equal(solutions.tensions_n[0], solutions.tensions_n[2])
    assert np.array_equal(solutions.tensions_n[3], solutions.tensions_n[5])
    assert np.array_equal(solutions.tensions_n[4], solve_tensions(positions[4]).tensions_n)


@pytest.mark.parametrize("method", TENSION_METHODS)
@pytest.mark.parametrize("name", ["CABLAR", "IPAnema2", "CoGiRo"])
def test_every_tension_method_feeds_forward_tensions_that_hold_the_platform(name, method):
    """The feed-forward with ``method``: along the robot's example trajectory (100 Hz, inertia
    included) every tension lies within the robot's bounds and the cables apply the wrench that
    Newton-Euler asks of them at each sample (A·T = w, w from required_wrench pose by pose)."""
    robot = read_robot(name)
    trajectory = Trajectory.from_csv(bundled_trajectory(name), x_offset_m=0.0)
    times = trajectory.sample_times(0.01)
    commands = feedforward_commands(trajectory, times, robot, method=method)
    tensions = commands.tensions_n
    assert np.all(tensions >= robot.tension_min_n) and np.all(tensions <= robot.tension_max_n)
    samples = trajectory.sample(times)
    omega = angular_velocity_from_rpy_rates(samples.rpy_rad, samples.rpy_rate_rad_s)
    alpha = angular_acceleration_from_rpy_rates(samples.rpy_rad, samples.rpy_rate_rad_s, samples.rpy_acc_rad_s2)
    for k in range(0, times.size, 37):
        state = inverse_kinematics(samples.position_m[k], samples.rpy_rad[k], robot)
        wrench = required_wrench(samples.rpy_rad[k], robot, samples.acceleration_m_s2[k], omega[k], alpha[k])
        np.testing.assert_allclose(state.structure_matrix @ tensions[k], wrench, atol=1e-7 * (1 + abs(wrench).max()))
        np.testing.assert_allclose(commands.geometric_lengths_m[k], state.lengths_m, rtol=0, atol=1e-12)


def test_the_qp_method_is_the_default_feed_forward():
    trajectory = _rotating_trajectory()
    times = trajectory.sample_times(0.05)
    default = feedforward_commands(trajectory, times, nelm=5, rule="paper")
    chosen = feedforward_commands(trajectory, times, nelm=5, rule="paper", method="qp")
    np.testing.assert_array_equal(default.tensions_n, chosen.tensions_n)


def test_an_unknown_tension_method_is_refused_naming_the_known_ones():
    trajectory = _rotating_trajectory()
    with pytest.raises(InputError, match="unknown tension method 'lp': choose one of qp, closed-form"):
        feedforward_commands(trajectory, trajectory.sample_times(0.1), method="lp")
