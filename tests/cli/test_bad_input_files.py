"""Bad files and folders: FMUs that are truncated, not a zip or of another model, stale FMUs,
libraries and models that do not exist, output folders that cannot be created or written,
a full disk, a read-only source tree. One line each, the documented exit code, nothing
half-written left behind."""

from __future__ import annotations

import errno
import math
import os
import tempfile
import zipfile
from pathlib import Path

import pandas as pd
import pytest

from cablerobots.errors import InputError
from cablerobots.export import export_fmu_report
from cablerobots.fmu import simulate, variables
from cablerobots.output import save_figure, write_csv
from tests.support.cli import (
    BAD_INPUT,
    EXPORT_FAILED,
    WRITE_FAILED,
    assert_one_line_error,
    cli,
    export_source,
    leftovers,
)

TINY = ("model Tiny\n  parameter Real k = 2;\n  output Real x(start = 1, fixed = true);\nequation\n"
        "  der(x) = -k*x;\nend Tiny;\n")


@pytest.fixture(scope="module")
def tiny_fmu(tmp_path_factory) -> Path:
    return export_source(tmp_path_factory.mktemp("tiny"), "Tiny", TINY)


@pytest.mark.parametrize("damage, words", [
    ("truncated", ["is not a readable FMU", "rebuild it"]),
    ("not_a_zip", ["is not a readable FMU", "rebuild it"]),
    ("no_model_description", ["is not a readable FMU"]),
    ("missing", ["does not exist", "cablerobots export"]),
])
def test_damaged_fmu_is_refused_with_one_line(tiny_fmu, tmp_path, damage, words):
    bad = tmp_path / "Tiny.fmu"
    if damage == "truncated":
        bad.write_bytes(tiny_fmu.read_bytes()[: tiny_fmu.stat().st_size // 2])
    elif damage == "not_a_zip":
        bad.write_text("this is not an FMU\n")
    elif damage == "no_model_description":
        with zipfile.ZipFile(bad, "w") as archive:
            archive.writestr("readme.txt", "empty")
    for call in (lambda: simulate(bad, "cs"), lambda: variables(bad)):
        with pytest.raises(InputError) as err:
            call()
        assert "\n" not in str(err.value) and all(w in str(err.value) for w in words), err.value


def test_fmu_of_another_model_is_refused_naming_the_variable(tiny_fmu):
    """The CABLAR start values and outputs on the Tiny FMU: the first unknown name is named."""

    with pytest.raises(InputError, match=r"Tiny.fmu has no variable 'rB_0\[1\]'"):
        simulate(tiny_fmu, "me", start_values={"rB_0[1]": 0.4})
    with pytest.raises(InputError, match=r"Tiny.fmu has no variable 'r\[1\]' to record"):
        simulate(tiny_fmu, "cs", outputs=["x", "r[1]"])


def test_fmu_without_the_requested_interface(tmp_path):
    cs_only = export_source(tmp_path, "Tiny", TINY, fmi_type="cs")
    with pytest.raises(InputError, match="Tiny.fmu has no Model Exchange interface"):
        simulate(cs_only, "me")


def test_stale_fmu_beside_newer_sources_is_rebuilt(tmp_path, no_fmu_cache):
    source = tmp_path / "src" / "Tiny.mo"
    source.parent.mkdir()
    source.write_text(TINY)
    first = export_fmu_report(source, "Tiny", tmp_path / "out", backend="builtin", force=False)
    again = export_fmu_report(source, "Tiny", tmp_path / "out", backend="builtin", force=False)
    assert first.rebuilt and not again.rebuilt
    source.write_text(TINY.replace("k = 2", "k = 3"))
    changed = export_fmu_report(source, "Tiny", tmp_path / "out", backend="builtin", force=False)
    assert changed.rebuilt
    assert simulate(changed.fmu, "cs", stop_time=1.0)["x"].iloc[-1] == pytest.approx(math.exp(-3), rel=1e-4)


@pytest.mark.parametrize("library, model, code, words", [
    ("{tmp}/nowhere.mo", "Tiny", BAD_INPUT, ["nowhere.mo does not exist"]),
    ("{tmp}/src/Tiny.mo", "Other", BAD_INPUT, ["model Other not found"]),
    ("{tmp}/src/Broken.mo", "Broken", EXPORT_FAILED, ["Broken.mo"]),
])
def test_export_of_bad_libraries(tmp_path, capsys, library, model, code, words):
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "Tiny.mo").write_text(TINY)
    (tmp_path / "src" / "Broken.mo").write_text("model Broken\n  Real x\nequation\n  der(x) = ;\nend Broken;\n")
    code_, err = cli(capsys, "export", "--library", library.format(tmp=tmp_path), "--model", model,
                     "--out", tmp_path / "out", "--backend", "builtin")
    assert_one_line_error(code_, err, code, *words)
    assert leftovers(tmp_path / "out") == []


def test_export_reads_a_read_only_source_tree_and_writes_nothing_into_it(tmp_path, capsys):
    source = tmp_path / "ro" / "Tiny.mo"
    source.parent.mkdir()
    source.write_text(TINY)
    os.chmod(source, 0o444)
    os.chmod(source.parent, 0o555)
    try:
        code, err = cli(capsys, "export", "--library", source, "--model", "Tiny", "--out", tmp_path / "out",
                        "--backend", "builtin")
        assert code == 0, err
        assert sorted(p.name for p in source.parent.iterdir()) == ["Tiny.mo"]
    finally:
        os.chmod(source.parent, 0o755)


@pytest.mark.parametrize("where", ["a_file_in_the_way", "proc"])
def test_output_folder_that_cannot_be_created(tmp_path, capsys, where):
    """Refused before the FMU is built or anything simulated."""
    if where == "proc":
        out = Path("/proc/cablerobots-out")
    else:
        (tmp_path / "file").write_text("in the way\n")
        out = tmp_path / "file" / "out"
    code, err = cli(capsys, "sag", "--out", out, "--fmus", tmp_path / "fmus")
    assert_one_line_error(code, err, BAD_INPUT, f"output folder {out} cannot be created or written",
                          "choose another --out")
    assert not (tmp_path / "fmus").exists()


def test_output_folder_that_cannot_be_written(tmp_path, capsys, monkeypatch):
    """A folder that exists but refuses new files (as root, permissions do not stop us, so
    the refusal is simulated where the check creates its probe file)."""

    real = tempfile.mkstemp

    def refuse(*args, dir=None, **kwargs):
        if dir is not None and Path(dir) == tmp_path / "out":
            raise PermissionError(errno.EACCES, "Permission denied", str(dir))
        return real(*args, dir=dir, **kwargs)

    (tmp_path / "out").mkdir()
    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    code, err = cli(capsys, "cablar", "--out", tmp_path / "out", "--fmus", tmp_path / "fmus")
    assert_one_line_error(code, err, BAD_INPUT, "cannot be created or written", "Permission denied")


@pytest.mark.parametrize("what", ["fmu", "csv", "png"])
def test_full_disk_leaves_nothing_half_written(tmp_path, capsys, monkeypatch, what):
    """The device fills up half way through writing an FMU, a CSV or a PNG: one line naming
    the full disk, exit code 7, and neither the file nor its temporary is left."""


    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    out = tmp_path / "out"
    if what == "fmu":
        (tmp_path / "src").mkdir()
        (tmp_path / "src" / "Tiny.mo").write_text(TINY)
        real_write = zipfile.ZipFile.write

        def write_then_fill(self, filename, arcname=None, *args, **kwargs):
            real_write(self, filename, arcname, *args, **kwargs)
            if str(arcname).startswith("binaries/"):
                full()

        monkeypatch.setattr(zipfile.ZipFile, "write", write_then_fill)
        code, err = cli(capsys, "export", "--library", tmp_path / "src" / "Tiny.mo", "--model", "Tiny",
                        "--out", out, "--backend", "builtin")
        assert_one_line_error(code, err, WRITE_FAILED, "no space left on the device", "free some space")
    elif what == "csv":
        frame = pd.DataFrame({"time": range(100000), "x": 1.5})
        real_to_csv = pd.DataFrame.to_csv

        def half_then_fill(self, path, *args, **kwargs):
            real_to_csv(self.iloc[: len(self) // 2], path, *args, **kwargs)
            full()

        monkeypatch.setattr(pd.DataFrame, "to_csv", half_then_fill)
        with pytest.raises(OSError):
            write_csv(frame, out / "results.csv")
    else:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, 1])
        monkeypatch.setattr(fig, "savefig", lambda path, **kwargs: (Path(path).write_bytes(b"\x89PNG half"), full()))
        with pytest.raises(OSError):
            save_figure(fig, out / "fig.png")
        assert not plt.fignum_exists(fig.number)
    assert leftovers(out) == []
