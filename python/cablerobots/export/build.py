"""Compile generated sources with gcc and pack the FMU archive."""

from __future__ import annotations

import hashlib
import os
import platform
import re
import shutil
import subprocess
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from ..errors import ExportError, ToolUnavailableError
from ..output import atomic_path
from .codegen import GENERATED_HEADERS, SOURCE_FILES, WRAPPER_HEADERS, WRAPPER_SOURCES, GeneratedSources

WRAPPER_DIR = Path(__file__).parent / "c"


def fmi_headers() -> Path:
    """The FMI 2.0 headers shipped with the installed fmpy."""
    import fmpy

    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi2Functions.h").is_file():
        raise ExportError(f"fmpy at {path.parent} has no FMI 2.0 headers (c-code/fmi2Functions.h)")
    return path


def platform_folder() -> str:
    machine = platform.machine().lower()
    bits = "64" if machine in ("x86_64", "amd64", "aarch64", "arm64") else "32"
    system = platform.system()
    if system == "Linux":
        return f"linux{bits}" if machine in ("x86_64", "amd64", "i686", "i386") else f"{machine}-linux"
    if system == "Darwin":
        return "darwin64"
    return f"win{bits}"


# The generated model code is long straight-line code: -O1 compiles it in about half the time
# of -O2 and runs as fast (cablerobots bench); the hand-written wrapper and solver get -O2.
# gcc's dominator optimisations spend half the compile time of CABLAR's cr_ode (6700 output
# writes) in incremental SSA updates and gain nothing measurable on straight-line code.
GENERATED_OPTIMISATION = ("-O1", "-fno-tree-dominator-opts")
COMPILE_JOBS = 2
_CACHE_ENTRIES = 64  # compiled generated objects kept (newest first)


def object_cache_dir() -> Path:
    """Where compiled objects of generated code are kept: $CABLEROBOTS_OBJECT_CACHE, else
    ~/.cache/cablerobots/objects ($XDG_CACHE_HOME respected)."""
    if os.environ.get("CABLEROBOTS_OBJECT_CACHE"):
        return Path(os.environ["CABLEROBOTS_OBJECT_CACHE"])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "cablerobots" / "objects"


def _local_headers(source: Path, include_dirs: list[Path]) -> list[Path]:
    """The quoted #include files of ``source`` found in ``include_dirs``, recursively."""
    found: list[Path] = []
    todo = [source]
    while todo:
        for name in re.findall(r'^\s*#\s*include\s*"([^"]+)"', todo.pop().read_text(errors="replace"), re.MULTILINE):
            for folder in include_dirs:
                candidate = folder / name
                if candidate.is_file() and candidate not in found:
                    found.append(candidate)
                    todo.append(candidate)
                    break
    return found


def _compile_object(cc: str, flags: list[str], source: Path, include_dirs: list[Path], out: Path,
                    cache: Path | None) -> Path:
    """gcc -c, or a copy of the object compiled before from the same text and flags."""
    key = None
    if cache is not None:
        h = hashlib.sha256("\0".join([cc, *flags]).encode())
        for path in [source, *_local_headers(source, include_dirs)]:
            h.update(path.name.encode() + b"\0" + path.read_bytes())
        key = cache / f"{h.hexdigest()[:32]}.o"
        if key.is_file():
            shutil.copyfile(key, out)
            os.utime(key)
            return out
    command = [cc, "-c", *flags, *[f"-I{d}" for d in include_dirs], str(source), "-o", str(out)]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        first = next((ln for ln in result.stderr.splitlines() if "error" in ln), result.stderr.strip()[:300])
        raise ExportError(f"gcc failed for {source.name}: {first}")
    if key is not None:
        try:
            key.parent.mkdir(parents=True, exist_ok=True)
            partial = key.with_name(f"{key.name}.{os.getpid()}.part")
            shutil.copyfile(out, partial)
            os.replace(partial, key)
            for old in sorted(key.parent.glob("*.o"), key=lambda q: q.stat().st_mtime, reverse=True)[_CACHE_ENTRIES:]:
                old.unlink(missing_ok=True)
        except OSError:
            pass  # a read-only or full cache only costs the next build its time
    return out


def compile_shared_library(sources: GeneratedSources, optimisation: str = "-O2") -> Path:
    """gcc: wrapper + integrator + CasADi functions -> <identifier>.so.

    Every file becomes an object of its own, two at a time; objects of the generated code come
    from the object cache (:func:`object_cache_dir`) when their text was compiled before."""
    cc = os.environ.get("CC", "gcc")
    if shutil.which(cc) is None:
        raise ToolUnavailableError(f"C compiler {cc!r} not found on PATH (install gcc, or set CC)")
    out = sources.directory / f"{sources.model_identifier}.so"
    include_dirs = [fmi_headers(), sources.directory, WRAPPER_DIR]
    common = ["-fPIC", "-std=gnu99", "-fvisibility=hidden", "-DCASADI_SYMBOL_EXPORT="]
    jobs: list[tuple[Path, list[str], Path | None]] = [(WRAPPER_DIR / name, [optimisation, *common], None)
                                                       for name in WRAPPER_SOURCES]
    jobs += [(c, [*GENERATED_OPTIMISATION, *common], object_cache_dir()) for c in sources.c_files]
    jobs.sort(key=lambda job: -job[0].stat().st_size)  # the longest first
    with ThreadPoolExecutor(COMPILE_JOBS) as pool:
        objects = list(pool.map(lambda job: _compile_object(cc, job[1], job[0], include_dirs,
                                                              sources.directory / f"{job[0].stem}.o", job[2]),
                                jobs))
    result = subprocess.run([cc, "-shared", *[str(o) for o in objects], "-lm", "-o", str(out)],
                            capture_output=True, text=True)
    if result.returncode != 0:
        first = next((ln for ln in result.stderr.splitlines() if "error" in ln), result.stderr.strip()[:300])
        raise ExportError(f"gcc failed for {sources.model_identifier}: {first}")
    return out


FMI_HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")


def source_files(sources: GeneratedSources) -> dict[str, Path]:
    """What ``sources/`` of the FMU holds: every file the binary is compiled from (C99, no
    CasADi or Python needed), the FMI 2.0 headers included, by its name in the archive."""
    files = {name: WRAPPER_DIR / name for name in WRAPPER_SOURCES + WRAPPER_HEADERS}
    files.update({name: sources.directory / name for name in SOURCE_FILES + GENERATED_HEADERS
                  if name not in files})
    files.update({name: fmi_headers() / name for name in FMI_HEADERS})
    return files


def pack_fmu(sources: GeneratedSources, library: Path, fmu_path: Path) -> Path:
    """Zip modelDescription.xml, the binary and its C sources; written to a temporary name,
    then renamed (removed if packing fails or is interrupted)."""
    with atomic_path(fmu_path) as partial, zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.write(sources.model_description, "modelDescription.xml")
        archive.write(library, f"binaries/{platform_folder()}/{sources.model_identifier}.so")
        for name, path in source_files(sources).items():
            archive.write(path, f"sources/{name}")
    return fmu_path
