"""$CABLEROBOTS_FMU_CACHE: an FMU built once is copied, not rebuilt, into another folder; a changed
source or option is built anew; a forced export never reads the cache."""

from __future__ import annotations

import pytest

from cablerobots.export import FMU_CACHE_ENV, export_fmu_report

SOURCE = """model Decay
  parameter Real k = {k};
  Real x(start = 1, fixed = true);
equation
  der(x) = -k*x;
end Decay;
"""


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv(FMU_CACHE_ENV, str(folder))
    return folder


def _export(source, out, force=False, **modifiers):
    return export_fmu_report(source, "Decay", out, backend="builtin", force=force, modifiers=modifiers or None)


def test_an_fmu_built_once_is_copied_into_another_folder(tmp_path, cache):
    source = tmp_path / "Decay.mo"
    source.write_text(SOURCE.format(k=2))
    first = _export(source, tmp_path / "a")
    assert first.rebuilt and len(list(cache.glob("*.fmu"))) == 1
    second = _export(source, tmp_path / "b")
    assert not second.rebuilt
    assert second.fmu.read_bytes() == first.fmu.read_bytes()
    assert not list((tmp_path / "b").glob(".*partial"))


def test_a_changed_source_or_option_is_built_anew(tmp_path, cache):
    source = tmp_path / "Decay.mo"
    source.write_text(SOURCE.format(k=2))
    _export(source, tmp_path / "a")
    assert _export(source, tmp_path / "b", k=3).rebuilt  # another export option
    source.write_text(SOURCE.format(k=4))
    assert _export(source, tmp_path / "c").rebuilt  # another source
    assert len(list(cache.glob("*.fmu"))) == 3


def test_a_forced_export_builds_whatever_the_cache_holds(tmp_path, cache):
    source = tmp_path / "Decay.mo"
    source.write_text(SOURCE.format(k=2))
    _export(source, tmp_path / "a")
    assert _export(source, tmp_path / "b", force=True).rebuilt
