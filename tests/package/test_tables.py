"""The paper's tables as package data: shapes, units, and the transcription itself.

Every value of Tables 1, 2, 4 and 6 (and the printed figures of Table 3) is compared with the
numbers parsed from the paper's own text: its tables, verbatim, are kept beside this test
(data/othman2018_tables.txt, with source and licence). Where the whole paper is available
(/work/shared/paper), that excerpt is checked against it too.
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from cablerobots import tables

PAPER_TEXT = Path("/work/shared/paper/othman2018-dynamic-cable-model.txt")
TABLES_EXCERPT = Path(__file__).parent / "data" / "othman2018_tables.txt"
#: The excerpt's sections: (first words, the words that follow it in the paper).
SECTIONS = [("Table 1.", "Table 2."), ("Table 2.", "Table 3."), ("Table 3.", "Table 4."),
            ("Table 4.", "For simplification"), ("Table 6.", "4.3.")]
_NUMBER = re.compile(r"-?\d+\.\d+")


# ----------------------------------------------------------------------------- paper parsing
@pytest.fixture(scope="module")
def paper() -> str:
    """The paper's tables as printed (the excerpt; its comment lines dropped)."""
    text = TABLES_EXCERPT.read_text(encoding="utf-8")
    return "\n".join(line for line in text.splitlines() if not line.startswith("#")) + "\n4.3.\n"


def test_the_kept_tables_are_the_papers_text_verbatim():
    if not PAPER_TEXT.is_file():
        pytest.skip(f"the whole paper is not available at {PAPER_TEXT}; the kept excerpt is used as it is")
    full = PAPER_TEXT.read_text(encoding="utf-8")
    kept = TABLES_EXCERPT.read_text(encoding="utf-8")
    for start, end in SECTIONS:
        assert _section(full, start, end).rstrip() in kept, start


def _section(text: str, start: str, end: str) -> str:
    """The text from ``start`` to the next ``end`` after it."""
    begin = text.index(start)
    return text[begin : text.index(end, begin + len(start))]


def _rows(section: str, label: str, n_values: int) -> np.ndarray:
    """Numbers of the lines starting with ``label`` that carry ``n_values`` decimals."""
    rows = []
    for line in section.splitlines():
        line = line.strip()
        if not line.startswith(label):
            continue
        values = _NUMBER.findall(line)
        if len(values) == n_values:
            rows.append([float(v) for v in values])
    return np.array(rows)


def _numeric_rows(section: str, n_values: int) -> np.ndarray:
    """Lines that consist of exactly ``n_values`` decimal numbers and nothing else."""
    rows = []
    for line in section.splitlines():
        values = _NUMBER.findall(line)
        if len(values) == n_values and _NUMBER.sub("", line).strip() == "":
            rows.append([float(v) for v in values])
    return np.array(rows)


# ----------------------------------------------------------------------------- shapes, units
def test_pulley_and_platform_tables_have_eight_cables_of_three_coordinates():
    assert tables.pulley_points().shape == (8, 3)
    assert tables.platform_points().shape == (8, 3)


def test_trajectory_table_has_thirteen_points_all_at_x_zero():
    points = tables.trajectory_points()
    assert points.shape == (13, 3)
    assert np.all(points[:, 0] == 0.0)


def test_all_pulleys_lie_in_the_plane_x_0_4():
    assert np.all(tables.pulley_points()[:, 0] == 0.4)


def test_table4_repeats_p2_as_p5_and_p4_as_p7():
    points = tables.trajectory_points()
    np.testing.assert_array_equal(points[1], points[4])
    np.testing.assert_array_equal(points[3], points[6])
    assert len({tuple(p) for p in points}) == 11


def test_sag_table_has_nine_rows_and_the_documented_columns():
    sag = tables.sag_table()
    assert list(sag.columns) == ["length_m", "experiment_mm", "paper_sim_mm", "paper_abs_error_mm"]
    assert len(sag) == 9
    np.testing.assert_allclose(
        sag["length_m"], [0.90, 1.15, 1.40, 1.65, 1.90, 2.15, 2.40, 2.65, 3.00]
    )


def test_cable_properties_are_table3_in_si_units():
    props = tables.cable_properties()
    assert props.youngs_modulus_min_pa == pytest.approx(109e9)
    assert props.youngs_modulus_max_pa == pytest.approx(132e9)
    assert props.density_min_kg_m3 == 970.0
    assert props.density_max_kg_m3 == 980.0
    assert props.area_m2 == pytest.approx(19.635e-6, rel=1e-12)
    assert props.damping_n_s_m == 10.0
    assert props.diameter_m == 0.005


def test_table3_area_is_the_area_of_the_5_mm_diameter():
    props = tables.cable_properties()
    assert props.area_m2 == pytest.approx(np.pi / 4 * props.diameter_m**2, rel=1e-4)


def test_csv_files_have_no_comment_lines():
    data = resources.files("cablerobots").joinpath("data")
    names = [
        tables.PULLEYS_CSV,
        tables.PLATFORM_POINTS_CSV,
        tables.CABLE_PROPERTIES_CSV,
        tables.TRAJECTORY_CSV,
        tables.SAG_CSV,
    ]
    for name in names:
        lines = data.joinpath(name).read_text(encoding="utf-8").splitlines()
        assert not any(line.lstrip().startswith("#") for line in lines), name


# ----------------------------------------------------------------------------- sag facts
def test_paper_abs_error_column_is_experiment_minus_simulation():
    sag = tables.sag_table()
    np.testing.assert_allclose(
        sag["paper_abs_error_mm"], (sag["experiment_mm"] - sag["paper_sim_mm"]).abs(), atol=1e-3
    )


def test_experimental_sag_follows_power_law_2_1192_L_to_2_2181():
    sag = tables.sag_table()
    fit = 2.1192 * sag["length_m"] ** 2.2181
    assert np.max(np.abs(fit - sag["experiment_mm"])) < 0.002


# ----------------------------------------------------------------------------- transcription
def test_table1_matches_paper_text(paper):
    section = _section(paper, "Table 1.", "Table 2.")
    printed = _rows(section, "bB_", 3)
    assert printed.shape == (8, 3)
    np.testing.assert_array_equal(tables.pulley_points(), printed)


def test_table2_matches_paper_text(paper):
    section = _section(paper, "Table 2.", "Table 3.")
    printed = _rows(section, "pP_", 3)
    assert printed.shape == (8, 3)
    np.testing.assert_array_equal(tables.platform_points(), printed)


def test_table3_matches_paper_text(paper):
    section = _section(paper, "Table 3.", "Table 4.")
    # Printed as ranges and single values; check each printed figure is present.
    for printed in ["109 - 132 GPa", "970 - 980", "19.635 \\times 10^{-6}", "10 N.s/m", "0.005 m"]:
        assert printed in section, printed


def test_table4_matches_paper_text(paper):
    section = _section(paper, "Table 4.", "Table 6.")
    # Labels are OCR-mangled in places (P_{I}, P_{g}); rows are taken in order of appearance.
    printed = _rows(section, "P_", 3)
    assert printed.shape == (13, 3)
    np.testing.assert_array_equal(tables.trajectory_points(), printed)


def test_table6_matches_paper_text(paper):
    section = _section(paper, "Table 6.", "4.3.")
    printed = _numeric_rows(section, 4)
    assert printed.shape == (9, 4)
    sag = tables.sag_table()
    np.testing.assert_array_equal(sag.to_numpy(), printed)
