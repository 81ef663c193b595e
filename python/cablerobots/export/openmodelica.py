"""The openmodelica backend: a .mos script run by ``omc`` (``buildModelFMU``)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from ..errors import BackendUnavailableError, ExportError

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


def mos_script(library: Path, model: str, fmi_type: str) -> str:
    """The script omc runs: load the library, build the FMU, print errors."""
    load = library / "package.mo" if library.is_dir() else library
    prefix = model.replace(".", "_")
    return (
        f'loadFile("{load.resolve().as_posix()}"); getErrorString();\n'
        f'buildModelFMU({model}, version="2.0", fmuType="{fmi_type}", fileNamePrefix="{prefix}"); '
        "getErrorString();\n"
    )


def export(library: Path, model: str, target: Path, fmi_type: str) -> Path:
    omc = omc_path()
    if omc is None:
        raise BackendUnavailableError("backend openmodelica needs omc on PATH; it is not installed here")
    with tempfile.TemporaryDirectory(prefix="cablerobots-omc-") as tmp:
        work = Path(tmp)
        script = work / "export.mos"
        script.write_text(mos_script(library, model, fmi_type))
        try:
            result = subprocess.run([omc, str(script)], cwd=work, capture_output=True, text=True,
                                    timeout=OMC_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise ExportError(f"omc did not finish within {OMC_TIMEOUT_S} s for {model}") from None
        built = work / (model.replace(".", "_") + ".fmu")
        if result.returncode != 0 or not built.is_file():
            lines = [ln.strip() for ln in (result.stdout + result.stderr).splitlines()
                     if "Error" in ln or "error" in ln]
            raise ExportError(f"omc failed for {model}: {lines[0] if lines else 'no FMU was produced'}")
        target.parent.mkdir(parents=True, exist_ok=True)
        partial = target.with_name(target.name + ".part")
        shutil.copy2(built, partial)
        os.replace(partial, target)
    return target
