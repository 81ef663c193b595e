"""An FMU's model description (fmpy's), parsed once per version of the file and shared."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from pathlib import Path

from fmpy import read_model_description

from ..errors import InputError
from .failures import first_line


@dataclass
class FmuVariable:
    name: str
    causality: str
    variability: str
    unit: str | None
    start: float | None
    description: str | None


# Model descriptions read before, newest last: CABLAR's takes fmpy 0.5-0.7 s to parse, and a
# run reads it up to three times (the feed-forward's cable data, the run, the benchmark).
_DESCRIPTIONS: dict[tuple, object] = {}
_DESCRIPTIONS_LOCK = threading.Lock()
_DESCRIPTIONS_KEPT = 8


def read_description(fmu: str | Path):
    """fmpy's model description of ``fmu``; a missing or broken file is an :class:`InputError`.

    The description is parsed once per version of the file (its path, size and modification
    time) and then shared: treat it as read-only."""
    fmu = Path(fmu)
    if not fmu.is_file():
        raise InputError(f"FMU {fmu} does not exist (build it with cablerobots export or cablerobots fmus)")
    stat = fmu.stat()
    key = (str(fmu.resolve()), stat.st_size, stat.st_mtime_ns, stat.st_ino)
    with _DESCRIPTIONS_LOCK:
        md = _DESCRIPTIONS.get(key)
    if md is not None:
        return md
    try:
        md = read_model_description(str(fmu))
    except Exception as err:  # zipfile.BadZipFile, KeyError (no modelDescription.xml), XML errors
        raise InputError(f"{fmu} is not a readable FMU ({first_line(err)}); rebuild it") from None
    with _DESCRIPTIONS_LOCK:
        for old in [k for k in _DESCRIPTIONS if k[0] == key[0]]:  # an older build of this file
            del _DESCRIPTIONS[old]
        _DESCRIPTIONS[key] = md
        while len(_DESCRIPTIONS) > _DESCRIPTIONS_KEPT:
            del _DESCRIPTIONS[next(iter(_DESCRIPTIONS))]
    return md


def variables(fmu: str | Path) -> dict[str, FmuVariable]:
    """The FMU's scalar variables by name."""
    md = read_description(fmu)
    out = {}
    for v in md.modelVariables:
        start = None
        if v.start is not None:
            try:
                start = float(v.start)
            except (TypeError, ValueError):
                start = None
        out[v.name] = FmuVariable(v.name, v.causality, v.variability, v.unit, start, v.description)
    return out
