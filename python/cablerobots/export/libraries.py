"""The Modelica libraries an export reads, found once and prepared once.

Libraries come as users give them to OMEdit: ``--library`` (repeatable: a package directory
with ``package.mo`` or a single ``.mo`` file), then the folders of ``$CABLEROBOTS_LIBRARY_PATH``
and ``$MODELICAPATH`` (``os.pathsep``-separated folders holding top-level libraries, like
``Modelica/``, ``ModelicaServices/`` and ``Complex.mo`` of the Modelica Standard Library). An
export reads the library its model belongs to and, transitively, every library whose name
those sources use.

rumoca is given the libraries rewritten around its limits (:mod:`.source_rewrite`). The
rewritten copy of a set of libraries is kept in a cache keyed by the content of every file of
the set and by the rewriting code, so the 2 508 files of the MSL are rewritten and copied once,
not at every export, and rumoca finds them at the same path (its own parse cache then hits).
"""

from __future__ import annotations

import hashlib
import os
import pickle
import re
import shutil
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from . import source_rewrite
from .source_rewrite import (
    InnerOuterDeclaration,
    discrete_type_names,
    inner_names,
    rewrite_end_subscripts,
    rewrite_flow_outside_connectors,
    rewrite_inner_outer,
    rewrite_modified_function_calls,
    rewrite_record_assignments,
    rewrite_reinit_branches,
)

PATH_ENVS = ("CABLEROBOTS_LIBRARY_PATH", "MODELICAPATH")
CACHE_ENV = "CABLEROBOTS_LIBRARY_CACHE"
_CACHE_ENTRIES = 8  # prepared library sets kept (newest first)
_IN_USE_S = 3600.0  # an entry used this recently may be in use: never pruned
# bump when rewritten() or what a cache entry holds changes (source_rewrite.py is hashed itself)
_LAYOUT = "2"  # 2: declarations stored by place in the set, not by absolute path
_NOT_COPIED = ("*.fmu", "__pycache__", ".git")


@dataclass(frozen=True)
class Library:
    """A top-level Modelica library: its name and its package folder or ``.mo`` file."""

    name: str
    path: Path

    @property
    def files(self) -> list[Path]:
        """Every Modelica source file of the library."""
        return sorted(self.path.rglob("*.mo")) if self.path.is_dir() else [self.path]

    @property
    def top(self) -> Path:
        """The file that declares the library's top-level class."""
        return self.path / "package.mo" if self.path.is_dir() else self.path


@dataclass
class PreparedLibraries:
    """A set of libraries as rumoca reads them: ``roots`` (one folder per library), the file
    of each library rumoca loads (``tops``), the rewritten texts by the user's path, the
    inner/outer declarations the rewriting removed, and the path rumoca reads of each file."""

    libraries: list[Library]
    roots: list[Path]
    tops: dict[str, Path]
    texts: dict[Path, str]
    declarations: dict[Path, list[InnerOuterDeclaration]]
    copies: dict[str, Path]


def library_entry(path: Path | str) -> Library:
    """A library given by its package folder or ``.mo`` file."""
    path = Path(path).resolve()
    if path.is_file():
        if path.suffix != ".mo":
            raise InputError(f"library {path} is not a .mo file or a package directory")
        return Library(path.stem, path)
    if path.is_dir():
        if not (path / "package.mo").is_file():
            raise InputError(f"library directory {path} has no package.mo")
        return Library(path.name, path)
    raise InputError(f"library {path} does not exist")


def path_libraries(environ: dict[str, str] | None = None) -> list[Library]:
    """The libraries in the folders of ``$CABLEROBOTS_LIBRARY_PATH`` then ``$MODELICAPATH``
    (the first of a name wins, as in Modelica's library path)."""
    variables: Mapping[str, str] = os.environ if environ is None else environ
    found: dict[str, Library] = {}
    for env in PATH_ENVS:
        for entry_text in filter(None, variables.get(env, "").split(os.pathsep)):
            folder = Path(entry_text)
            if not folder.is_dir():
                continue
            for entry in sorted(folder.iterdir()):
                if entry.is_dir() and (entry / "package.mo").is_file():
                    found.setdefault(entry.name, Library(entry.name, entry.resolve()))
                elif entry.suffix == ".mo" and entry.is_file():
                    found.setdefault(entry.stem, Library(entry.stem, entry.resolve()))
    return list(found.values())


def as_library_list(library: Path | str | Sequence[Path | str]) -> list[Path]:
    """``library`` (one path or several) as a list of paths."""
    if isinstance(library, (str, Path)):
        return [Path(library)]
    return [Path(p) for p in library]


def libraries_for(library: Path | str | Sequence[Path | str], model: str) -> list[Library]:
    """The libraries an export of ``model`` reads: the one it belongs to first (the first
    given when none is named like it, a single ``.mo`` file holding a model of its own), then
    every library, given or on the library path, whose name the sources read so far use."""
    given = [library_entry(p) for p in as_library_list(library)]
    if not given:
        raise InputError("no Modelica library given")
    available: dict[str, Library] = {}
    for entry in given + path_libraries():
        available.setdefault(entry.name, entry)
    top = model.split(".")[0]
    first = available.get(top) or given[0]
    chosen = [first]
    others = [e for e in available.values() if e is not first]
    todo = [first]
    while todo and others:
        texts = [_COMMENT_OR_STRING.sub(" ", p.read_text(encoding="utf-8", errors="replace"))
                 for p in todo.pop().files]
        used = [e for e in others if _uses(texts, e.name)]
        for entry in used:
            others.remove(entry)
            chosen.append(entry)
            todo.append(entry)
    # a library given explicitly is always read (a user's file may name it only in a modifier)
    chosen += [e for e in given if e not in chosen]
    # in an order of their names (one cache entry however they were given)
    return [first] + sorted(chosen[1:], key=lambda e: e.name)


_COMMENT_OR_STRING = re.compile(r"//[^\n]*|/\*.*?\*/|\"(?:[^\"\\]|\\.)*\"", re.S)


def _uses(texts: list[str], name: str) -> bool:
    """Whether ``texts`` (code with comments and strings blanked) name ``name``."""
    pattern = re.compile(rf"(?<![\w.]){re.escape(name)}\b")
    return any(pattern.search(text) for text in texts)


def cache_dir() -> Path:
    """Where prepared library sets are kept: $CABLEROBOTS_LIBRARY_CACHE, else
    ~/.cache/cablerobots/libraries ($XDG_CACHE_HOME respected)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "cablerobots" / "libraries"


def content_digest(libraries: list[Library]) -> str:
    """Hash of every file of ``libraries`` (names, relative paths, bytes) and of the code that
    rewrites them (source_rewrite.py, and ``_LAYOUT`` for this module): what a prepared copy is
    built from; and the Python version, whose pickle of the declarations another version may not
    read (3.13's paths pickle as ``pathlib._local``, which 3.11 lacks)."""
    h = hashlib.sha256(f"{_LAYOUT}|python{sys.version_info[0]}.{sys.version_info[1]}".encode())
    h.update(Path(source_rewrite.__file__).read_bytes())
    for library in libraries:
        h.update(f"\0{library.name}\0{library.path.is_dir()}".encode())
        for path in library.files:
            h.update(str(path.relative_to(library.path.parent)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def rewritten(text: str) -> str:
    """A file as rumoca should read it: `end` subscripts made explicit, reinit of one variable
    in several when-branches moved into a when-equation of its own, `flow` outside connectors
    dropped, record-valued assignments of algorithms made equations (see source_rewrite.py)."""
    text = rewrite_reinit_branches(rewrite_end_subscripts(text))
    return rewrite_record_assignments(rewrite_flow_outside_connectors(text))


def _rewrite_all(libraries: list[Library]) -> tuple[dict[Path, str], dict[Path, list[InnerOuterDeclaration]]]:
    """The rewritten text of every file of ``libraries`` (outer elements made inputs; the
    lines stay where they were) and the inner/outer declarations that removed."""
    files = [path for library in libraries for path in library.files]
    texts = {p: rewritten(p.read_text(encoding="utf-8", errors="replace")) for p in files}
    texts = rewrite_modified_function_calls(texts)
    discrete = discrete_type_names(list(texts.values()))
    inners = inner_names(list(texts.values()))
    declarations = {}
    for path, text in texts.items():
        texts[path], declarations[path] = rewrite_inner_outer(text, discrete, inners)
    return texts, declarations


def prepare(libraries: list[Library]) -> PreparedLibraries:
    """``libraries`` rewritten, from the cache when a copy of the same content is there."""
    digest = content_digest(libraries)
    entry = cache_dir().resolve() / digest[:32]
    if not (entry / "declarations.pickle").is_file():
        texts, declarations = _rewrite_all(libraries)
        _store(entry, libraries, texts, declarations)
    else:
        with open(entry / "declarations.pickle", "rb") as handle:
            stored = pickle.load(handle)
        # the same content may lie elsewhere now (another folder, a pytest tmp_path): stored by
        # the place of a file in its library, found again by it
        declarations = {path: stored[_place(k, library, path)]
                        for k, library in enumerate(libraries) for path in library.files}
        texts = {path: _copy_of(entry, library, path).read_text(encoding="utf-8")
                 for library in libraries for path in library.files}
        os.utime(entry)  # most recently used
    copies = {str(_copy_of(entry, library, path)): path for library in libraries for path in library.files}
    tops = {library.name: _copy_of(entry, library, library.top) for library in libraries}
    roots = [entry / str(k) for k in range(len(libraries))]
    return PreparedLibraries(libraries, roots, tops, texts, declarations, copies)


def _place(index: int, library: Library, path: Path) -> tuple[int, str]:
    """Where a file lies in a set of libraries, wherever the set is: the library's index and
    the file's path inside it (what the content digest hashes, not the absolute path)."""
    return index, path.relative_to(library.path.parent).as_posix()


def _copy_of(entry: Path, library: Library, path: Path) -> Path:
    """Where the prepared copy of ``path`` (a file of ``library``) lies in a cache entry: each
    library in a folder of its own (rumoca reads every sibling of what it loads)."""
    index = int(_index_file(entry).get(library.name, -1))
    return entry / str(index) / path.relative_to(library.path.parent)


def _index_file(entry: Path) -> dict[str, int]:
    names = (entry / "libraries.txt").read_text().split()
    return {name: k for k, name in enumerate(names)}


def _store(entry: Path, libraries: list[Library], texts: dict[Path, str],
           declarations: dict[Path, list[InnerOuterDeclaration]]) -> None:
    """Write a cache entry whole or not at all: built in a temporary folder beside it, then
    renamed (a concurrent export building the same entry loses the rename and keeps its own)."""
    entry.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{entry.name}-", dir=entry.parent))
    try:
        for k, library in enumerate(libraries):
            folder = staging / str(k)
            folder.mkdir()
            if library.path.is_dir():
                shutil.copytree(library.path, folder / library.path.name,
                                ignore=shutil.ignore_patterns(*_NOT_COPIED, "*.mo"))
            for path in library.files:
                copy = folder / path.relative_to(library.path.parent)
                copy.parent.mkdir(parents=True, exist_ok=True)
                copy.write_text(texts[path], encoding="utf-8")
        (staging / "libraries.txt").write_text("\n".join(lib.name for lib in libraries) + "\n")
        with open(staging / "declarations.pickle", "wb") as handle:
            pickle.dump({_place(k, library, path): declarations[path]
                         for k, library in enumerate(libraries) for path in library.files}, handle)
        try:
            os.rename(staging, entry)
        except OSError:  # another export stored the same entry first
            shutil.rmtree(staging, ignore_errors=True)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    _prune(entry.parent)


def _prune(cache: Path) -> None:
    """Keep the newest entries, and any used within the last hour: an entry another export is
    reading (its rumoca load takes minutes; ``prepare`` touched it as it started) is never
    removed under it."""
    entries = sorted((p for p in cache.iterdir() if p.is_dir() and not p.name.startswith(".")),
                     key=lambda p: p.stat().st_mtime, reverse=True)
    now = time.time()
    for old in entries[_CACHE_ENTRIES:]:
        if now - old.stat().st_mtime > _IN_USE_S:
            shutil.rmtree(old, ignore_errors=True)
