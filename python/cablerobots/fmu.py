"""Run FMUs with fmpy: Model Exchange (fmpy's CVode) and Co-Simulation (the FMU's solver).

Results come back as pandas DataFrames with a ``time`` column. FMU log messages are kept,
so a failure is reported as one line that names its cause.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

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


@contextmanager
def _fmpy_input_fixes(mode: str, interpolate: bool):
    """Work around two input bugs of fmpy 0.3.32 while one simulation runs:

    - ME: its CVode right-hand side never applies the inputs, so CVode integrates with the
      input of the last output point (errors of several percent for a ramp); the
      subclass applies the continuous inputs at every evaluation time;
    - CS: it allocates 9 input-derivative slots whatever the number of inputs, so
      set_input_derivatives fails ("Can only assign sequence of same size") unless there
      are exactly 9; the subclass sizes the buffer to the inputs. Its derivative is also
      the slope behind the communication point (zero at the first sample), where a step
      that starts there needs the slope ahead of it.
    """
    from fmpy import simulation, sundials

    base_input = simulation.Input

    class Input(base_input):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.continuous = [info._replace(derivatives=(type(info.values)._type_ * len(info.vrs))())
                               for info in self.continuous]

        @staticmethod
        def interpolate(time, t, table, discrete=False, after_event=False):
            values, slope = base_input.interpolate(time, t, table, discrete, after_event)
            if discrete or t.size < 2:
                return values, slope
            ahead = int(np.searchsorted(t, time + 1e-9 * max(1.0, abs(time)), side="right"))
            if 0 < ahead < t.size and t[ahead] > t[ahead - 1]:
                slope = (table[:, ahead] - table[:, ahead - 1]) / (t[ahead] - t[ahead - 1])
            else:
                slope = np.zeros(table.shape[0])
            return values, slope

    base_solver = sundials.CVodeSolver

    class CVodeSolver(base_solver):
        def f(self, t, y, ydot, user_data):
            self.set_time(t)
            self.input.apply(t, discrete=False)
            return super().f(t, y, ydot, user_data)

    if interpolate:
        simulation.Input = Input
    if mode == "me":
        sundials.CVodeSolver = CVodeSolver
    try:
        yield
    finally:
        simulation.Input, sundials.CVodeSolver = base_input, base_solver


def _check_start_values(fmu: Path, md, start_values: Mapping[str, float]) -> None:
    """fmpy (with validate=False) silently skips start values it cannot set; refuse them."""
    if not start_values:
        return
    found = {v.name: v for v in md.modelVariables}
    for name in start_values:
        v = found.get(name)
        if v is None:
            raise InputError(f"{fmu.name} has no variable {name!r} to set a start value for")
        if not (v.causality in ("parameter", "input")
                or (v.variability != "constant" and v.initial in ("exact", "approx"))):
            raise InputError(f"start value of {name} cannot be set: it is a {v.causality} "
                             f"{v.variability} variable of {fmu.name} (initial={v.initial})")


def _can_interpolate_inputs(md) -> bool:
    return bool(md.coSimulation and md.coSimulation.canInterpolateInputs)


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
    progress: Callable[[float], None] | None = None,
) -> pd.DataFrame:
    """Simulate ``fmu`` in ``mode`` 'me' or 'cs'; returns the recorded variables.

    ``outputs`` defaults to the FMU's outputs; ``inputs`` is a structured array as made by
    :func:`input_signal`; ``progress`` is called with the simulation time at every output.
    """
    from fmpy import read_model_description, simulate_fmu

    if mode not in MODES:
        raise InputError(f"unknown simulation mode {mode!r} (choose me or cs)")
    fmu = Path(fmu)
    if not fmu.is_file():
        raise InputError(f"FMU {fmu} does not exist")
    for name, value in (start_values or {}).items():
        if not np.isfinite(float(value)):
            raise InputError(f"start value of {name} is not finite: {value}")
    md = read_model_description(str(fmu))  # once: large models have thousands of variables
    _check_start_values(fmu, md, start_values or {})
    log = _LogCollector()
    # Co-Simulation: hand the FMU the slopes of the (piecewise linear) inputs where it can
    # use them, so CS integrates the same input signal as ME instead of a step-wise hold.
    interpolate = mode == "cs" and inputs is not None and _can_interpolate_inputs(md)
    try:
        with _fmpy_input_fixes(mode, interpolate):
            result = simulate_fmu(
                str(fmu),
                fmi_type=MODES[mode],
                stop_time=stop_time,
                start_values=dict(start_values or {}),
                input=inputs,
                output=list(outputs) if outputs is not None else None,
                output_interval=output_interval,
                relative_tolerance=relative_tolerance,
                set_input_derivatives=interpolate,
                step_finished=None if progress is None else (lambda time, recorder: progress(time) or True),
                logger=log,
                validate=False,
                model_description=md,
            )
    except Exception as err:  # fmpy raises plain Exceptions for FMI errors
        reason = log.messages[-1] if log.messages else (str(err).splitlines() or [type(err).__name__])[0]
        raise SimulationError(f"{fmu.name} ({mode}): {reason}") from None
    return pd.DataFrame({name: np.asarray(result[name], dtype=float) for name in result.dtype.names})
