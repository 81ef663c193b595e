"""Modelica -> FMU export with two backends behind one interface.

- ``openmodelica``: runs ``omc`` (``buildModelFMU``) where it is installed;
- ``builtin``: rumoca (front end) -> CasADi (our translator) -> C -> gcc, from PyPI alone.

``backend="auto"`` picks openmodelica when ``omc`` is on PATH, else builtin.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import tempfile
import time
import zipfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..errors import BackendUnavailableError, InputError
from . import openmodelica
from .frontend import EnumerationLiteral, as_modifier_value, library_sources, modelica_value
from .libraries import as_library_list
from .model import ExportReport

LibraryArgument = str | Path | Sequence[str | Path]

BACKENDS = ("auto", "builtin", "openmodelica")
#: A folder of builtin FMUs by GUID (the model, its export options and the digest of everything it
#: is built from), shared by every output folder: an FMU built once for the tests is copied, not
#: rebuilt, for ``make demo`` (CI sets it). Unset: no cache.
FMU_CACHE_ENV = "CABLEROBOTS_FMU_CACHE"
FMI_TYPES = ("me", "cs", "me_cs")


def model_identifier(model: str, modifiers: Mapping[str, Any] | None = None) -> str:
    """OpenModelica's identifier for a model (dots become underscores), with the export
    modifiers appended (``CableRobots_Examples_SagTest__nElm_7``; an enumeration literal by its
    name alone: ``CableRobots_Robots_CABLAR__stiffnessRule_series``)."""
    identifier = model.replace(".", "_")
    for name, value in (modifiers or {}).items():
        value = as_modifier_value(value)
        shown = value.literal if isinstance(value, EnumerationLiteral) else modelica_value(value)
        text = re.sub(r"[^0-9A-Za-z]+", "_", shown).strip("_")
        identifier += f"__{name.replace('.', '_')}_{text}"
    return identifier


def fmu_name(model: str, modifiers: Mapping[str, Any] | None = None) -> str:
    """The FMU file name of a model: its identifier plus ``.fmu``."""
    return model_identifier(model, modifiers) + ".fmu"


def resolve_backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise InputError(f"unknown backend {backend!r} (choose from {', '.join(BACKENDS)})")
    if backend == "auto":
        return "openmodelica" if openmodelica.available() else "builtin"
    return backend


def source_digest(library: LibraryArgument, model: str, fmi_type: str, backend: str,
                  modifiers: Mapping[str, Any] | None = None) -> str:
    """Hash of everything an FMU is built from: the Modelica sources (of every library the
    export reads), the exporter itself, and the export options. An FMU whose GUID does not
    carry it is stale."""
    options = ",".join(f"{k}={modelica_value(v)}" for k, v in (modifiers or {}).items())
    h = hashlib.sha256(f"{model}|{fmi_type}|{backend}|{options}".encode())
    for path in library_sources(library, model):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    exporter = Path(__file__).parent
    for path in sorted(exporter.glob("*.py")) + sorted((exporter / "c").glob("*.[ch]")):
        h.update(path.read_bytes())
    return h.hexdigest()


def _guid_of(fmu: Path) -> str | None:
    try:
        with zipfile.ZipFile(fmu) as archive:
            text = archive.read("modelDescription.xml").decode("utf-8", "replace")
    except (OSError, KeyError, zipfile.BadZipFile):
        return None
    start = text.find('guid="')
    return text[start + 6:text.find('"', start + 6)] if start >= 0 else None


def export_fmu(
    library: LibraryArgument,
    model: str,
    out_dir: str | Path,
    backend: str = "auto",
    fmi_type: str = "me_cs",
    *,
    modifiers: Mapping[str, Any] | None = None,
    force: bool = True,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """Export ``model`` of ``library`` to ``out_dir/<model with . as _>.fmu``; returns its path.

    ``library`` is a ``.mo`` file or a package directory with ``package.mo``, or a list of
    them (the model's own first); libraries they use are also found on
    ``$CABLEROBOTS_LIBRARY_PATH`` and ``$MODELICAPATH`` (:mod:`.libraries`). ``modifiers``
    (e.g. ``{"nElm": 7}``) set parameters at export, structural ones included; they are
    appended to the file name. With ``force=False`` an existing FMU built from the same
    sources and options is kept.
    """
    return export_fmu_report(library, model, out_dir, backend, fmi_type, modifiers=modifiers,
                             force=force, progress=progress).fmu


def export_fmu_report(
    library: LibraryArgument,
    model: str,
    out_dir: str | Path,
    backend: str = "auto",
    fmi_type: str = "me_cs",
    *,
    modifiers: Mapping[str, Any] | None = None,
    force: bool = True,
    progress: Callable[[str], None] | None = None,
) -> ExportReport:
    """Like :func:`export_fmu`, with timings and sizes."""
    library = as_library_list(library)
    out_dir = Path(out_dir)
    if fmi_type not in FMI_TYPES:
        raise InputError(f"unknown FMI type {fmi_type!r} (choose from {', '.join(FMI_TYPES)})")
    chosen = resolve_backend(backend)
    modifiers = dict(modifiers or {})
    target = out_dir / fmu_name(model, modifiers)
    if chosen == "openmodelica":
        if not openmodelica.available():
            raise BackendUnavailableError(
                "backend openmodelica needs omc on PATH; it is not installed here (use --backend builtin)")
        start = time.perf_counter()
        openmodelica.export(library, model, target, fmi_type, modifiers)
        return ExportReport(target, chosen, True, {"omc": time.perf_counter() - start})
    from . import builtin

    digest = source_digest(library, model, fmi_type, chosen, modifiers)
    identifier = model_identifier(model, modifiers)
    guid = builtin.guid_for(identifier, digest)
    before = _file_identity(target)
    with _build_lock(target):  # parallel jobs wanting the same FMU build it once
        # forced or not, an FMU of these sources that another process finished while this
        # one waited for the lock is kept
        fresh = not force or _file_identity(target) != before
        if fresh and target.is_file() and (_guid_of(target) or "") == guid:
            return ExportReport(target, chosen, False)
        cached = _fmu_cache(guid)
        if fresh and cached is not None and (_guid_of(cached) or "") == guid:
            _copy_atomically(cached, target)
            return ExportReport(target, chosen, False)
        report = builtin.export(library, model, target, fmi_type, digest, identifier, modifiers, progress=progress)
        if cached is not None:
            _copy_atomically(report.fmu, cached)
        return report


def _fmu_cache(guid: str) -> Path | None:
    """Where $CABLEROBOTS_FMU_CACHE keeps the FMU of ``guid``, or None without a cache."""
    folder = os.environ.get(FMU_CACHE_ENV)
    if not folder:
        return None
    Path(folder).mkdir(parents=True, exist_ok=True)
    return Path(folder) / f"{re.sub(r'[^0-9A-Za-z_-]+', '_', guid)}.fmu"


def _copy_atomically(source: Path, target: Path) -> None:
    """``source`` to ``target`` by a temporary file beside it: a reader never sees half an FMU."""
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_name(f".{target.name}.{os.getpid()}.partial")
    try:
        shutil.copyfile(source, partial)
        os.replace(partial, target)
    finally:
        partial.unlink(missing_ok=True)


def _file_identity(path: Path) -> tuple | None:
    try:
        stat = path.stat()
    except OSError:
        return None
    return stat.st_ino, stat.st_mtime_ns, stat.st_size


@contextmanager
def _build_lock(target: Path) -> Iterator[None]:
    """An exclusive lock per FMU file (POSIX flock; a no-op where that is unavailable).

    The lock file lives in the temporary directory, not beside the FMU, so a failed export
    leaves nothing in the output folder."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    folder = Path(tempfile.gettempdir()) / "cablerobots-locks"
    folder.mkdir(exist_ok=True)
    key = hashlib.sha1(str(target.resolve()).encode()).hexdigest()[:16]
    with open(folder / f"{key}.lock", "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def ensure_fmu(library: LibraryArgument, model: str, out_dir: str | Path | None = None, backend: str = "auto",
               modifiers: Mapping[str, Any] | None = None,
               progress: Callable[[str], None] | None = None) -> Path:
    """The FMU of ``model`` in ``out_dir`` (default: :func:`cablerobots.library.default_fmu_dir`),
    rebuilt only when it is missing or stale."""
    from ..library import resolve_fmu_dir

    out_dir = resolve_fmu_dir(out_dir)
    return export_fmu(library, model, out_dir, backend, modifiers=modifiers, force=False, progress=progress)


def ensure_fmus(library: LibraryArgument, requests: list[tuple[str, Mapping[str, Any] | None]], out_dir: str | Path,
                backend: str = "auto", jobs: int = 2, done: Callable[[str, Path], None] | None = None) -> list[Path]:
    """The FMUs of ``requests`` ((model, modifiers) pairs), each rebuilt only when missing or
    stale, ``jobs`` at a time in worker processes (the front end of one overlaps the gcc of
    another); ``done(model, fmu)`` is called as each one is ready. Paths in request order."""
    if jobs <= 1 or len(requests) <= 1:
        paths = []
        for model, modifiers in requests:
            paths.append(ensure_fmu(library, model, out_dir, backend, modifiers))
            if done:
                done(model, paths[-1])
        return paths
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # forkserver, not fork: the caller may run threads (fmpy, a thread pool of simulations), and a
    # forked child of a multi-threaded process can deadlock on a lock some thread held.
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("forkserver")) as pool:
        futures = {pool.submit(ensure_fmu, library, model, out_dir, backend, modifiers): k
                   for k, (model, modifiers) in enumerate(requests)}
        ready: dict[int, Path] = {}
        for future in as_completed(futures):
            k = futures[future]
            ready[k] = future.result()
            if done:
                done(requests[k][0], ready[k])
    return [ready[k] for k in range(len(requests))]


__all__ = ["export_fmu", "ensure_fmus", "export_fmu_report", "ensure_fmu", "fmu_name", "model_identifier",
           "ExportReport", "BACKENDS", "EnumerationLiteral"]
