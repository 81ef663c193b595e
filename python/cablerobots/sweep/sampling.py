"""The runs of a sweep: one row per run, one column per parameter.

- ``grid``: every combination of the parameters' lists (:func:`itertools.product`, the first
  parameter varying slowest);
- ``lhs``: a Latin hypercube (:class:`scipy.stats.qmc.LatinHypercube` with the spec's seed):
  each parameter's range cut into ``samples`` equal strata, one run in each;
- ``montecarlo``: independent uniform draws (:func:`numpy.random.default_rng` with the seed).

In lhs and montecarlo every parameter is one dimension of the unit cube: a range maps it
linearly (or logarithmically) onto [min, max], a list picks ``values[floor(u * len)]``, so a
list is stratified as well (each value taken equally often when samples is a multiple of its
length). The same spec always gives the same table, which is what resuming relies on.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

from .spec import ParameterSpec, SweepSpec, grid_values

RUN = "run"


def sample_runs(spec: SweepSpec) -> pd.DataFrame:
    """The runs of ``spec``: column ``run`` (0, 1, ...) and one column per parameter."""
    if spec.method == "grid":
        combos = list(itertools.product(*(grid_values(p, spec.levels) for p in spec.parameters)))
        columns = {p.name: [combo[k] for combo in combos] for k, p in enumerate(spec.parameters)}
    else:
        unit = _unit_cube(spec.method, spec.samples, len(spec.parameters), spec.seed)
        columns = {p.name: _from_unit(p, unit[:, k]) for k, p in enumerate(spec.parameters)}
    n = len(next(iter(columns.values())))
    frame = pd.DataFrame({RUN: np.arange(n)})
    for name, values in columns.items():
        frame[name] = _column(values)
    return frame


def _unit_cube(method: str, samples: int | None, dimensions: int, seed: int | None) -> np.ndarray:
    if samples is None:
        raise ValueError(f"method {method!r} needs samples")
    if method == "lhs":
        from scipy.stats import qmc

        return qmc.LatinHypercube(d=dimensions, seed=seed).random(samples)
    return np.random.default_rng(seed).random((samples, dimensions))


def _from_unit(parameter: ParameterSpec, u: np.ndarray) -> list:
    if parameter.is_range:
        low, high = parameter.bounds
        if parameter.scale == "log":
            log_low, log_high = math.log(low), math.log(high)
            return list(np.exp(log_low + (log_high - log_low) * u))
        return list(low + (high - low) * u)
    choices = parameter.choices
    picks = np.minimum((u * len(choices)).astype(int), len(choices) - 1)
    return [choices[k] for k in picks]


def _column(values: list) -> np.ndarray:
    """Integers stay integers (nElm = 5, not 5.0), names stay names; anything else is float."""
    if all(isinstance(v, str) for v in values):
        return np.asarray(values, dtype=object)
    if all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=np.int64)
    return np.asarray(values, dtype=float)


def plain(value):
    """A table cell as a plain Python value (a start value, a modifier, JSON): numpy scalars unwrapped."""
    return value.item() if isinstance(value, np.generic) else value
