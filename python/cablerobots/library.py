"""Where the CableRobots Modelica library is, and which of its models are examples."""

from __future__ import annotations

import os
from pathlib import Path

from .errors import InputError

PACKAGE = "CableRobots"


def default_library() -> Path:
    """The library folder: $CABLEROBOTS_LIBRARY, else ``modelica/CableRobots`` of this checkout."""
    env = os.environ.get("CABLEROBOTS_LIBRARY")
    path = Path(env) if env else Path(__file__).resolve().parents[2] / "modelica" / PACKAGE
    if not (path / "package.mo").is_file():
        raise InputError(f"Modelica library not found at {path} (set CABLEROBOTS_LIBRARY)")
    return path


def package_order(folder: Path) -> list[str]:
    """The classes of a package folder in the order of its package.order."""
    order = folder / "package.order"
    if not order.is_file():
        raise InputError(f"{folder} has no package.order")
    return [line.strip() for line in order.read_text().splitlines() if line.strip()]


def example_models(library: Path | None = None) -> list[str]:
    """Full names of the models in the library's ``Examples`` package."""
    library = library or default_library()
    examples = library / "Examples"
    if not examples.is_dir():
        return []
    return [f"{library.name}.Examples.{name}" for name in package_order(examples)]


def default_fmu_dir() -> Path:
    """``fmus/`` of this checkout (where built FMUs go)."""
    return Path(__file__).resolve().parents[2] / "fmus"
