"""``cablerobots workspace``: the files it writes, CABLAR's map against Table 4 of the paper, and
the map of every bundled robot against an independent computation: the structure matrix built
here from the robot file's numbers (scipy's rotation), ``scipy.optimize.linprog`` per pose for
whether tensions within the bounds hold the platform, and a dense sampling of the straight
cables for their clearances.

Hypothesis runs are derandomized and keep no example database."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from cablerobots import tables
from cablerobots.cli import main
from cablerobots.robot.geometry import GRAVITY_M_S2, NOMINAL_PLANE_X_M
from cablerobots.robot.robot_file import read_robot
from cablerobots.robot.tension_methods import COMPLETE_METHODS, TENSION_METHODS
from cablerobots.robot.workspace import anchor_box
from cablerobots.studies import workspace as study
from tests.support.linear_programs import lp_interior

PROPERTIES = settings(max_examples=25, deadline=None, derandomize=True, database=None)
ROBOTS = {name: read_robot(name) for name in ("CABLAR", "IPAnema2", "CoGiRo")}
COLUMNS = ["x", "y", "z", "feasible", "margin", "limiting_cable", "limiting_bound", "tension_min", "tension_max"]
# a pose counts as away from the border when linprog's interior slack is larger than this, N
AWAY_N = 1e-3


@pytest.fixture(scope="module")
def cablar_map(tmp_path_factory):
    """CABLAR's pulley plane on a 10 cm grid, with interference."""
    out = tmp_path_factory.mktemp("cablar-workspace")
    done = study.run("CABLAR", step_m=0.1, interference=True, out=out, progress=False)
    return done, out


def test_the_study_writes_the_csv_the_figure_and_the_summary(cablar_map):
    done, out = cablar_map
    table = pd.read_csv(out / "workspace.csv")
    assert list(table.columns) == COLUMNS + ["cable_clearance", "platform_clearance", "interference_free"]
    assert (out / "workspace.png").read_bytes()[:4] == b"\x89PNG"
    summary = json.loads((out / "summary.json").read_text())
    for key in ("kind", "points_tested", "points_inside", "area_m2", "time_s", "tension_method", "box_m",
                "trajectory", "interference"):
        assert key in summary, key
    # the default box is the anchors' box: flat in x for CABLAR, so the map is the pulley plane
    assert np.all(table["x"] == NOMINAL_PLANE_X_M)
    lower, upper = anchor_box(ROBOTS["CABLAR"].anchors_m)
    assert table["y"].min() == pytest.approx(lower[1]) and table["z"].min() == pytest.approx(lower[2])
    assert summary["points_tested"] == len(table)
    assert summary["points_inside"] == int(table["feasible"].sum())
    assert summary["area_m2"] == pytest.approx(summary["points_inside"] * 0.1**2)
    inside = table[table["feasible"] == 1]
    low, high = summary["tension_bounds_N"]
    assert np.all((inside["tension_min"] >= low) & (inside["tension_max"] <= high))
    assert np.all(inside["margin"] >= 0.0) and np.all(table[table["feasible"] == 0]["margin"] < 0.0)


def test_every_table4_point_lies_inside_cablar_s_map(cablar_map):
    """Table 4's 13 points (x in the pulley plane): the four grid points around each are inside,
    and so is the point itself (the summary's trajectory check, CABLAR's bundled trajectory)."""
    done, out = cablar_map
    table = pd.read_csv(out / "workspace.csv")
    grid = table.set_index(["y", "z"])["feasible"]
    ys, zs = np.unique(table["y"]), np.unique(table["z"])
    for _, y, z in tables.trajectory_points():
        j, k = np.searchsorted(ys, y), np.searchsorted(zs, z)
        around = [grid[(ys[a], zs[b])] for a in (j - 1, j) for b in (k - 1, k)]
        assert all(value == 1 for value in around), (y, z, around)
    trajectory = done.summary["trajectory"]
    assert trajectory["waypoints"] == 13 and trajectory["waypoints_inside"] == 13


def independent_problem(robot, position, rpy_deg, external):
    """A and the wrench the cables must apply, from the robot file's numbers: columns
    [u_i; (R b_i) x u_i], u_i from the attachment to the anchor; -external (default: -weight)."""
    rotation = Rotation.from_euler("ZYX", rpy_deg[::-1], degrees=True).as_matrix()  # Rz·Ry·Rx
    arms = np.asarray(robot.attachments_m) @ rotation.T
    cables = np.asarray(robot.anchors_m) - (np.asarray(position) + arms)
    units = cables / np.linalg.norm(cables, axis=1, keepdims=True)
    a = np.vstack([units.T, np.cross(arms, units).T])
    if external is None:
        weight = robot.mass_kg * np.asarray(GRAVITY_M_S2)
        external = np.concatenate([weight, np.cross(rotation @ np.asarray(robot.centre_of_mass_m), weight)])
    return a, -np.asarray(external)


fractions = st.tuples(*[st.floats(0.05, 0.95)] * 3)
tilts = st.tuples(*[st.floats(-10.0, 10.0)] * 3)
pushes = st.one_of(st.none(), st.tuples(*[st.floats(-30.0, 30.0)] * 3))


def robot_box(name):
    """The anchors' box, and for the suspended CoGiRo (anchors all at one height) down to the floor."""
    lower, upper = anchor_box(ROBOTS[name].anchors_m)
    if name == "CoGiRo":
        lower = lower.copy()
        lower[2] = 0.0
    return lower, upper


@pytest.mark.parametrize("name", sorted(ROBOTS))
@PROPERTIES
@given(fraction=fractions, rpy=tilts, push=pushes)
def test_membership_and_every_method_agree_with_linprog_away_from_the_border(name, fraction, rpy, push):
    """A random pose of the robot's box at a random tilt, under its weight or a pushed weight:
    the study says inside exactly where linprog finds tensions; every method that finds tensions
    finds them there only, within the bounds; the complete ones (qp, barycentre) wherever linprog does."""
    robot = ROBOTS[name]
    lower, upper = robot_box(name)
    position = lower + np.asarray(fraction) * (upper - lower)
    if name == "CABLAR":
        position[0] = NOMINAL_PLANE_X_M + (fraction[0] - 0.5) * 0.1
    rpy = np.asarray(rpy)
    external = None
    text = None
    if push is not None:
        weight = robot.mass_kg * np.asarray(GRAVITY_M_S2)
        external = np.concatenate([weight + np.asarray(push), np.zeros(3)])
        text = ",".join(repr(float(v)) for v in external)
    a, w = independent_problem(robot, position, rpy, external)
    slack = lp_interior(a, w, robot.tension_min_n, robot.tension_max_n)[0]
    assume(abs(slack) > AWAY_N)
    orientation = ",".join(repr(float(v)) for v in rpy)
    for method in TENSION_METHODS:
        config = study.settings(robot, orientation=orientation, wrench=text, tension_method=method)
        result = study.evaluate(robot, config, position[None])
        assert bool(result.feasible[0]) == (slack > 0.0), (method, slack, result.margin[0])
        found = np.isfinite(result.tension_min_n[0])
        if found:
            assert slack > 0.0
            assert robot.tension_min_n <= result.tension_min_n[0] <= result.tension_max_n[0] <= robot.tension_max_n
        if method in COMPLETE_METHODS:
            assert found == (slack > 0.0), (method, slack)


def sampled_clearances(robot, position, samples=4001):
    """Cable-cable: the smallest distance between points sampled along each pair of straight
    cables less one diameter; an upper bound of the exact one, within the sampling step."""
    anchors = np.asarray(robot.anchors_m)
    attachments = np.asarray(position) + np.asarray(robot.attachments_m)
    t = np.linspace(0.0, 1.0, samples)[:, None]
    lines = [attachments[i] + t * (anchors[i] - attachments[i]) for i in range(len(anchors))]
    closest = np.inf
    for i in range(len(lines)):
        for j in range(i + 1, len(lines)):
            # nearest neighbour distances between the two point sets, via a coarse-to-fine search
            gaps = np.linalg.norm(lines[i][::40, None, :] - lines[j][None, ::40, :], axis=-1)
            a, b = np.unravel_index(np.argmin(gaps), gaps.shape)
            near_i = lines[i][max(0, 40 * a - 80): 40 * a + 81]
            near_j = lines[j][max(0, 40 * b - 80): 40 * b + 81]
            closest = min(closest, np.min(np.linalg.norm(near_i[:, None] - near_j[None], axis=-1)))
    step = max(np.linalg.norm(anchors - attachments, axis=1)) / (samples - 1)
    return closest - float(np.max(robot.cable.diameter_m)), step


@pytest.mark.parametrize("name", ["IPAnema2", "CoGiRo"])
def test_interference_column_is_the_sampled_closest_approach_of_the_straight_cables(tmp_path, name):
    robot = ROBOTS[name]
    position = np.asarray(robot.home_position_m, dtype=float)
    config = study.settings(robot, interference=True)
    columns = study.interference_columns(robot, config, position[None])
    sampled, step = sampled_clearances(robot, position)
    # sampling overestimates a distance by at most one step along each cable
    assert sampled - 2 * step <= columns["cable_clearance"][0] <= sampled + 1e-12


def test_a_three_dimensional_map_and_its_volume(tmp_path):
    """IPAnema2 on a coarse grid of a small box: three slices in the figure, the volume of the points inside."""
    done = study.run("IPAnema2", box="-1,1,-1,1,2,4", step_m=0.5, out=tmp_path, progress=False)
    summary = done.summary
    assert summary["grid_shape"] == [5, 5, 5] and summary["dimensions"] == 3
    assert summary["volume_m3"] == pytest.approx(summary["points_inside"] * 0.5**3)
    assert summary["trajectory"]["waypoints_inside"] == summary["trajectory"]["waypoints"]
    assert (tmp_path / "workspace.png").read_bytes()[:4] == b"\x89PNG"


def test_the_command_line_writes_its_three_files(tmp_path, capsys):
    """``cablerobots workspace`` with a slice and a tilt: exit 0, the files, the summary's settings."""
    code = main(["workspace", "--robot", "IPAnema2", "--slice", "z=3", "--step", "0.5", "--orientation", "0,0,10",
                 "--tension-method", "qp", "--out", str(tmp_path)])
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json", "workspace.csv", "workspace.png"]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["slices_m"] == {"z": 3.0} and summary["dimensions"] == 2
    assert summary["orientation_rpy_deg"] == [0.0, 0.0, 10.0] and summary["tension_method"] == "qp"
    assert "inside" in capsys.readouterr().out
