"""The runs table of a sweep without FMUs: the rows wait in the progress folder, and a sweep
resumes only from rows made from the same spec, FMUs and input files."""

from __future__ import annotations

import pandas as pd
import pytest

from cablerobots.errors import InputError
from cablerobots.sweep.table import PROGRESS, RunTable
from cablerobots.sweep.workers import Outcome

PLAN = pd.DataFrame({"run": [0, 1], "E": [109e9, 125e9]})
IDENTITY = {"fingerprint": "f", "spec": {}, "fmus": {"{}": "d"}, "inputs": {"trajectory": "a"}}


def _table(out, identity=IDENTITY) -> RunTable:
    return RunTable(out, PLAN, ["E"], ["error_m"], identity)


def test_rows_wait_in_the_progress_folder_and_resume_from_it(tmp_path):
    table = _table(tmp_path)
    table.record(Outcome(0, "ok", {"error_m": 1e-3}, "", 0.5))
    assert sorted(p.name for p in tmp_path.iterdir()) == [PROGRESS]
    again = _table(tmp_path)
    assert again.load() == 1 and again.finished() == {0}


@pytest.mark.parametrize(("change", "words"), [
    ({"fingerprint": "g"}, "holds the runs of another spec"),
    ({"fmus": {"{}": "e"}}, "runs made with other FMUs"),
    ({"inputs": {"trajectory": "b"}}, "runs made from other input files"),
])
def test_rows_of_another_spec_fmu_or_input_file_are_refused(tmp_path, change, words):
    _table(tmp_path).record(Outcome(0, "ok", {"error_m": 1e-3}, "", 0.5))
    with pytest.raises(InputError, match=words):
        _table(tmp_path, {**IDENTITY, **change}).load()
