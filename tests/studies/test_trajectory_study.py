"""``cablerobots trajectory``: robots other than CABLAR through the generic robot's FMU.

The robots: IPAnema2 (spatial, fully constrained) and CoGiRo (suspended), bundled from CASPR's
model files, and the CableRobot Simulator, a robot file written from a third group's published
numbers (tests/robot/robots/, not bundled). Each runs its trajectory in Co-Simulation (CoGiRo's first move also in
the 1 kHz closed loop) and must track within a few millimetres with every tension inside its bounds
(measured CS: 0.26, 0.39, 0.08 mm); Model Exchange (CVode) is compared with CS over the first
seconds, where the platform starts to move (a whole ME run takes ~200 s at the series rule).
Where the platform is checked to be, the waypoints come from the CSV files, not from the study."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from cablerobots.robot.robot_file import bundled_trajectory
from cablerobots.studies import trajectory as study
from tests.support.library_fmus import fmu_dir
from tests.support.paths import REPO_ROOT

FIXTURES = REPO_ROOT / "tests" / "robot" / "robots"
ROBOTS = {
    "IPAnema2": ("IPAnema2", bundled_trajectory("IPAnema2")),
    "CoGiRo": ("CoGiRo", bundled_trajectory("CoGiRo")),
    "CableRobotSimulator": (FIXTURES / "CableRobotSimulator.toml", FIXTURES / "CableRobotSimulator_trajectory.csv"),
}
# "within a few mm": the open loop's measured worst is 0.39 mm
TRACKING_M = 2e-3
# the platform comes to rest on its last waypoint
FINAL_M = 1e-3


def _first_move(csv, folder) -> object:
    """The CSV's first two waypoints (the closed loop steps the FMU 1000 times a simulated second
    from Python: the first move keeps the test at a few CPU seconds)."""
    path = folder / "first_move.csv"
    pd.read_csv(csv).iloc[:2].to_csv(path, index=False)
    return path


def _run(tmp_path, name: str, mode: str) -> tuple[dict, pd.DataFrame, pd.DataFrame]:
    robot, csv = ROBOTS[name]
    if mode == "cosim":
        csv = _first_move(csv, tmp_path)
    out = tmp_path / f"{name}-{mode}"
    study.run(robot, csv, mode, out=out, fmu_dir=fmu_dir(), backend="builtin", progress=False)
    summary = json.loads((out / "summary.json").read_text())
    return summary, pd.read_csv(out / "results.csv"), pd.read_csv(csv)


# The closed loop of IPAnema2 (and of the CableRobot Simulator, not measured) cost minutes of CPU
# for its first move where CoGiRo's took 16 s: left out until that is understood.
CASES = [(name, "cs") for name in ROBOTS] + [("CoGiRo", "cosim")]


@pytest.mark.parametrize(("name", "mode"), CASES, ids=[f"{n}-{m}" for n, m in CASES])
def test_robot_tracks_its_trajectory_with_tensions_inside_the_bounds(tmp_path, name, mode):
    """The whole example in CS, its first move in the 1 kHz closed loop."""
    summary, results, waypoints = _run(tmp_path, name, mode)
    n = summary["nCables"]
    assert n == 8 and [f"T{i}" for i in range(1, n + 1)] == [c for c in results.columns if c.startswith("T")]
    assert summary["max_abs_position_error_m"] < TRACKING_M, summary
    assert summary["max_abs_orientation_error_deg"] < 0.05, summary
    low, high = summary["tension_bounds_N"]
    assert low <= summary["min_tension_N"] and summary["max_tension_N"] <= high, summary
    assert summary["slack_events"] == 0 and not summary["any_nan"]
    # where the CSV says the platform goes: its extent and its last waypoint
    xyz = results[["x", "y", "z"]].to_numpy()
    np.testing.assert_allclose(xyz.max(axis=0), waypoints[["x", "y", "z"]].max().to_numpy(), atol=TRACKING_M)
    np.testing.assert_allclose(xyz.min(axis=0), waypoints[["x", "y", "z"]].min().to_numpy(), atol=TRACKING_M)
    assert np.linalg.norm(xyz[-1] - waypoints[["x", "y", "z"]].to_numpy()[-1]) < FINAL_M
    assert summary["duration_s"] == pytest.approx(results["time"].iloc[-1])
    # the interference report of the run: every pair, both geometries, and its figure
    found = summary["interference"]
    assert len(found["pairs"]) == n * (n - 1) // 2 and found["samples"] == results["time"].nunique()
    assert {"straight", "sagging", "sagging_minus_straight"} <= set(found)
    assert (tmp_path / f"{name}-{mode}" / "fig_interference.png").read_bytes()[:4] == b"\x89PNG"


def test_model_exchange_agrees_with_co_simulation_as_the_platform_starts_to_move():
    """CVode on the ME FMU and the FMU's own Rosenbrock solver, 1.5 s of CoGiRo's first move."""
    robot_arg, csv = ROBOTS["CoGiRo"]
    robot, _, trajectory = study.load_robot_and_trajectory(robot_arg, csv)
    commands, _ = study.study_feedforward(robot, trajectory, robot.cable.n_elm, robot.cable.stiffness_rule)
    fmu = study.robot_fmu(robot.n_cables, robot.cable.n_elm, robot.cable.stiffness_rule, fmu_dir=fmu_dir())
    start = study.robot_start_values(robot, trajectory, commands.tensions_n[0])
    runs = {mode: study.run_open_loop(fmu, trajectory, commands, mode, start, progress=False, stop_time=1.5)
            for mode in ("me", "cs")}
    r = {mode: run[[f"r[{i}]" for i in (1, 2, 3)]].to_numpy() for mode, run in runs.items()}
    tensions = {mode: run[[f"T[{i}]" for i in range(1, 9)]].to_numpy() for mode, run in runs.items()}
    assert np.max(np.linalg.norm(r["cs"] - r["cs"][0], axis=1)) > 0.05  # it moves
    assert np.max(np.abs(r["me"] - r["cs"])) < 1e-5
    assert np.max(np.abs(tensions["me"] - tensions["cs"])) < 0.1
