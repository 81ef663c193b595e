"""Run FMUs with fmpy: Model Exchange (fmpy's CVode) and Co-Simulation (the FMU's solver).

Results come back as pandas DataFrames with a ``time`` column. FMU log messages are kept,
so a failure is reported as one line that names its cause.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .errors import InputError, SimulationError

MODES = {"me": "ModelExchange", "cs": "CoSimulation"}


@dataclass
class FmuVariable:
    name: str
    causality: str
    variability: str
    unit: str | None
    start: float | None
    description: str | None


def variables(fmu: str | Path) -> dict[str, FmuVariable]:
    """The FMU's scalar variables by name."""
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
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


class _LogCollector:
    """fmpy logger callback that keeps the FMU's messages."""

    def __init__(self) -> None:
        self.messages: list[str] = []

    def __call__(self, component, instance, status, category, message) -> None:
        text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
        if status >= 2:  # fmi2Warning = 1; keep errors (and worse)
            self.messages.append(text)


def input_signal(time: np.ndarray, columns: Mapping[str, np.ndarray]) -> np.ndarray:
    """A structured array for fmpy's ``input`` argument."""
    dtype = [("time", np.float64)] + [(name, np.float64) for name in columns]
    signal = np.zeros(len(time), dtype=dtype)
    signal["time"] = time
    for name, values in columns.items():
        signal[name] = values
    return signal


def simulate(
    fmu: str | Path,
    mode: str = "me",
    *,
    stop_time: float | None = None,
    start_values: Mapping[str, float] | None = None,
    inputs: np.ndarray | None = None,
    outputs: Sequence[str] | None = None,
    output_interval: float | None = None,
    relative_tolerance: float | None = None,
) -> pd.DataFrame:
    """Simulate ``fmu`` in ``mode`` 'me' or 'cs'; returns the recorded variables.

    ``outputs`` defaults to the FMU's outputs; ``inputs`` is a structured array as made by
    :func:`input_signal`.
    """
    from fmpy import simulate_fmu

    if mode not in MODES:
        raise InputError(f"unknown simulation mode {mode!r} (choose me or cs)")
    fmu = Path(fmu)
    if not fmu.is_file():
        raise InputError(f"FMU {fmu} does not exist")
    for name, value in (start_values or {}).items():
        if not np.isfinite(float(value)):
            raise InputError(f"start value of {name} is not finite: {value}")
    log = _LogCollector()
    try:
        result = simulate_fmu(
            str(fmu),
            fmi_type=MODES[mode],
            stop_time=stop_time,
            start_values=dict(start_values or {}),
            input=inputs,
            output=list(outputs) if outputs is not None else None,
            output_interval=output_interval,
            relative_tolerance=relative_tolerance,
            logger=log,
            validate=False,
        )
    except Exception as err:  # fmpy raises plain Exceptions for FMI errors
        reason = log.messages[-1] if log.messages else (str(err).splitlines() or [type(err).__name__])[0]
        raise SimulationError(f"{fmu.name} ({mode}): {reason}") from None
    return pd.DataFrame({name: np.asarray(result[name], dtype=float) for name in result.dtype.names})
