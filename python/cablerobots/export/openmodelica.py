"""The openmodelica backend: a .mos script run by ``omc`` (``buildModelFMU``)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from ..errors import BackendUnavailableError, ExportError
from ..output import atomic_path
from .frontend import wrapper_source
from .libraries import libraries_for

OMC_TIMEOUT_S = 1800


def omc_path() -> str | None:
    """The omc executable on PATH (or $OPENMODELICAHOME/bin), or None."""
    found = shutil.which("omc")
    if found:
        return found
    home = os.environ.get("OPENMODELICAHOME")
    if home and (Path(home) / "bin" / "omc").is_file():
        return str(Path(home) / "bin" / "omc")
    return None


def available() -> bool:
    return omc_path() is not None


def mos_script(library: Path, model: str, fmi_type: str, prefix: str | None = None,
               extra_files: list[Path] | None = None) -> str:
    """The script omc runs: load the library, build the FMU, print errors."""
    load = library / "package.mo" if library.is_dir() else library
    prefix = prefix or model.replace(".", "_")
    lines = [f'loadFile("{load.resolve().as_posix()}"); getErrorString();']
    lines += [f'loadFile("{p.resolve().as_posix()}"); getErrorString();' for p in extra_files or []]
    lines.append(f'buildModelFMU({model}, version="2.0", fmuType="{fmi_type}", fileNamePrefix="{prefix}"); '
                 "getErrorString();")
    return "\n".join(lines) + "\n"


def export(library: list[Path], model: str, target: Path, fmi_type: str, modifiers: dict | None = None) -> Path:
    """Build ``target`` with omc, which loads every library the export reads (the model's first)."""
    omc = omc_path()
    if omc is None:
        raise BackendUnavailableError("backend openmodelica needs omc on PATH; it is not installed here")
    with tempfile.TemporaryDirectory(prefix="cablerobots-omc-") as tmp:
        work = Path(tmp)
        script = work / "export.mos"
        main, *others = libraries_for(library, model)
        build, extra = model, [other.top for other in others]
        if modifiers:
            build, text = wrapper_source(model, modifiers, None)
            extra.append(work / f"{build}.mo")
            extra[-1].write_text(text)
        script.write_text(mos_script(main.path, build, fmi_type, target.stem, extra))
        try:
            result = subprocess.run([omc, str(script)], cwd=work, capture_output=True, text=True,
                                    timeout=OMC_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise ExportError(f"omc did not finish within {OMC_TIMEOUT_S} s for {model}") from None
        built = work / target.name
        if result.returncode != 0 or not built.is_file():
            lines = [ln.strip() for ln in (result.stdout + result.stderr).splitlines()
                     if "Error" in ln or "error" in ln]
            raise ExportError(f"omc failed for {model}: {lines[0] if lines else 'no FMU was produced'}")
        with atomic_path(target) as partial:
            shutil.copyfile(built, partial)
    return target
