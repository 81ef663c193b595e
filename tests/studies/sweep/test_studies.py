"""The hold, cablar and trajectory studies of ``cablerobots sweep`` (the sag study: test_runs.py):
each run's parameters reach the FMU as start values, and its metrics are what a direct run says
or what the physics of a feed-forward that does or does not know the cable predicts."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from fmpy import read_model_description

from cablerobots.fmu import simulate
from cablerobots.robot.robot_file import bundled_trajectory, read_robot
from cablerobots.robot.trajectory import Trajectory
from cablerobots.studies.cablar import cablar_fmu
from cablerobots.studies.trajectory import study_feedforward
from cablerobots.sweep.runner import run_sweep
from tests.support.library_fmus import backend, fmu_dir

HOLD = """
study = "hold"
method = "grid"
[options]
stop_time = 0.5
[parameters]
"robot.mSpec" = { values = [0.012, 0.024] }
"""


def _sweep(tmp_path, text: str, workers: int = 1):
    spec = tmp_path / "spec.toml"
    spec.write_text(text)
    return run_sweep(spec, tmp_path / "out", workers=workers, fmu_dir=fmu_dir(), backend=backend(), progress=False)


def test_hold_metrics_are_those_of_a_direct_run_with_the_same_start_values(tmp_path):
    """The deviations recomputed from a plain ``simulate`` of the CABLARHold FMU with the run's
    start value, against T0 as fmpy reads it from the modelDescription."""
    result = _sweep(tmp_path, HOLD)
    assert list(result.table["status"]) == ["ok", "ok"]
    fmu = fmu_dir() / "CableRobots_Examples_CABLARHold.fmu"
    t0 = {v.name: float(v.start) for v in read_model_description(str(fmu)).modelVariables if v.name.startswith("T0[")}
    t0 = np.array([t0[f"T0[{i}]"] for i in range(1, 9)])
    names = [f"r[{i}]" for i in (1, 2, 3)] + [f"T[{i}]" for i in range(1, 9)]
    for _, row in result.table.iterrows():
        every_cable = {f"robot.mSpec[{i}]": row["robot.mSpec"] for i in range(1, 9)}  # the spec's array name
        direct = simulate(fmu, "cs", stop_time=0.5, start_values=every_cable,
                          outputs=names, output_interval=0.01, relative_tolerance=1e-6)
        r, tensions = direct[names[:3]].to_numpy(), direct[names[3:]].to_numpy()
        assert row["max_position_deviation_mm"] == pytest.approx(np.linalg.norm(r - r[0], axis=1).max() * 1e3,
                                                                 rel=1e-9)
        assert row["max_tension_deviation_N"] == pytest.approx(np.abs(tensions - t0).max(), rel=1e-9)
        assert row["min_tension_N"] == pytest.approx(tensions.min(), rel=1e-9)
    light, heavy = result.table["max_position_deviation_mm"]
    assert heavy != light  # the start value took effect


CABLAR = """
study = "cablar"
method = "grid"
[options]
stop_time = 3.0
feedforward = "{feedforward}"
[parameters]
E = {{ values = [109e9, {nominal!r}] }}
[metrics]
keep = ["max_abs_yz_tracking_error_m", "min_tension_N", "max_tension_N"]
"""


def test_cablar_tracking_suffers_when_the_feedforward_does_not_know_the_cable(tmp_path):
    """The first move of Table 4 (3 s, CS). The feed-forward compensates the cables' stretch
    T·l·(nElm+1)²/(E·A) (the paper's stiffness rule): computed with the FMU's own E (nominal)
    while the cable has 109 GPa, it leaves 60 N · 3 m · 36 / 1.96e-5 m² · (1/109 - 1/125) /GPa
    ≈ 0.4 mm of stretch per cable uncompensated, and the y-z error grows by more than half of
    that; computed with the run's E (sample) it is compensated. At the FMU's own E the two
    feed-forwards are the same commands, so the runs agree exactly."""
    fmu = cablar_fmu(fmu_dir=fmu_dir(), backend=backend())  # built when missing or stale
    nominal = next(float(v.start) for v in read_model_description(str(fmu)).modelVariables if v.name == "E[1]")
    tables = {}
    for feedforward in ("nominal", "sample"):
        folder = tmp_path / feedforward
        folder.mkdir()
        result = _sweep(folder, CABLAR.format(feedforward=feedforward, nominal=nominal))
        assert list(result.table["status"]) == ["ok", "ok"], result.table["error"].tolist()
        tables[feedforward] = result.table.set_index("E")
    same = tables["nominal"].loc[nominal]
    assert same["max_abs_yz_tracking_error_m"] == pytest.approx(
        tables["sample"].loc[nominal, "max_abs_yz_tracking_error_m"], rel=1e-12)
    assert same["max_tension_N"] == pytest.approx(tables["sample"].loc[nominal, "max_tension_N"], rel=1e-12)
    unknown = tables["nominal"].loc[109e9, "max_abs_yz_tracking_error_m"]
    known = tables["sample"].loc[109e9, "max_abs_yz_tracking_error_m"]
    assert unknown - known > 0.2e-3


TRAJECTORY = """
study = "trajectory"
method = "grid"
[options]
robot = "CoGiRo"
trajectory = "first_move.csv"
stop_time = 1.5
feedforward = "{feedforward}"
[parameters]
E = {{ values = [109e9, 125e9] }}
[metrics]
keep = ["max_abs_position_error_m", "min_tension_N", "tensions_within_bounds"]
"""


def test_trajectory_sweep_over_e_of_every_cable_of_a_robot_file(tmp_path):
    """CoGiRo (a bundled robot file, 8 cables, series rule, E = 125 GPa) on its first move, 1.5 s
    in CS, with E of every cable swept (``E`` sets E[1] ... E[8]). The nominal feed-forward
    compensates each cable's stretch T·L/(E·A) at 125 GPa: at 109 GPa it leaves
    T·L/(E·A)·(125/109 - 1) per cable uncompensated, and the platform, which hangs from cables
    that stretch, moves away by more than the largest of those; with the run's E (sample) the
    stretch is compensated and the error is that of 125 GPa. At 125 GPa the two feed-forwards are
    the same commands. The sample sweep runs in two worker processes (the adapter, with the robot
    and the trajectory it read, pickled to them)."""
    robot = read_robot("CoGiRo")
    pd.read_csv(bundled_trajectory("CoGiRo")).iloc[:2].to_csv(tmp_path / "first_move.csv", index=False)
    tables = {}
    for feedforward, workers in (("nominal", 1), ("sample", 2)):
        folder = tmp_path / feedforward
        folder.mkdir()
        (folder / "first_move.csv").write_bytes((tmp_path / "first_move.csv").read_bytes())
        result = _sweep(folder, TRAJECTORY.format(feedforward=feedforward), workers)
        assert list(result.table["status"]) == ["ok", "ok"], result.table["error"].tolist()
        assert result.summary["builds"][0]["structure"] == {"nElm": 5, "stiffnessRule": "series"}  # the file's
        tables[feedforward] = result.table.set_index("E")["max_abs_position_error_m"]
    # the uncompensated stretch, from the start pose's geometry and the tensions the feed-forward plans
    trajectory = Trajectory.from_csv(tmp_path / "first_move.csv", x_offset_m=0.0)
    commands, _ = study_feedforward(robot, trajectory, 5, robot.cable.stiffness_rule)
    start = trajectory.sample(np.array([0.0])).position_m[0]
    lengths = np.linalg.norm(robot.anchors_m - (start + robot.attachments_m), axis=1)  # roll = pitch = yaw = 0
    area = np.pi * robot.cable.diameter_m ** 2 / 4
    uncompensated = commands.tensions_n[0] * lengths / (125e9 * area) * (125 / 109 - 1)
    assert tables["nominal"][125e9] == pytest.approx(tables["sample"][125e9], rel=1e-12)
    assert tables["nominal"][109e9] - tables["sample"][109e9] > uncompensated.max()
    assert abs(tables["sample"][109e9] - tables["sample"][125e9]) < 0.1 * uncompensated.max()
