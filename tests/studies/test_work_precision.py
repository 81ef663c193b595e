"""`cablerobots bench --work-precision`: the errors against the reference, the tolerance chosen
from them, and the run's files (the solver runs stood in for; no time is asserted)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from cablerobots.cli import main
from cablerobots.studies import work_precision
from cablerobots.studies.bench import _error_at_accuracy, summary
from cablerobots.studies.cablar import study_tolerance
from cablerobots.studies.work_precision import OUTPUT_COLUMNS, errors, loosest_meeting_accuracy


def _outputs(time_s: np.ndarray) -> pd.DataFrame:
    """Smooth stand-in outputs: r in m, rpy in degrees, T in N."""
    columns = {"time": time_s}
    for k, name in enumerate(OUTPUT_COLUMNS):
        columns[name] = np.sin(time_s + k) * (1.0 if name.startswith("r[") else 10.0)
    return pd.DataFrame(columns)


def test_errors_are_the_largest_differences_in_mm_degrees_and_newtons():
    reference = _outputs(np.round(np.arange(0.0, 2.0 + 5e-3, 0.01), 10))
    # a run on the first half second only (as scipy's), with known offsets at two instants
    run = reference[reference["time"] <= 0.5].copy()
    run.loc[run.index[10], "r[2]"] += 2e-6  # 2 µm
    run.loc[run.index[20], "rpy[3]"] -= 3e-4  # degrees
    run.loc[run.index[30], "T[8]"] += 0.05  # N
    run.loc[run.index[31], "T[1]"] -= 0.02
    found = errors(run, reference)
    assert found["position_mm"] == pytest.approx(2e-3, rel=1e-9)
    assert found["orientation_deg"] == pytest.approx(3e-4, rel=1e-9)
    assert found["tension_n"] == pytest.approx(0.05, rel=1e-9)


def test_errors_refuse_a_run_with_no_time_in_the_reference():
    reference = _outputs(np.array([0.0, 0.01]))
    with pytest.raises(ValueError, match="no output time"):
        errors(_outputs(np.array([0.005])), reference)


def _point(solver: str, rtol: float, position: float, orientation: float, tension: float) -> dict:
    return {"solver": solver, "rtol": rtol, "error_position_mm": position, "error_orientation_deg": orientation,
            "error_tension_n": tension}


def test_the_loosest_tolerance_meeting_the_accuracy_in_all_three_quantities():
    table = pd.DataFrame([
        _point("a", 1e-4, 0.02, 1e-4, 1e-3),  # position too far
        _point("a", 1e-5, 0.005, 1e-4, 0.011),  # tension too far
        _point("a", 1e-6, 0.001, 1e-5, 2e-3),  # all within: the answer
        _point("a", 1e-7, 1e-4, 1e-6, 2e-4),
        _point("b", 1e-4, 1e-3, 1e-5, 1e-3),  # meets, but a tighter run does not: not trusted
        _point("b", 1e-6, 0.02, 1e-5, 1e-3),
        _point("c", 1e-6, 0.02, 1e-5, 1e-3),  # never meets it
    ])
    assert loosest_meeting_accuracy(table) == {"a": 1e-6, "b": None, "c": None}


def test_work_precision_run_writes_the_diagram_table_and_bench_json(tmp_path, monkeypatch, capsys):
    """The reference and each point stood in for: each run's outputs are the reference's with an
    error proportional to its tolerance, so the tolerance chosen is known in advance."""
    reference = _outputs(np.round(np.arange(0.0, 5.0 + 5e-3, 0.01), 10))

    def fake(solver, rtol, fmu_dir, work, horizon_s):
        run = reference[reference["time"] <= horizon_s + 1e-9].copy()
        if solver != "reference":  # position 2e3 rtol mm, orientation 500 rtol deg, tension 500 rtol N
            position = [c for c in OUTPUT_COLUMNS if c.startswith("r[")]
            run[position] += 2.0 * rtol
            run[[c for c in OUTPUT_COLUMNS if c not in position]] += 500.0 * rtol
        run.to_csv(work / f"{solver}_{rtol:.0e}.csv", index=False)
        return {"wall_s": 1.0, "cpu_s": 0.5, "simulated_s": horizon_s}

    monkeypatch.setattr(work_precision, "_in_subprocess", fake)
    out = tmp_path / "bench"
    out.mkdir()
    (out / "bench.json").write_text(json.dumps({"real_time_factor_cs": 12.0}))  # an earlier bench run
    code = main(["bench", "--work-precision", "--quick", "--out", str(out), "--fmus", str(tmp_path / "fmus")])
    assert code == 0
    bench = json.loads((out / "bench.json").read_text())
    assert bench["real_time_factor_cs"] == 12.0  # the earlier run's keys are kept
    section = bench["work_precision"]
    # orientation within 0.001 deg from rtol 2e-6 down, position within 0.01 mm from 5e-6: the
    # grid's answer is 1e-6 for every solver that has it
    chosen = section["loosest_rtol_meeting_accuracy"]
    assert chosen["cs_rodas4"] == 1e-6 and chosen["me_cvode"] == 1e-6 and chosen["scipy_bdf"] == 1e-6
    assert section["at_accuracy"]["cs_rodas4"]["orientation_deg"] == pytest.approx(5e-4, rel=1e-6)
    points = pd.read_csv(out / "work_precision.csv")
    assert set(points["solver"]) == set(work_precision.SOLVERS)
    assert (points["cpu_s_per_simulated_s"] == 0.5 / points["simulated_s"]).all()
    assert (out / "work_precision.png").read_bytes()[:4] == b"\x89PNG"
    study_rtol = study_tolerance("cs", "paper")
    assert study_rtol in work_precision.TOLERANCES
    assert bench["error_at_accuracy"]["cs"]["tension_n"] == pytest.approx(500.0 * study_rtol)
    assert "cs_rodas4" in capsys.readouterr().out


def test_error_at_accuracy_needs_the_diagram():
    assert _error_at_accuracy(None) is None
    assert _error_at_accuracy({"points": []}) is None


def test_work_precision_refuses_another_robot(tmp_path, capsys):
    code = main(["bench", "--work-precision", "--robot", "ipanema2", "--out", str(tmp_path / "b")])
    assert code == 3
    assert "CABLAR only" in capsys.readouterr().err


def test_bench_summary_gives_the_real_time_factors_at_the_accuracy():
    rows = [{"case": "cablar_cs", "median_wall_s": 5.0, "median_cpu_s": 4.0, "simulated_s": 70.0},
            {"case": "cablar_cs_series", "median_wall_s": 14.0, "simulated_s": 70.0}]
    section = {"accuracy_needed": work_precision.ACCURACY,
               "points": [{"solver": "cs_rodas4", "rtol": study_tolerance("cs", "paper"), "simulated_s": 70.0,
                           "error_position_mm": 4e-4, "error_orientation_deg": 9e-5, "error_tension_n": 8e-3}]}
    head = summary(pd.DataFrame(rows), quick=False, work_precision=section)
    assert head["real_time_factor_cs_at_accuracy"] == 14.0 and head["real_time_factors_cpu"]["cablar_cs"] == 17.5
    assert head["real_time_factor_cs_series_at_accuracy"] is None  # its tolerance misses the accuracy
    assert head["real_time_factor_cs_series"] == 5.0
    assert head["error_at_accuracy"]["cs"]["tension_n"] == 8e-3
    assert head["study_relative_tolerance"]["cs"] == study_tolerance("cs", "paper")
