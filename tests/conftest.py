"""Fixtures every test layer shares: the session's cache of ``tests/models`` FMUs, exporting
Modelica text from a folder of its own, and the example models' FMUs with structural modifiers
(``cable_fmus``: physics, the ME driver's robustness, bad parameters). Each folder's own
``conftest.py`` holds the fixtures of that layer; plain helpers are in :mod:`tests.support`.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest

# Plain assert in the shared helpers reports its operands, as in the tests.
pytest.register_assert_rewrite("tests.support")

from cablerobots.export import FMU_CACHE_ENV, export_fmu  # noqa: E402  (after register_assert_rewrite)
from tests.support.models import ModelCache  # noqa: E402
from tests.support.physics import CableFmus  # noqa: E402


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
    def export(text: str, model: str, file_name: str | None = None, **kwargs) -> Path:
        src = tmp_path / "src"
        src.mkdir(exist_ok=True)
        path = src / (file_name or f"{model.split('.')[0]}.mo")
        path.write_text(text)
        return export_fmu(path, model, tmp_path / "out", backend=kwargs.pop("backend", "builtin"), **kwargs)

    return export


@pytest.fixture(scope="session")
def cable_fmus(tmp_path_factory) -> CableFmus:
    """The session's FMUs of the example models and their simulations."""
    env = os.environ.get("CABLEROBOTS_TEST_FMU_DIR")
    if env:
        root = Path(env)
    else:
        root = tmp_path_factory.getbasetemp()
        if os.environ.get("PYTEST_XDIST_WORKER"):
            root = root.parent  # the session's folder, common to all workers
        root = root / "cable-fmus"
    root.mkdir(parents=True, exist_ok=True)
    return CableFmus(root)


@pytest.fixture
def no_fmu_cache(monkeypatch) -> None:
    """Without $CABLEROBOTS_FMU_CACHE (CI sets it): for the tests of when a folder's FMU is
    rebuilt, which a copy from the cache would answer instead."""
    monkeypatch.delenv(FMU_CACHE_ENV, raising=False)
