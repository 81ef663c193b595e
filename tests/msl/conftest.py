"""Fixtures of the MSL layer: where the Modelica Standard Library 4.0.0 is, and the FMUs of its
examples, exported once per session (into $CABLEROBOTS_TEST_FMU_DIR when set, kept there while
their sources are unchanged)."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest

from cablerobots.export import ensure_fmu
from tests.support.paths import REPO_ROOT

MSL_ENV = "CABLEROBOTS_MSL"
#: Where MSL 4.0.0 is looked for: $CABLEROBOTS_MSL, ../shared/msl/4.0.0 beside the checkout (the
#: hosted workflow clones it there), /work/shared/msl/4.0.0 (the project's machines).
MSL_CANDIDATES = [REPO_ROOT.parent / "shared" / "msl" / "4.0.0", Path("/work/shared/msl/4.0.0")]
#: The slow examples run with CABLEROBOTS_MSL_SLOW=1 (see tests/msl/README.md).
SLOW_ENV = "CABLEROBOTS_MSL_SLOW"


def msl_root() -> Path | None:
    """The folder holding Modelica/, ModelicaServices/ and Complex.mo of MSL 4.0.0, or None."""
    candidates = [Path(os.environ[MSL_ENV])] if os.environ.get(MSL_ENV) else MSL_CANDIDATES
    for folder in candidates:
        if (folder / "Modelica" / "package.mo").is_file() and (folder / "Complex.mo").is_file():
            return folder
    return None


def msl_libraries(root: Path) -> list[Path]:
    """The three libraries of the MSL, as a user gives them (``--library`` three times)."""
    return [root / "Modelica", root / "ModelicaServices", root / "Complex.mo"]


@pytest.fixture(scope="session")
def msl() -> Path:
    root = msl_root()
    if root is None:
        pytest.skip(f"MSL 4.0.0 not found (set ${MSL_ENV}, or put it at ../shared/msl/4.0.0 or /work/shared/msl/4.0.0)")
    return root


@pytest.fixture(scope="session")
def msl_fmu_dir(tmp_path_factory) -> Path:
    env = os.environ.get("CABLEROBOTS_TEST_FMU_DIR")
    folder = Path(env) / "msl" if env else tmp_path_factory.mktemp("msl-fmus")
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@pytest.fixture(scope="session")
def msl_fmu(msl, msl_fmu_dir) -> Callable[..., Path]:
    """``msl_fmu(model, library=None)``: the FMU (ME and CS) of ``model``, exported from the MSL
    (and ``library`` before it) when missing or stale."""
    def fmu(model: str, library: Path | None = None) -> Path:
        libraries = ([library] if library else []) + msl_libraries(msl)
        return ensure_fmu(libraries, model, msl_fmu_dir, backend="builtin")

    return fmu


def pytest_collection_modifyitems(config, items):
    if os.environ.get(SLOW_ENV):
        return
    skip = pytest.mark.skip(reason=f"slow MSL export: run with {SLOW_ENV}=1 (tests/msl/README.md)")
    for item in items:
        if "msl_slow" in item.keywords:
            item.add_marker(skip)
