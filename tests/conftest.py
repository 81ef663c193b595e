"""Shared fixtures of the exporter tests.

Compiling an FMU dominates the run time (gcc, ~0.7 s a model), so every model file of
``tests/models`` is exported at most once per test session (per xdist worker) and its
simulations are cached too; tests of the same model share them.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

MODELS_DIR = Path(__file__).parent / "models"

# Simulation settings of the construct tests: ME with fmpy's CVode, CS with the FMU's own
# Rosenbrock integrator.
ME_OPTIONS = {"relative_tolerance": 1e-9, "output_interval": 0.01}
CS_OPTIONS = {"relative_tolerance": 1e-8, "output_interval": 0.01}


def _freeze(value):
    if isinstance(value, dict):
        return tuple(sorted((k, _freeze(v)) for k, v in value.items()))
    if isinstance(value, np.ndarray):
        return (value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, (list, tuple)):
        return tuple(_freeze(v) for v in value)
    return value


class ModelCache:
    """Exports each model file of ``tests/models`` once, from a folder holding only that
    file (rumoca reads every sibling ``.mo`` file), and caches FMUs and simulations."""

    def __init__(self, root: Path):
        self.root = root
        self._fmus: dict[tuple[str, str], Path | Exception] = {}
        self._results: dict = {}

    def fmu(self, stem: str, model: str | None = None) -> Path:
        from cablerobots.errors import CableRobotsError
        from cablerobots.export import export_fmu

        model = model or stem
        key = (stem, model)
        if key not in self._fmus:
            work = self.root / f"{stem}-{len(self._fmus)}"
            (work / "src").mkdir(parents=True)
            source = shutil.copy2(MODELS_DIR / f"{stem}.mo", work / "src" / f"{stem}.mo")
            try:
                self._fmus[key] = export_fmu(source, model, work / "out", backend="builtin")
            except CableRobotsError as err:  # reported by every test of the model, exported once
                self._fmus[key] = err
        found = self._fmus[key]
        if isinstance(found, Exception):
            pytest.fail(f"export of {model} failed: {type(found).__name__}: {found}", pytrace=False)
        return found

    def simulate(self, stem: str, model: str | None, mode: str, **options):
        """``cablerobots.fmu.simulate`` of the model, cached by its arguments."""
        from cablerobots.fmu import simulate

        defaults = ME_OPTIONS if mode == "me" else CS_OPTIONS
        options = {**defaults, **options}
        key = (stem, model, mode, _freeze(options))
        if key not in self._results:
            self._results[key] = simulate(self.fmu(stem, model), mode, **options)
        return self._results[key]


@pytest.fixture(scope="session")
def models(tmp_path_factory) -> ModelCache:
    """The session's export and simulation cache of ``tests/models``."""
    return ModelCache(tmp_path_factory.mktemp("models"))


@pytest.fixture
def export_text(tmp_path) -> Callable[..., Path]:
    """Export Modelica source text from a folder of its own: ``export_text(text, model)``.

    The file is named ``<model>.mo`` unless ``file_name`` is given; the FMU is built in
    ``tmp_path/out``.
    """
    from cablerobots.export import export_fmu

    def export(text: str, model: str, file_name: str | None = None, **kwargs) -> Path:
        src = tmp_path / "src"
        src.mkdir(exist_ok=True)
        path = src / (file_name or f"{model.split('.')[0]}.mo")
        path.write_text(text)
        return export_fmu(path, model, tmp_path / "out", backend=kwargs.pop("backend", "builtin"), **kwargs)

    return export


def relative_error(actual, expected) -> float:
    """max |actual - expected| relative to the largest |expected| (1 where that is 0)."""
    actual = np.asarray(actual, dtype=float)
    expected = np.broadcast_to(np.asarray(expected, dtype=float), actual.shape)
    scale = float(np.max(np.abs(expected))) if expected.size else 0.0
    return float(np.max(np.abs(actual - expected))) / (scale if scale > 0 else 1.0)


def assert_close(actual, expected, rtol: float, what: str = "") -> None:
    error = relative_error(actual, expected)
    assert error <= rtol, f"{what}: relative error {error:.3g} > {rtol:g}"
