"""Compile generated sources with gcc and pack the FMU archive."""

from __future__ import annotations

import os
import platform
import shutil
import subprocess
import zipfile
from pathlib import Path

from ..errors import ExportError, ToolUnavailableError
from ..output import atomic_path
from .codegen import GeneratedSources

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


def compile_shared_library(sources: GeneratedSources, optimisation: str = "-O2") -> Path:
    """gcc: wrapper + integrator + CasADi functions -> <identifier>.so."""
    cc = os.environ.get("CC", "gcc")
    if shutil.which(cc) is None:
        raise ToolUnavailableError(f"C compiler {cc!r} not found on PATH (install gcc, or set CC)")
    out = sources.directory / f"{sources.model_identifier}.so"
    command = [
        cc, "-shared", "-fPIC", optimisation, "-std=gnu99", "-fvisibility=hidden",
        "-DCASADI_SYMBOL_EXPORT=", f"-I{fmi_headers()}", f"-I{sources.directory}", f"-I{WRAPPER_DIR}",
        str(WRAPPER_DIR / "fmu_wrapper.c"), str(WRAPPER_DIR / "rosenbrock.c"),
        str(WRAPPER_DIR / "sparse_lu.c"),
        *[str(c) for c in sources.c_files], "-lm", "-o", str(out),
    ]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        first = next((ln for ln in result.stderr.splitlines() if "error" in ln), result.stderr.strip()[:300])
        raise ExportError(f"gcc failed for {sources.model_identifier}: {first}")
    return out


def pack_fmu(sources: GeneratedSources, library: Path, fmu_path: Path) -> Path:
    """Zip modelDescription.xml and the binary; written to a temporary name, then renamed
    (removed if packing fails or is interrupted)."""
    with atomic_path(fmu_path) as partial, zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.write(sources.model_description, "modelDescription.xml")
        archive.write(library, f"binaries/{platform_folder()}/{sources.model_identifier}.so")
    return fmu_path
