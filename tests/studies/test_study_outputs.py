"""A study's output files are one unit: an interrupted study (Ctrl-C, raised from inside the run
after its first file is written) leaves none of its files, and an earlier run's files stay as
they were. The studies' simulations are replaced by quick stand-ins here; what is checked is the
writing of their files (:func:`cablerobots.output.study_outputs`)."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from cablerobots import cli, export, output
from cablerobots.output import STAGING_PREFIX, interrupts_held, study_outputs
from cablerobots.studies import bench, cablar, demo, regress, sag


def _snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative path: content)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture
def earlier_run(tmp_path) -> Path:
    """An output folder holding the files of an earlier run."""
    out = tmp_path / "out"
    (out / "sub").mkdir(parents=True)
    (out / "summary.json").write_text('{"earlier": true}\n')
    (out / "sub" / "kept.txt").write_text("earlier\n")
    return out


def _interrupt_after_first_file(monkeypatch, module, name: str, first: str) -> list[Path]:
    """Make ``module.name`` (a writer the study calls after ``first``) raise KeyboardInterrupt,
    and record that ``first`` had been written by then."""
    seen: list[Path] = []

    def interrupted(*args, **kwargs):
        paths = [a for a in list(args) + list(kwargs.values()) if isinstance(a, Path)]
        stage = paths[0].parent if paths[0].suffix else paths[0]
        seen.append(stage / first)
        assert (stage / first).is_file(), f"{first} was not written before the interruption"
        raise KeyboardInterrupt

    monkeypatch.setattr(module, name, interrupted)
    return seen


# --- the mechanism ------------------------------------------------------------------------

def test_files_of_a_finished_study_replace_the_earlier_ones_and_folders_merge(earlier_run):
    with study_outputs(earlier_run) as stage:
        (stage / "summary.json").write_text('{"new": true}\n')
        (stage / "sub").mkdir()
        (stage / "sub" / "new.txt").write_text("new\n")
    assert _snapshot(earlier_run) == {"summary.json": b'{"new": true}\n', "sub/kept.txt": b"earlier\n",
                                      "sub/new.txt": b"new\n"}


def test_an_interrupted_study_leaves_none_of_its_files(earlier_run):
    before = _snapshot(earlier_run)
    with pytest.raises(KeyboardInterrupt), study_outputs(earlier_run) as stage:
        (stage / "results.csv").write_text("time\n0\n")
        (stage / "summary.json").write_text("{}\n")
        raise KeyboardInterrupt
    assert _snapshot(earlier_run) == before
    assert not list(earlier_run.glob(f"{STAGING_PREFIX}*"))


def test_ctrl_c_while_the_files_move_waits_until_they_are_all_in_place(earlier_run, monkeypatch):
    moved = []
    real_replace = os.replace

    def replace_then_interrupt(source, target):
        real_replace(source, target)
        moved.append(Path(target).name)
        if len(moved) == 1:
            os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C after the first file moved

    monkeypatch.setattr(output.os, "replace", replace_then_interrupt)
    with pytest.raises(KeyboardInterrupt), study_outputs(earlier_run) as stage:
        for name in ("a.csv", "b.png", "summary.json"):
            (stage / name).write_text(name)
    assert moved == ["a.csv", "b.png", "summary.json"]
    assert (earlier_run / "summary.json").read_text() == "summary.json"


def test_interrupts_held_raises_after_the_block():
    # Python's own handler, as a terminal starts it (a background job of a script starts it with
    # SIGINT ignored, and interrupts_held restores whatever was there)
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        done = []
        with pytest.raises(KeyboardInterrupt), interrupts_held():
            os.kill(os.getpid(), signal.SIGINT)
            done.append(True)
        assert done == [True]
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, before)


# --- every study ----------------------------------------------------------------------------

def _sag_stand_ins(monkeypatch):
    monkeypatch.setattr(sag, "sag_fmu", lambda *a, **k: Path("SagTest.fmu"))
    monkeypatch.setattr(sag, "default_parameters", lambda fmu: {"cRot": 1.5, "mSpec": 0.0135, "T": 6.0})
    monkeypatch.setattr(sag, "settle_curve", lambda fmu, lengths, *a, **k: [
        sag.SettledSag(0.030, 10.0, 10.0, 80.0) for _ in lengths])  # 30 mm at every length
    return sag


def test_sag_interrupted_after_sag_csv_leaves_nothing(earlier_run, monkeypatch, capsys):
    sag = _sag_stand_ins(monkeypatch)
    seen = _interrupt_after_first_file(monkeypatch, sag, "plot", "sag.csv")
    before = _snapshot(earlier_run)
    assert cli.main(["sag", "--out", str(earlier_run)]) == 130
    assert seen and _snapshot(earlier_run) == before
    assert "nothing partial was written" in capsys.readouterr().err


def test_sag_that_finishes_writes_its_three_files(tmp_path, monkeypatch):
    sag = _sag_stand_ins(monkeypatch)
    sag.run(out=tmp_path, progress=False)
    assert sorted(_snapshot(tmp_path)) == ["sag.csv", "sag.png", "summary.json"]


def test_cablar_interrupted_after_results_csv_leaves_nothing(earlier_run, monkeypatch, capsys):
    """The case of the issue: Ctrl-C during ``cablerobots cablar`` left results.csv."""


    monkeypatch.setattr(cablar, "cablar_fmu", lambda *a, **k: Path("CABLAR.fmu"))
    monkeypatch.setattr(cablar, "feedforward", lambda *a, **k: SimpleNamespace(tensions_n=np.array([6.0, 60.0])))
    monkeypatch.setattr(cablar, "run_open_loop", lambda *a, **k: pd.DataFrame({"time": [0.0, 1.0]}))
    monkeypatch.setattr(cablar, "results_table", lambda raw, trajectory: pd.DataFrame({"time": [0.0, 1.0]}))
    monkeypatch.setattr(cablar, "summarize", lambda *a, **k: {"any_nan": False})
    monkeypatch.setattr(cablar, "run_interference", lambda *a, **k: None)
    monkeypatch.setattr(cablar, "interference_summary", lambda *a, **k: {})
    seen = _interrupt_after_first_file(monkeypatch, cablar, "write_figures", "results.csv")
    before = _snapshot(earlier_run)
    assert cli.main(["cablar", "--out", str(earlier_run)]) == 130
    assert seen and _snapshot(earlier_run) == before
    assert "nothing partial was written" in capsys.readouterr().err


def test_regress_interrupted_after_its_report_leaves_nothing(earlier_run, monkeypatch, tmp_path):
    references = _one_reference(tmp_path, regress)
    monkeypatch.setattr(regress, "select_cases", lambda cases, models: [_case(regress, "A", 1.0)])
    seen = _interrupt_after_first_file(monkeypatch, output, "write_json", "report.html")
    before = _snapshot(earlier_run)
    with pytest.raises(KeyboardInterrupt):
        regress.run(out=earlier_run, references=references, progress=lambda message: None)
    assert seen and _snapshot(earlier_run) == before


def test_regress_update_interrupted_rewrites_no_reference(earlier_run, monkeypatch, tmp_path):
    """Two cases updated; Ctrl-C while the second runs: the first case's reference is kept too."""

    references = _one_reference(tmp_path, regress, names=("A", "B"))
    before_references, before_out = _snapshot(references), _snapshot(earlier_run)

    def interrupted(settings):
        raise KeyboardInterrupt

    cases = [_case(regress, "A", 2.0), regress.Case("B", "interrupted", interrupted)]
    monkeypatch.setattr(regress, "select_cases", lambda cases_, models: cases)
    with pytest.raises(KeyboardInterrupt):
        regress.run(out=earlier_run, references=references, update=True, progress=lambda message: None)
    assert _snapshot(references) == before_references and _snapshot(earlier_run) == before_out
    monkeypatch.setattr(regress, "select_cases", lambda cases_, models: cases[:1])
    regress.run(out=earlier_run, references=references, update=True, progress=lambda message: None)
    assert _snapshot(references) != before_references  # an update that finishes does rewrite it


def _case(regress, name: str, scale: float):
    frame = pd.DataFrame({"time": np.linspace(0, 1, 11), "y": scale * np.linspace(0, 1, 11)})
    return regress.Case(name, "stand-in", lambda settings: frame)


def _one_reference(tmp_path: Path, regress, names=("A",)) -> Path:
    references = tmp_path / "references"
    for name in names:
        folder = regress.case_folder(name, references)
        folder.mkdir(parents=True)
        (folder / regress.SIGNALS_FILE).write_text("time\ny\n")
        pd.DataFrame({"time": np.linspace(0, 1, 11), "y": np.linspace(0, 1, 11)}).to_csv(
            regress.reference_path(name, references), index=False)
    return references


def test_bench_interrupted_in_its_second_case_leaves_nothing(earlier_run, monkeypatch):
    calls = []

    def case(name, fmu_dir, work, options):
        calls.append(name)
        if len(calls) > 1:
            assert (work.parent / "bench.json").is_file()  # written after the first case
            raise KeyboardInterrupt
        return {"wall_s": 1.0, "peak_rss_mb": 10.0}

    monkeypatch.setattr(bench, "_in_subprocess", case)
    before = _snapshot(earlier_run)
    with pytest.raises(KeyboardInterrupt):
        bench.run(out=earlier_run, fmu_dir=earlier_run / "fmus", repeat=1, cases=["sag_me", "sag_cs"])
    assert len(calls) == 2 and _snapshot(earlier_run) == before


def test_demo_interrupted_after_the_sag_study_leaves_nothing(earlier_run, monkeypatch):
    monkeypatch.setattr(export, "ensure_fmus", lambda library, requests, *a, **k: [Path("x.fmu")] * len(requests))
    real_sag_run = sag.run

    def quick_sag(out, **kwargs):
        _sag_stand_ins(monkeypatch)
        return real_sag_run(out=out, progress=False)

    def interrupted(**kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(sag, "run", quick_sag)
    monkeypatch.setattr(cablar, "run", interrupted)
    before = _snapshot(earlier_run)
    with pytest.raises(KeyboardInterrupt):
        demo.run(earlier_run)
    assert _snapshot(earlier_run) == before
