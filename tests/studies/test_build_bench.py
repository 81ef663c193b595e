"""The build-against-robot-size cases of `cablerobots bench` (no wall-clock limits are asserted)."""

from __future__ import annotations

import pandas as pd
import pytest

from cablerobots.studies import build_bench
from cablerobots.studies.bench import CASES, summary


def test_build_cases_are_bench_cases_named_by_size():
    assert [c for c in CASES if c.startswith("build_")] == ["build_4x2", "build_8x5", "build_12x10"]
    assert build_bench.size_of("build_12x10") == (12, 10)


def test_build_exponent_is_the_slope_in_cables_times_elements():
    # build times exactly proportional to (nCables x nElm)^0.7: sizes 8, 40, 120
    rows = [{"case": f"build_{c}x{e}", "median_wall_s": 3.0 * (c * e) ** 0.7, "median_cpu_s": 2.0 * (c * e) ** 0.4}
            for c, e in build_bench.SIZES]
    head = summary(pd.DataFrame(rows), quick=False)
    assert head["build_time_s_by_size"]["8x5"] == pytest.approx(3.0 * 40 ** 0.7)
    assert head["build_time_exponent"] == pytest.approx(0.7, abs=1e-9)
    assert head["build_cpu_exponent"] == pytest.approx(0.4, abs=1e-9)


def test_build_summary_without_build_cases_is_empty():
    head = summary(pd.DataFrame([{"case": "cablar_cs", "median_wall_s": 2.0, "simulated_s": 70.0}]), quick=True)
    assert head["build_time_s_by_size"] is None and head["build_time_exponent"] is None


def test_a_build_case_builds_the_robot_cold_and_reports_its_stages(tmp_path):
    row = build_bench.measure("build_2x1", tmp_path)
    assert (row["n_cables"], row["n_elm"]) == (2, 1)
    # 2 cables of one element (r, vel: 6 states each) and the platform (r, v, q, w: 13)
    assert row["states"] == 2 * 6 + 13
    assert row["c_bytes"] > 0 and row["cpu_s"] > 0
    assert {"stage_flatten_s", "stage_translate_s", "stage_generate_s", "stage_compile_s"} <= set(row)
    assert not list(tmp_path.rglob("*.fmu"))  # the case keeps no FMU
