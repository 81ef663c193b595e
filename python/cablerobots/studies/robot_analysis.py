"""Measurements of the robot-analysis core on CABLAR, the numbers of docs/robot-analysis.md.

``python -m cablerobots.studies.robot_analysis`` prints three markdown tables:

* the tension distribution methods along Table 4 (the 70 s trajectory sampled at the CABLAR
  study's feed-forward rate, 100 Hz, with the inertial wrench, as
  :func:`cablerobots.robot.winch.feedforward_commands` builds it): the largest rate of change
  of any tension max |dT/dt| (finite differences over 0.01 s); of the quasi-static tensions
  (weight only, along the same path) max |d²T/dt²|, where a kink of the method (a bound
  becoming active or free) shows as a spike while the trajectory's own jerk steps do not;
  the smallest distance of the
  tensions to a bound (the tension margin), their range, the CPU time per pose of the
  vectorised call, and on the 2 cm y-z grid of the pulley plane the share of the static
  workspace where the method finds tensions;
* the time of the static workspace on that grid (109 269 poses), without and with tensions;
* the closest approaches of the straight cables along Table 4.

Times are CPU seconds of this process (``time.process_time``), so that a busy machine slows
them less than the wall clock; nothing here asserts a time.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..robot.cable_robot import CableRobot, robot_or_cablar
from ..robot.geometry import (
    NOMINAL_PLANE_X_M,
    angular_acceleration_from_rpy_rates,
    angular_velocity_from_rpy_rates,
    rotation_from_rpy,
)
from ..robot.interference import straight_cable_interference
from ..robot.kinematics import inverse_kinematics_many
from ..robot.tension import required_wrenches
from ..robot.tension_methods import TENSION_METHODS, distribute_many
from ..robot.trajectory import Trajectory
from ..robot.workspace import WorkspaceResult, anchor_box, cable_geometry, evaluate_workspace, position_grid

FEEDFORWARD_RATE_HZ = 100.0
GRID_STEP_M = 0.02
CABLE_DIAMETER_M = 0.005


@dataclass(frozen=True)
class MethodRow:
    method: str
    max_rate_n_s: float
    max_curvature_n_s2: float
    min_slack_n: float
    tension_range_n: tuple[float, float]
    cpu_us_per_pose: float
    grid_coverage: float


def table4_problem(robot: CableRobot):
    """Structure matrices, required wrenches, positions and rotations along Table 4 at 100 Hz."""
    trajectory = Trajectory.from_table4()
    times = np.linspace(0.0, trajectory.total_duration_s,
                        int(round(trajectory.total_duration_s * FEEDFORWARD_RATE_HZ)) + 1)
    sample = trajectory.sample(times)
    omega = angular_velocity_from_rpy_rates(sample.rpy_rad, sample.rpy_rate_rad_s)
    alpha = angular_acceleration_from_rpy_rates(sample.rpy_rad, sample.rpy_rate_rad_s, sample.rpy_acc_rad_s2)
    states = inverse_kinematics_many(sample.position_m, sample.rpy_rad, robot)
    wrenches = required_wrenches(sample.rpy_rad, robot, sample.acceleration_m_s2, omega, alpha,
                                 rotation=states.rotation)
    return times, states, wrenches


def _cpu(function, repeats: int = 3) -> float:
    """Median CPU seconds of ``function()``."""
    spent = []
    for _ in range(repeats):
        start = time.process_time()
        function()
        spent.append(time.process_time() - start)
    return float(np.median(spent))


def method_rows(robot: CableRobot | None = None) -> list[MethodRow]:
    robot = robot_or_cablar(robot)
    t_min, t_max = robot.tension_min_n, robot.tension_max_n
    times, states, wrenches = table4_problem(robot)
    a = states.structure_matrix
    grid = position_grid(*anchor_box(robot.anchors_m), GRID_STEP_M, {"x": NOMINAL_PLANE_X_M})
    static = evaluate_workspace(robot.anchors_m, robot.attachments_m, grid.positions_m,
                                kind="static", method=None, mass_kg=robot.mass_kg,
                                t_min_n=t_min, t_max_n=t_max)
    inside = grid.positions_m[static.feasible]
    grid_a = cable_geometry(robot.anchors_m, robot.attachments_m, inside,
                            np.broadcast_to(np.eye(3), (len(inside), 3, 3))).structure_matrix
    weight = -robot.weight_n
    grid_wrench = np.concatenate([weight, np.zeros(3)])
    rows = []
    for method in TENSION_METHODS:
        result = distribute_many(method, a, wrenches, t_min, t_max)
        tensions = result.tensions_n
        rate = np.max(np.abs(np.diff(tensions, axis=0)) / np.diff(times)[:, None])
        # quasi-static (the weight only): the trajectory's jerk steps at the start of every
        # move drop out, what is left in d2T/dt2 are the method's own kinks
        still = distribute_many(method, a, grid_wrench, t_min, t_max).tensions_n
        still_rates = np.diff(still, axis=0) / np.diff(times)[:, None]
        curvature = np.max(np.abs(np.diff(still_rates, axis=0)) / np.diff(times)[1:, None])
        cpu = _cpu(lambda method=method: distribute_many(method, a, wrenches, t_min, t_max))
        coverage = distribute_many(method, grid_a, grid_wrench, t_min, t_max,
                                   raise_infeasible=False).found.mean()
        rows.append(MethodRow(method, float(rate), float(curvature), float(np.min(result.slack_n)),
                              (float(tensions.min()), float(tensions.max())), cpu / len(a) * 1e6, float(coverage)))
    return rows


def workspace_timing(robot: CableRobot | None = None) -> dict[str, float]:
    robot = robot_or_cablar(robot)
    t_min, t_max = robot.tension_min_n, robot.tension_max_n
    grid = position_grid(*anchor_box(robot.anchors_m), GRID_STEP_M, {"x": NOMINAL_PLANE_X_M})
    found = {"poses": float(len(grid.positions_m))}
    for label, kind, method in (("static, margin only", "static", None),
                                ("static, with barycentre tensions", "static", "barycentre"),
                                ("wrench-closure", "wrench-closure", None)):
        result: dict[str, WorkspaceResult] = {}

        def run(kind=kind, method=method, result=result):
            result["r"] = evaluate_workspace(robot.anchors_m, robot.attachments_m,
                                             grid.positions_m, kind=kind, method=method,
                                             mass_kg=robot.mass_kg,
                                             t_min_n=t_min, t_max_n=t_max)

        found[label] = _cpu(run, repeats=1)
        found[label + " share"] = float(result["r"].feasible.mean())
    return found


def closest_approaches(robot: CableRobot | None = None):
    robot = robot_or_cablar(robot)
    trajectory = Trajectory.from_table4()
    times = np.linspace(0.0, trajectory.total_duration_s,
                        int(round(trajectory.total_duration_s * FEEDFORWARD_RATE_HZ)) + 1)
    sample = trajectory.sample(times)
    rotation = rotation_from_rpy(sample.rpy_rad)
    return times, straight_cable_interference(robot.anchors_m, robot.attachments_m,
                                              sample.position_m, rotation, CABLE_DIAMETER_M)


def main() -> None:
    print("| method | max dT/dt, N/s | max d2T/dt2 quasi-static, N/s2 | min distance to a bound, N | tensions, N | "
          "CPU per pose, us | static workspace covered |")
    print("|---|---|---|---|---|---|---|")
    for row in method_rows():
        low, high = row.tension_range_n
        print(f"| {row.method} | {row.max_rate_n_s:.1f} | {row.max_curvature_n_s2:.0f} | {row.min_slack_n:.2f} | "
              f"{low:.1f} .. {high:.1f} | "
              f"{row.cpu_us_per_pose:.1f} | {100 * row.grid_coverage:.2f} % |")
    timing = workspace_timing()
    print(f"\n2 cm y-z grid of the pulley plane, {int(timing.pop('poses'))} poses:\n")
    print("| evaluation | CPU s | share inside |")
    print("|---|---|---|")
    for label in ("static, margin only", "static, with barycentre tensions", "wrench-closure"):
        print(f"| {label} | {timing[label]:.2f} | {100 * timing[label + ' share']:.1f} % |")
    times, report = closest_approaches()
    print("\nClosest approaches along Table 4 (straight cables, diameter 5 mm):\n")
    print("| cables | closest, mm | at t, s |")
    print("|---|---|---|")
    order = np.argsort(report.pair_distance_m.min(axis=0))
    for pair in order[:6]:
        k = int(np.argmin(report.pair_distance_m[:, pair]))
        i, j = report.pairs[pair] + 1
        print(f"| {i}-{j} | {1e3 * report.pair_distance_m[k, pair]:.2f} | {times[k]:.2f} |")
    platform = report.platform_distance_m.min(axis=0)
    print("| platform box (skip 5 cm), per cable | " + ", ".join(f"{1e3 * d:.1f}" for d in platform) + " | |")


if __name__ == "__main__":
    main()
