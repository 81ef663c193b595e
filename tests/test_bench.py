"""`cablerobots bench`: the benchmark machinery (no wall-clock limits are asserted)."""

from __future__ import annotations

import json

import pandas as pd

from cablerobots.cli import main
from library_fmus import fmu_dir


def test_bench_reports_times_ratios_and_memory(tmp_path, capsys):
    out = tmp_path / "bench"
    code = main(["bench", "--out", str(out), "--fmus", str(fmu_dir()), "--repeat", "1",
                 "--case", "sag_me", "--case", "sag_cs"])
    assert code == 0
    table = pd.read_csv(out / "bench.csv")
    assert list(table["case"]) == ["sag_me", "sag_cs"]
    assert (table["median_wall_s"] > 0).all() and (table["peak_rss_mb"] > 10).all()
    assert sorted(table["ratio_to_fastest_in_group"].round(12))[0] == 1.0
    assert json.loads((out / "bench.json").read_text())["cases"][0]["case"] == "sag_me"
    assert (out / "bench.png").read_bytes()[:4] == b"\x89PNG"
    assert "sag_cs" in capsys.readouterr().out


def test_bench_summary_keys_and_scaling_exponent():
    from cablerobots.studies.bench import summary

    rows = [{"case": "cablar_cs", "median_wall_s": 2.0, "simulated_s": 70.0, "steps": 10, "jacobians": 9,
             "lu_factorisations": 10, "flops_per_rhs": 1234},
            {"case": "cosim_1khz", "median_wall_s": 0.5, "simulated_s": 1.0},
            {"case": "export_sag", "median_wall_s": 9.0, "model": "CableRobots.Examples.SagTest",
             "stage_flatten_s": 1.0, "stage_translate_s": 2.0, "stage_generate_s": 0.5, "stage_compile_s": 5.0},
            {"case": "scipy_reference", "median_wall_s": 30.0, "speedup_vs_scipy": 40.0}]
    # time per simulated second exactly proportional to nElm^1.1
    rows += [{"case": f"sag_nelm_{n}", "nelm": n, "median_wall_s": 0.01 * n ** 1.1 * 10.0, "simulated_s": 10.0}
             for n in (2, 5, 10)]
    head = summary(pd.DataFrame(rows), quick=True)
    for key in ("real_time_factor_cs", "real_time_factor_cs_series", "real_time_factor_me",
                "real_time_factor_cosim_1khz", "build_time_s", "speedup_vs_scipy", "scaling_exponent",
                "flops_per_rhs", "solver_steps", "jacobians", "lu_factorisations"):
        assert key in head, key
    assert head["real_time_factor_cs"] == 35.0 and head["real_time_factor_cosim_1khz"] == 2.0
    assert head["real_time_factor_me"] is None and head["real_time_factor_cs_series"] is None
    assert abs(head["scaling_exponent"] - 1.1) < 1e-9
    assert head["build_time_s"]["code_generation_s"] == 2.5 and head["build_time_s"]["compilation_s"] == 5.0
    counts = (head["solver_steps"], head["jacobians"], head["lu_factorisations"], head["flops_per_rhs"])
    assert counts == (10, 9, 10, 1234)
    assert head["speedup_vs_scipy"] == 40.0
