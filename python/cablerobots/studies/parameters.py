"""Checks of the study parameters that the commands share."""

from __future__ import annotations

import numpy as np

from ..errors import InputError

#: More elements per cable than this make FMUs that take hours to build (about 6 states per
#: element; CABLAR has 8 cables) and runs far slower than real time.
MAX_NELM = 50


def element_count(nelm) -> int:
    """``nelm`` as an int: an integer from 1 to :data:`MAX_NELM`, else an :class:`InputError`."""
    if isinstance(nelm, bool) or not isinstance(nelm, (int, np.integer)):
        raise InputError(f"nElm must be an integer of at least 1, got {nelm!r}")
    if nelm < 1:
        raise InputError(f"nElm must be an integer of at least 1, got {nelm}")
    if nelm > MAX_NELM:
        raise InputError(f"nElm = {nelm} is more than {MAX_NELM} elements per cable: the FMU would have about "
                         f"{6 * nelm} states per cable and take hours to build (use at most {MAX_NELM})")
    return int(nelm)
