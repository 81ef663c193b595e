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
