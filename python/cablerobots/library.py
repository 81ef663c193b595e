"""Where the CableRobots Modelica library is, which of its models are examples, and where
built FMUs go.

The library is found, in this order: ``$CABLEROBOTS_LIBRARY``; ``modelica/CableRobots`` of the
source checkout this package runs from; the copy the wheel carries as package data
(``cablerobots/modelica/CableRobots``, put there by ``setup.py`` at build time). FMUs go to
``$CABLEROBOTS_FMUS``, else ``fmus/`` of the checkout, else the per-user cache
(``platformdirs.user_cache_dir("cablerobots")/fmus``).
"""

from __future__ import annotations

import os
from pathlib import Path

from .errors import InputError

PACKAGE = "CableRobots"
LIBRARY_ENV = "CABLEROBOTS_LIBRARY"
FMUS_ENV = "CABLEROBOTS_FMUS"

_PACKAGE_DIR = Path(__file__).resolve().parent
_PACKAGED_LIBRARY = _PACKAGE_DIR / "modelica" / PACKAGE


def checkout_root() -> Path | None:
    """The source checkout this package runs from (editable install or ``python/`` on the
    path), or None when it runs from an installed wheel."""
    root = _PACKAGE_DIR.parents[1]
    if (root / "pyproject.toml").is_file() and (root / "modelica" / PACKAGE / "package.mo").is_file():
        return root
    return None


def default_library() -> Path:
    """The library folder: $CABLEROBOTS_LIBRARY, else the checkout's, else the packaged copy."""
    env = os.environ.get(LIBRARY_ENV)
    if env:
        path = Path(env)
    else:
        root = checkout_root()
        path = root / "modelica" / PACKAGE if root else _PACKAGED_LIBRARY
    if not (path / "package.mo").is_file():
        raise InputError(f"Modelica library not found at {path} (set {LIBRARY_ENV} or pass --library)")
    return path


def resolve_library(library: str | Path | None) -> Path:
    """``library`` when given (a ``--library`` option), else :func:`default_library`."""
    return Path(library) if library else default_library()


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
    """Where built FMUs go: $CABLEROBOTS_FMUS, else ``fmus/`` of the checkout, else the
    per-user cache."""
    env = os.environ.get(FMUS_ENV)
    if env:
        return Path(env)
    root = checkout_root()
    if root is not None:
        return root / "fmus"
    from platformdirs import user_cache_dir

    return Path(user_cache_dir("cablerobots")) / "fmus"


def resolve_fmu_dir(fmu_dir: str | Path | None) -> Path:
    """``fmu_dir`` when given (a ``--fmus`` option), else :func:`default_fmu_dir`."""
    return Path(fmu_dir) if fmu_dir else default_fmu_dir()


FMUS_HELP = f"where FMUs are built (default: ${FMUS_ENV}, else fmus/ of a checkout, else the user cache)"
LIBRARY_HELP = f"Modelica library folder (default: ${LIBRARY_ENV}, else the library this package carries)"
