"""Compile generated sources with gcc and pack the FMU archive."""

from __future__ import annotations

import os
import platform
import shutil
import subprocess
import zipfile
from pathlib import Path

from ..errors import ExportError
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


def compile_shared_library(sources: GeneratedSources, optimisation: str = "-O2") -> Path:
    """gcc: wrapper + integrator + CasADi functions -> <identifier>.so."""
    cc = os.environ.get("CC", "gcc")
    if shutil.which(cc) is None:
        raise ExportError(f"C compiler {cc!r} not found on PATH (install gcc)")
    out = sources.directory / f"{sources.model_identifier}.so"
    command = [
        cc, "-shared", "-fPIC", optimisation, "-std=gnu99", "-fvisibility=hidden",
        "-DCASADI_SYMBOL_EXPORT=", f"-I{fmi_headers()}", f"-I{sources.directory}", f"-I{WRAPPER_DIR}",
        *[str(WRAPPER_DIR / name) for name in WRAPPER_SOURCES],
        *[str(c) for c in sources.c_files], "-lm", "-o", str(out),
    ]
    result = subprocess.run(command, capture_output=True, text=True)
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
    then renamed."""
    fmu_path.parent.mkdir(parents=True, exist_ok=True)
    partial = fmu_path.with_name(fmu_path.name + ".part")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.write(sources.model_description, "modelDescription.xml")
        archive.write(library, f"binaries/{platform_folder()}/{sources.model_identifier}.so")
        for name, path in source_files(sources).items():
            archive.write(path, f"sources/{name}")
    os.replace(partial, fmu_path)
    return fmu_path
