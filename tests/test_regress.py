"""Regression comparison against the stored reference results (`cablerobots regress`)."""

from __future__ import annotations

import shutil

import pandas as pd
import pytest

from cablerobots.cli import main
from cablerobots.errors import InputError
from cablerobots.library import default_library
from cablerobots.studies import regress
from library_fmus import fmu_dir

FAST = ["CableRobots.Examples.SagTest", "CableRobots.Examples.PayOut"]


def test_examples_match_their_references(tmp_path):
    table, passed = regress.run(FAST, out=tmp_path, fmu_dir=fmu_dir())
    assert passed, table[~table["passed"]]
    assert set(table["model"]) == set(FAST)
    assert (tmp_path / "regress.csv").is_file() and (tmp_path / "SagTest.png").is_file()


def test_every_example_has_a_reference():
    examples = default_library() / "Examples"
    for model in (examples / "package.order").read_text().split():
        reference = regress.read_reference(examples / f"{model}.csv")
        assert len(reference) > 10 and reference.columns[0] == "time"


def test_a_changed_result_fails_and_names_the_output(tmp_path, capsys):
    references = tmp_path / "refs"
    references.mkdir()
    source = default_library() / "Examples" / "SagTest.csv"
    frame = pd.read_csv(source)
    frame.loc[len(frame) // 2, "sag"] *= 1.01  # one sample 1 % off
    frame.to_csv(references / "SagTest.csv", index=False)
    code = main(["regress", "--model", FAST[0], "--references", str(references), "--out", str(tmp_path / "o"),
                 "--fmus", str(fmu_dir())])
    printed = capsys.readouterr().out
    assert code == 1
    assert "FAIL" in printed and "SagTest.sag" in printed


def test_a_malformed_reference_is_a_one_line_error(tmp_path, capsys):
    references = tmp_path / "refs"
    references.mkdir()
    shutil.copy(default_library() / "Examples" / "SagTest.csv", references / "SagTest.csv")
    with open(references / "SagTest.csv", "a") as handle:
        handle.write("1.5,abc,2,3\n")
    code = main(["regress", "--model", FAST[0], "--references", str(references), "--out", str(tmp_path / "o"),
                 "--fmus", str(fmu_dir())])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3  # bad input (README "Exit codes")
    assert err[-1].startswith("error: reference") and "non-numeric" in err[-1]


def test_a_missing_reference_says_how_to_make_one(tmp_path):
    with pytest.raises(InputError, match="--update"):
        regress.read_reference(tmp_path / "Nothing.csv")
