"""The cache of prepared (rewritten) library sets keeps the newest entries and never removes one
that another export may be reading."""

from __future__ import annotations

import os
import time

from cablerobots.export import libraries


def _entries(cache, ages_s):
    now = time.time()
    for k, age in enumerate(ages_s):
        entry = cache / f"entry{k:02d}"
        entry.mkdir()
        os.utime(entry, (now - age, now - age))


def test_pruning_keeps_the_newest_and_every_entry_used_within_the_hour(tmp_path):
    kept = libraries._CACHE_ENTRIES
    # the newest `kept` entries, two more used minutes ago (in use, maybe), three unused for days
    _entries(tmp_path, [60.0 * k for k in range(kept + 2)] + [86400.0 * (k + 1) for k in range(3)])
    (tmp_path / ".entry-staging").mkdir()  # an entry being written: never touched
    libraries._prune(tmp_path)
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == [".entry-staging"] + [f"entry{k:02d}" for k in range(kept + 2)]


def test_each_python_version_has_its_own_entries(tmp_path, monkeypatch):
    """The declarations are pickled: another Python may not read them (3.13 pickles paths as
    pathlib._local, which 3.11 lacks), so the entry's key carries the version."""
    library = tmp_path / "Lib.mo"
    library.write_text("package Lib\n  model M\n  end M;\nend Lib;\n")
    found = libraries.libraries_for(library, "Lib.M")
    ours = libraries.content_digest(found)
    monkeypatch.setattr(libraries.sys, "version_info", (3, 99, 0, "final", 0))
    assert libraries.content_digest(found) != ours


OUTER = "model M\n  model Part\n    outer Real k;\n  end Part;\n  Part a;\nend M;\n"


def test_the_same_library_in_another_folder_keeps_its_inner_outer_declarations(tmp_path, monkeypatch):
    """A cache entry is found by content, wherever the files are: its inner/outer declarations
    must follow them (keyed by absolute path, a copy of a model in another folder read none, and
    an outer element without inner was exported instead of refused)."""
    monkeypatch.setenv("CABLEROBOTS_LIBRARY_CACHE", str(tmp_path / "cache"))
    prepared = []
    for folder in ("first", "second"):
        source = tmp_path / folder / "M.mo"
        source.parent.mkdir()
        source.write_text(OUTER)
        prepared.append((source, libraries.prepare(libraries.libraries_for(source, "M"))))
    (first, built), (second, cached) = prepared
    assert len(list((tmp_path / "cache").iterdir())) == 1  # the second came from the cache
    assert [d.names for d in built.declarations[first]] == [["k"]]
    assert cached.declarations == {second: built.declarations[first]}
