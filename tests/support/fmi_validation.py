"""fmpy's FMU validator, with its variable-name check run once per name shape.

fmpy's ``validate_fmu`` checks every variable name against the FMI 2.0 structured naming
convention with an Earley parser (lark) at ~35 ms a name: 5 CPU minutes for CABLARHold's 8 806
names, most of a CI run for the library's FMUs. In that grammar an array index is
``unsignedinteger : digit+``, so names that differ only in the digits of their indices
(``cable[3].elm[2].x`` and ``cable[1].elm[1].x``) are legal or illegal together: checking one
name of each shape, with fmpy's own grammar and code, gives fmpy's answer. Everything else
(schema, uniqueness, model structure, start values, causality/variability, units, file paths) is
fmpy's unchanged.
"""

from __future__ import annotations

import copy
import re
import zipfile
from pathlib import Path

from fmpy import read_model_description
from fmpy.model_description import ValidationError
from fmpy.validation import _validate_variable_names

_INDICES = re.compile(r"\[[0-9]+(?:,[0-9]+)*\]")


def name_shape(name: str) -> str:
    """``name`` with every array index 1: ``a[3,12].b[2]`` -> ``a[1,1].b[1]``."""
    return _INDICES.sub(lambda m: "[" + ",".join("1" for _ in m.group(0).split(",")) + "]", name)


def validate_fmu(fmu: str | Path) -> list[str]:
    """The problems fmpy's ``validate_fmu`` finds in ``fmu`` (an empty list when it is valid)."""
    problems = []
    with zipfile.ZipFile(fmu) as archive:
        problems += [f'The file path "{f.orig_filename}" contains a backslash.'
                     for f in archive.filelist if "\\" in f.orig_filename]
    try:
        description = read_model_description(str(fmu), validate=True, validate_variable_names=False,
                                             validate_model_structure=True)
    except ValidationError as error:
        return problems + list(error.problems)
    shapes = {name_shape(v.name): v for v in reversed(description.modelVariables)}
    reduced = copy.copy(description)
    reduced.modelVariables = list(shapes.values())
    return problems + _validate_variable_names(reduced)
