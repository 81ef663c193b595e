"""Funnel comparison of one signal with its reference, as the Modelica libraries' CI does it.

A tube is built around the reference curve by LBL's ``pyfunnel`` (the ``funnel`` library that
BuildingsPy uses): a rectangle of half-width ``atolx`` and half-height ``atoly`` around every
reference point, joined into a lower and an upper envelope, so that a result shifted a little in
time (an event located a step later, a solver taking other steps) still passes where a pointwise
comparison would not. The tolerances follow MSL's csv-compare defaults: 2e-3 relative, in time
relative to the time span, in value relative to the signal's base ``max - min + |min|`` (the base
csv-compare uses), with the base floored at 1e-3 so that a signal that should be zero but carries
rounding noise does not get a tube of zero height.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

RELATIVE_TOLERANCE = 2e-3
NOMINAL_FLOOR = 1e-3
MOVED_FRACTION = 1e-2  # a deviation above this fraction of the tube height counts as "moved"


@dataclass
class Tube:
    atolx: float
    atoly: float


def tube_for(x_ref: np.ndarray, y_ref: np.ndarray, along_x: bool = True,
             rtol: float = RELATIVE_TOLERANCE, floor: float = NOMINAL_FLOOR) -> Tube:
    """The tube's half-width and half-height for a reference signal (csv-compare's sizing).

    ``along_x=False`` gives no tolerance along the abscissa (for rows of a static study, where
    the abscissa is a set parameter, not time)."""
    y_min, y_max = float(np.min(y_ref)), float(np.max(y_ref))
    base_y = max(y_max - y_min + abs(y_min), floor)
    span_x = float(np.max(x_ref) - np.min(x_ref)) if along_x else 0.0
    return Tube(atolx=rtol * span_x, atoly=rtol * base_y)


@dataclass
class SignalComparison:
    """One signal of one case against its reference."""

    case: str
    signal: str
    passed: bool
    max_error: float  # largest distance of the result outside the tube (0 inside)
    max_deviation: float  # largest |result - reference| on the reference grid
    tube: Tube
    x_ref: np.ndarray
    y_ref: np.ndarray
    y_test: np.ndarray
    lower: pd.DataFrame | None = None  # the tube's envelopes (columns x, y)
    upper: pd.DataFrame | None = None
    note: str = ""

    @property
    def moved(self) -> bool:
        return not self.passed or self.max_deviation > MOVED_FRACTION * self.tube.atoly

    @property
    def tube_fraction(self) -> float:
        """max |result - reference| over the tube's half-height (above 1 can still pass through
        the time tolerance; the funnel decides)."""
        return self.max_deviation / self.tube.atoly if self.tube.atoly > 0 else float("inf")

    def row(self) -> dict:
        return {"case": self.case, "signal": self.signal, "passed": self.passed, "moved": self.moved,
                "max_error": self.max_error, "max_deviation": self.max_deviation,
                "tube_atoly": self.tube.atoly, "tube_atolx": self.tube.atolx,
                "tube_fraction": self.tube_fraction, "note": self.note}


def compare_signal(case: str, signal: str, x_ref: np.ndarray, y_ref: np.ndarray, x_test: np.ndarray,
                   y_test: np.ndarray, along_x: bool = True) -> SignalComparison:
    """Compare ``y_test(x_test)`` with the reference in its tube; the result is sampled on the
    reference's abscissa first (references are coarser than the runs, ~500 points)."""
    import pyfunnel

    x_ref = np.asarray(x_ref, dtype=float)
    y_ref = np.asarray(y_ref, dtype=float)
    y_on_ref = np.interp(x_ref, np.asarray(x_test, dtype=float), np.asarray(y_test, dtype=float))
    tube = tube_for(x_ref, y_ref, along_x)
    deviation = float(np.max(np.abs(y_on_ref - y_ref)))
    if not np.all(np.isfinite(y_on_ref)):
        return SignalComparison(case, signal, False, float("inf"), float("inf"), tube, x_ref, y_ref, y_on_ref,
                                note="the result is not finite")
    with tempfile.TemporaryDirectory(prefix="cablerobots-funnel-") as work:
        status = pyfunnel.compareAndReport(x_ref, y_ref, x_ref, y_on_ref, outputDirectory=work,
                                           atolx=tube.atolx, atoly=tube.atoly)
        if status != 0:
            raise RuntimeError(f"pyfunnel failed on {case}.{signal} (status {status})")
        errors = pd.read_csv(Path(work) / "errors.csv")
        lower = pd.read_csv(Path(work) / "lowerBound.csv")
        upper = pd.read_csv(Path(work) / "upperBound.csv")
    max_error = float(errors["y"].max()) if len(errors) else 0.0
    return SignalComparison(case, signal, max_error == 0.0, max_error, deviation, tube, x_ref, y_ref, y_on_ref,
                            lower, upper)
