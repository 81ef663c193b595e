"""The sweep specification: a TOML file read and checked into a :class:`SweepSpec`.

Every mistake is one :class:`InputError` line naming the file, the key and what to write instead
(docs/sweeps.md documents each key). What can only be checked against the built FMU (does it
have the parameter?) is checked later, by :func:`cablerobots.sweep.runner.run_sweep`.
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError

STUDIES = ("sag", "hold", "cablar", "trajectory")
METHODS = ("grid", "lhs", "montecarlo")
TOP_LEVEL_KEYS = ("study", "method", "samples", "seed", "levels", "options", "parameters", "metrics")
PARAMETER_KEYS = ("min", "max", "scale", "levels", "values")
SCALES = ("linear", "log")
MAX_RUNS = 100_000  # a guard against a typo (samples = 5e6, a 30-parameter grid), not a limit of the method


@dataclass(frozen=True)
class ParameterSpec:
    """One swept parameter: a range [low, high] (uniform in ``scale``) or a list of values."""

    name: str
    low: float | None = None
    high: float | None = None
    scale: str = "linear"
    levels: int | None = None  # grid: points of a range, ends included
    values: tuple[float | int | str, ...] | None = None

    @property
    def is_range(self) -> bool:
        return self.values is None

    @property
    def bounds(self) -> tuple[float, float]:
        """(low, high) of a range (a list of values has none)."""
        if self.low is None or self.high is None:
            raise ValueError(f"parameter {self.name} is a list of values, not a range")
        return self.low, self.high

    @property
    def choices(self) -> tuple[float | int | str, ...]:
        """The values of a list (a range has none)."""
        if self.values is None:
            raise ValueError(f"parameter {self.name} is a range, not a list of values")
        return self.values

    @property
    def is_names(self) -> bool:
        """A list of names (``stiffnessRule = { values = ["paper", "series"] }``), not numbers."""
        return self.values is not None and isinstance(self.values[0], str)

    def describe(self) -> dict[str, Any]:
        if self.is_range:
            return {"min": self.low, "max": self.high, "scale": self.scale,
                    **({"levels": self.levels} if self.levels else {})}
        return {"values": list(self.choices)}


@dataclass(frozen=True)
class SweepSpec:
    """A checked sweep specification."""

    path: Path
    study: str
    method: str
    samples: int | None
    seed: int | None
    levels: int | None
    parameters: tuple[ParameterSpec, ...]
    metrics: tuple[str, ...]
    options: dict[str, Any] = field(default_factory=dict)

    def parameter(self, name: str) -> ParameterSpec:
        return next(p for p in self.parameters if p.name == name)

    def canonical(self) -> dict[str, Any]:
        """Everything that decides the runs' results, as plain data (the fingerprint's input)."""
        return {"study": self.study, "method": self.method, "samples": self.samples, "seed": self.seed,
                "levels": self.levels, "options": self.options,
                "parameters": {p.name: p.describe() for p in self.parameters}, "metrics": list(self.metrics)}

    def fingerprint(self) -> str:
        text = json.dumps(self.canonical(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()


def load_spec(path: Path | str) -> SweepSpec:
    """Read and check a sweep specification (TOML)."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise InputError(f"sweep spec {path} not found") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"sweep spec {path} cannot be read ({getattr(err, 'strerror', None) or err})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"{path.name}: not valid TOML: {err}") from None
    return parse_spec(data, path)


def parse_spec(data: dict[str, Any], path: Path) -> SweepSpec:
    """Check the parsed TOML ``data`` of ``path``."""
    where = path.name
    _no_unknown_keys(data, TOP_LEVEL_KEYS, where, "key")
    study = data.get("study")
    if study not in STUDIES:
        raise InputError(f"{where}: study must be one of {', '.join(map(repr, STUDIES))}, got {study!r}")
    method = data.get("method", "lhs")
    if method not in METHODS:
        raise InputError(f"{where}: method must be one of {', '.join(map(repr, METHODS))}, got {method!r}")
    samples = data.get("samples")
    seed = data.get("seed")
    levels = data.get("levels")
    if method == "grid":
        if samples is not None:
            raise InputError(f"{where}: samples does not apply to method = 'grid' (it takes every combination "
                             "of the lists); remove it or choose lhs or montecarlo")
        if levels is not None:
            _positive_int(levels, f"{where}: levels", at_least=2)
    else:
        if samples is None:
            raise InputError(f"{where}: method = {method!r} needs samples = N (the number of runs)")
        _positive_int(samples, f"{where}: samples")
        if samples > MAX_RUNS:
            raise InputError(f"{where}: samples = {samples} is more than {MAX_RUNS} runs")
        if levels is not None:
            raise InputError(f"{where}: levels applies to method = 'grid' only")
        if seed is None:
            raise InputError(f"{where}: method = {method!r} needs seed = N (the same seed gives the same samples, "
                             "which is what lets an interrupted sweep resume)")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise InputError(f"{where}: seed must be a non-negative integer, got {seed!r}")
    options = data.get("options", {})
    if not isinstance(options, dict):
        raise InputError(f"{where}: options must be a table ([options]), got {options!r}")
    table = data.get("parameters")
    if not isinstance(table, dict) or not table:
        raise InputError(f"{where}: [parameters] is missing or empty: name at least one parameter to sweep")
    parameters = tuple(_parameter(name, value, where, method, levels) for name, value in table.items())
    metrics = _metrics(data.get("metrics"), where)
    clash = {p.name for p in parameters} & set(metrics)
    if clash:
        raise InputError(f"{where}: {sorted(clash)[0]!r} is both a parameter and a metric: a column has one name")
    spec = SweepSpec(path, study, method, samples, seed, levels, parameters, metrics, dict(options))
    if method == "grid":
        runs = math.prod(len(grid_values(p, levels)) for p in parameters)
        if runs > MAX_RUNS:
            raise InputError(f"{where}: the grid has {runs} combinations, more than {MAX_RUNS} runs")
    return spec


def grid_values(parameter: ParameterSpec, levels: int | None) -> list[float | int | str]:
    """The values a grid takes of ``parameter``: its list, or ``levels`` points of its range."""
    if not parameter.is_range:
        return list(parameter.choices)
    count = parameter.levels or levels
    if count is None:
        raise ValueError(f"parameter {parameter.name}: a range in a grid needs levels")
    low, high = parameter.bounds
    if parameter.scale == "log":
        ratio = high / low
        return [low * ratio ** (k / (count - 1)) for k in range(count)]
    return [low + (high - low) * k / (count - 1) for k in range(count)]


def _parameter(name: str, value: Any, where: str, method: str, levels: int | None) -> ParameterSpec:
    label = f"{where}: parameter {name}"
    if isinstance(value, list):
        if len(value) != 2:
            raise InputError(f"{label}: a range is [min, max] (two numbers), got {value!r}; "
                             f"a list of values is {name} = {{ values = [...] }}")
        value = {"min": value[0], "max": value[1]}
    if not isinstance(value, dict):
        raise InputError(f"{label}: give a range [min, max] or {{ values = [...] }}, got {value!r}")
    _no_unknown_keys(value, PARAMETER_KEYS, label, "field")
    if "values" in value:
        extra = set(value) - {"values"}
        if extra:
            raise InputError(f"{label}: values is a list of its own; {sorted(extra)[0]} does not go with it")
        values = value["values"]
        if not isinstance(values, list) or not values:
            raise InputError(f"{label}: empty list of values")
        if all(isinstance(v, str) for v in values):
            if not all(values):
                raise InputError(f"{label}: an empty name in {values!r}")
        else:
            for v in values:
                _finite_number(v, f"{label}: value (a list is all numbers or all names)")
        if len(set(values)) != len(values):
            raise InputError(f"{label}: the list {values!r} repeats a value")
        return ParameterSpec(name, values=tuple(values))
    if "min" not in value or "max" not in value:
        raise InputError(f"{label}: a range needs min and max")
    low = float(_finite_number(value["min"], f"{label}: min"))
    high = float(_finite_number(value["max"], f"{label}: max"))
    if not high > low:
        raise InputError(f"{label}: empty range [{value['min']}, {value['max']}] (max must be above min)")
    scale = value.get("scale", "linear")
    if scale not in SCALES:
        raise InputError(f"{label}: scale must be 'linear' or 'log', got {scale!r}")
    if scale == "log" and low <= 0:
        raise InputError(f"{label}: a log scale needs min > 0, got {value['min']}")
    own_levels = value.get("levels")
    if own_levels is not None:
        if method != "grid":
            raise InputError(f"{label}: levels applies to method = 'grid' only")
        _positive_int(own_levels, f"{label}: levels", at_least=2)
    if method == "grid" and own_levels is None and levels is None:
        raise InputError(f"{label}: a grid takes lists: give {name} = {{ values = [...] }}, or the range's "
                         "points with levels = N (top level or in the parameter)")
    return ParameterSpec(name, low, high, scale, own_levels)


def _metrics(table: Any, where: str) -> tuple[str, ...]:
    if table is None:
        return ()
    if not isinstance(table, dict):
        raise InputError(f"{where}: [metrics] must be a table with keep = [...]")
    _no_unknown_keys(table, ("keep",), f"{where}: [metrics]", "key")
    keep = table.get("keep", [])
    if not isinstance(keep, list) or not all(isinstance(k, str) and k for k in keep):
        raise InputError(f"{where}: metrics.keep must be a list of metric names, got {keep!r}")
    if len(set(keep)) != len(keep):
        raise InputError(f"{where}: metrics.keep names a metric twice")
    return tuple(keep)


def _no_unknown_keys(table: dict, known: tuple[str, ...], where: str, what: str) -> None:
    for key in table:
        if key not in known:
            raise InputError(f"{where}: unknown {what} {key!r} (known: {', '.join(known)})")


def _positive_int(value: Any, label: str, at_least: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < at_least:
        raise InputError(f"{label} must be an integer of at least {at_least}, got {value!r}")
    return value


def _finite_number(value: Any, label: str) -> float | int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(f"{label} must be a finite number, got {value!r}")
    return value
