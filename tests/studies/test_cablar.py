"""The CABLAR study (`cablerobots cablar`): the three modes, outputs, physics along the run,
the stiffness rules, bad input."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from cablerobots import tables
from cablerobots.cli import main
from cablerobots.fmu import variables
from cablerobots.studies import cablar
from tests.support.library_fmus import fmu_dir

SHORT_MOVE = "x,y,z,duration_s\n0,-2.5,1.36,\n0,-2.0,1.5,1.5\n"  # 1 s dwell, 1.5 s move, 1 s dwell
POSE_COLUMNS = [f"{n}{s}" for s in ("_des", "") for n in cablar.POSE]


@pytest.fixture(scope="module")
def short_trajectory(tmp_path_factory):
    path = tmp_path_factory.mktemp("trajectory") / "short.csv"
    path.write_text(SHORT_MOVE)
    return path


@pytest.fixture(scope="module")
def runs(short_trajectory, tmp_path_factory):
    out = tmp_path_factory.mktemp("cablar")
    return {mode: cablar.run(short_trajectory, mode=mode, out=out / mode, fmu_dir=fmu_dir(), progress=False)
            for mode in ("me", "cs")}, out


def test_results_csv_has_pose_and_cable_columns(runs):
    _, out = runs
    table = pd.read_csv(out / "cs" / "results.csv")
    expected = ["time"] + POSE_COLUMNS + [f"{q}{i}" for q in "lkmT" for i in range(1, 9)]
    assert list(table.columns) == expected
    assert table["time"].iloc[-1] == pytest.approx(3.5)
    for figure in ("fig7_position.png", "fig8_orientation.png", "fig9_cable_lkm.png"):
        assert (out / "cs" / figure).read_bytes()[:4] == b"\x89PNG"


def test_summary_has_the_documented_keys(runs):
    _, out = runs
    summary = json.loads((out / "me" / "summary.json").read_text())
    for key in ("duration_s", "max_abs_x_dev_m", "max_abs_yz_tracking_error_m", "max_abs_orientation_deg",
                "min_tension_N", "max_tension_N", "slack_events", "wall_time_s", "real_time_factor"):
        assert key in summary
    assert summary["duration_s"] == pytest.approx(3.5)


def test_platform_tracks_the_move_with_taut_cables(runs):
    results, _ = runs
    for run in results.values():
        s = run.summary
        assert not s["any_nan"]
        assert s["min_tension_N"] > 0.5 and s["slack_events"] == 0
        assert s["max_abs_yz_tracking_error_m"] < 0.01
        assert s["max_abs_x_dev_m"] < 0.02 and s["max_abs_orientation_deg"] < 2.0


def test_k_times_l_and_m_over_l_stay_constant(runs):
    """Eqs. (7), (9)-(11): k = EA/l and m = mSpec*l along the run (Figure 9)."""
    results, _ = runs
    table = results["cs"].results
    area = np.pi * 0.005 ** 2 / 4  # the CABLAR cables: diam 5 mm, E 125 GPa (the paper's Figure 4)
    for i in range(1, 9):
        np.testing.assert_allclose(table[f"k{i}"] * table[f"l{i}"], 125e9 * area, rtol=1e-12)
        np.testing.assert_allclose(table[f"m{i}"] / table[f"l{i}"], 0.012, rtol=1e-12)
    assert np.ptp(table["l1"]) > 0.3  # the cables really changed length


def test_model_exchange_and_co_simulation_agree(runs):
    results, _ = runs
    me, cs = results["me"].results, results["cs"].results
    for name in ("y", "z"):
        np.testing.assert_allclose(cs[name], me[name], atol=1e-4)
    np.testing.assert_allclose(cs[[f"T{i}" for i in range(1, 9)]], me[[f"T{i}" for i in range(1, 9)]], atol=0.5)


def test_closed_loop_cosimulation_at_1khz(tmp_path):
    path = tmp_path / "tiny.csv"
    path.write_text("x,y,z,duration_s\n0,-2.5,1.36,\n0,-2.4,1.4,0.5\n")
    run = cablar.run(path, mode="cosim", out=tmp_path / "cosim", fmu_dir=fmu_dir(), progress=False)
    s = run.summary
    assert s["duration_s"] == pytest.approx(2.5)
    assert not s["any_nan"] and s["min_tension_N"] > 0
    assert s["max_abs_yz_tracking_error_m"] < 0.01


def test_series_rule_is_stiffer_than_the_papers(short_trajectory, runs, tmp_path):
    """Eq. (8) makes the cable (nElm+1)^2 = 36 times softer: the platform deviates more."""
    results, _ = runs
    series = cablar.run(short_trajectory, rule="series", mode="cs", out=tmp_path, fmu_dir=fmu_dir(),
                        progress=False)
    paper = results["cs"].summary
    assert series.summary["max_abs_yz_tracking_error_m"] < paper["max_abs_yz_tracking_error_m"]
    assert series.summary["max_abs_orientation_deg"] < paper["max_abs_orientation_deg"]


def test_fmu_geometry_matches_the_paper_tables():
    """Tables 1 and 2 live twice (Modelica defaults, package CSVs): they must agree."""
    fmu = cablar.cablar_fmu(fmu_dir=fmu_dir())
    found = variables(fmu)
    bB = np.array([[found[f"bB[{i},{j}]"].start for j in (1, 2, 3)] for i in range(1, 9)])
    pP = np.array([[found[f"pP[{i},{j}]"].start for j in (1, 2, 3)] for i in range(1, 9)])
    np.testing.assert_array_equal(bB, tables.pulley_points())
    np.testing.assert_array_equal(pP, tables.platform_points())


def test_cli_malformed_trajectory_is_a_one_line_error(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n0,1\n0,2\n")
    code = main(["cablar", "--trajectory", str(bad), "--out", str(tmp_path / "o"), "--fmus", str(fmu_dir())])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1 and err[0].startswith("error: ") and "bad.csv" in err[0]
    assert not (tmp_path / "o").exists()


def test_cli_unreachable_pose_is_a_one_line_error(tmp_path, capsys):
    far = tmp_path / "far.csv"
    far.write_text("x,y,z\n0,-2.5,1.36\n0,0,9\n")
    code = main(["cablar", "--trajectory", str(far), "--out", str(tmp_path / "o"), "--fmus", str(fmu_dir())])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1 and "unreachable" in err[0]


def test_interference_of_the_run_compares_straight_and_sagging_cables(runs):
    """summary.json's interference entry and fig_interference.png: every pair of the 8 cables and
    every cable against the platform, for straight cables and for the polylines through the
    lumped masses; the sagging cables are not straight, so the two differ."""
    results, out = runs
    found = results["cs"].summary["interference"]
    assert len(found["pairs"]) == 28 and found["cable_diameter_m"] == [0.005] * 8
    for geometry in ("straight", "sagging"):
        entry = found[geometry]
        for key in ("min_pair_distance_m", "min_pair_clearance_m", "closest_pair", "closest_pair_at_s",
                    "pair_contact_time_s", "min_platform_distance_m", "min_platform_clearance_m",
                    "closest_cable_to_platform", "platform_contact_time_s"):
            assert key in entry, (geometry, key)
        assert entry["min_pair_distance_m"] >= 0.0
        assert entry["min_pair_clearance_m"] == pytest.approx(entry["min_pair_distance_m"] - 0.005)
    assert found["sagging_minus_straight"]["pair_distance_max_abs_m"] > 0.0
    assert (out / "cs" / "fig_interference.png").read_bytes()[:4] == b"\x89PNG"


def test_the_tension_method_sets_the_feed_forward_tensions(short_trajectory, tmp_path):
    """The closed form distributes about the middle of [6, 500] N (Pott et al. 2009), the QP from
    the floor: the planned and the simulated tensions of the closed-form run are far above the QP's."""
    closed = cablar.run(short_trajectory, mode="cs", out=tmp_path, fmu_dir=fmu_dir(), progress=False,
                        tension_method="closed-form").summary
    assert closed["tension_method"] == "closed-form"
    low, high = closed["feedforward_tension_range_N"]
    assert 6.0 <= low and high <= 500.0 and low > 50.0
    assert closed["min_tension_N"] > 50.0 and closed["slack_events"] == 0
