"""Interference along a run (studies/run_interference.py) from a recording of the variables the
animation records, on a hand-made recording whose distances are known in closed form: two
horizontal cables 0.2 m apart, the upper one sagging 5 cm at its lumped mass next to the platform."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablerobots.animation import recorded_variables
from cablerobots.errors import InputError
from cablerobots.studies.run_interference import interference_figure, interference_summary, run_interference

NELM = 3
GAP_M = 0.2  # between the two cables
SAG_M = 0.05  # of cable 1's mass next to the platform
DIAMETER_M = 0.18  # straight: 2 cm apart; sagging: touching


def recording() -> pd.DataFrame:
    """Platform at the origin, level; cable i from (0, 0.5, z_i) to its pulley (0, 4.5, z_i),
    z = +-0.1 m; masses at y = 3.5, 2.5, 1.5 (the FMU numbers them from the pulley); the start
    recorded twice, as fmpy does after an event at t = 0."""
    heights = (0.5 * GAP_M, -0.5 * GAP_M)
    row = {}
    for i, z in enumerate(heights, 1):
        row.update({f"pulley[{i}].r[{k}]": v for k, v in zip((1, 2, 3), (0.0, 4.5, z))})
        row.update({f"platform.pP[{i},{k}]": v for k, v in zip((1, 2, 3), (0.0, 0.5, z))})
        for j, y in enumerate((3.5, 2.5, 1.5), 1):
            sag = SAG_M if (i == 1 and j == NELM) else 0.0
            row.update({f"cable[{i}].cable.elm[{j}].mass.r[{k}]": v for k, v in zip((1, 2, 3), (0.0, y, z - sag))})
        row[f"cable[{i}].T"] = 10.0
    row.update({f"platform.r[{k}]": 0.0 for k in (1, 2, 3)})
    row.update({f"platform.R[{i},{j}]": float(i == j) for i in (1, 2, 3) for j in (1, 2, 3)})
    frame = pd.DataFrame([row] * 3)
    frame.insert(0, "time", [0.0, 0.0, 0.01])
    assert sorted(frame.columns[1:]) == sorted(recorded_variables(2, NELM))
    return frame


def test_straight_and_sagging_distances_are_the_closed_form_ones():
    found = run_interference(recording(), 2, NELM, DIAMETER_M)
    assert found.time_s.tolist() == [0.0, 0.01]
    np.testing.assert_allclose(found.straight.pair_distance_m, GAP_M, rtol=1e-12)
    # the sagging mass comes SAG_M closer to the lower cable
    np.testing.assert_allclose(found.sagging.pair_distance_m, GAP_M - SAG_M, rtol=1e-12)
    # the platform box is the segment y = 0.5, |z| <= 0.1 m; 5 cm of cable left out next to it:
    # a straight cable ends 5 cm from it, the sagging one 5 cm along its first, inclined segment
    np.testing.assert_allclose(found.straight.platform_distance_m, 0.05, rtol=1e-12)
    first = np.hypot(1.0, SAG_M)
    np.testing.assert_allclose(found.sagging.platform_distance_m[:, 0], 0.05 / first, rtol=1e-12)
    np.testing.assert_allclose(found.sagging.platform_distance_m[:, 1], 0.05, rtol=1e-12)


def test_summary_reports_both_geometries_their_difference_and_contact(tmp_path):
    summary = interference_summary(run_interference(recording(), 2, NELM, DIAMETER_M))
    straight, sagging = summary["straight"], summary["sagging"]
    assert straight["closest_pair"] == [1, 2] and sagging["closest_pair"] == [1, 2]
    assert straight["min_pair_clearance_m"] == pytest.approx(GAP_M - DIAMETER_M)
    assert sagging["min_pair_clearance_m"] == pytest.approx(GAP_M - SAG_M - DIAMETER_M)
    assert straight["pair_contact_time_s"] == 0.0 and sagging["pair_contact_time_s"] == pytest.approx(0.01)
    assert summary["sagging_minus_straight"]["min_pair_distance_m"] == pytest.approx(-SAG_M)
    assert summary["pairs"] == [{"cables": [1, 2], "straight_min_m": pytest.approx(GAP_M),
                                 "sagging_min_m": pytest.approx(GAP_M - SAG_M),
                                 "max_abs_difference_m": pytest.approx(SAG_M)}]
    assert summary["cable_diameter_m"] == [DIAMETER_M, DIAMETER_M] and summary["samples"] == 2
    path = interference_figure(run_interference(recording(), 2, NELM, DIAMETER_M), "test", tmp_path / "f.png")
    assert path.read_bytes()[:4] == b"\x89PNG"


def test_a_recording_without_the_lumped_masses_is_refused():
    with pytest.raises(InputError, match="the recording lacks cable"):
        run_interference(recording().drop(columns=["cable[1].cable.elm[2].mass.r[3]"]), 2, NELM, DIAMETER_M)
