"""FMUs of the CableRobots library for the study tests, built once and shared.

They go to ``build/test-fmus`` of the checkout; the exporter rebuilds an FMU only when its
sources changed, and a file lock makes parallel test workers build each FMU once.
"""

from __future__ import annotations

from pathlib import Path

FMU_DIR = Path(__file__).resolve().parents[1] / "build" / "test-fmus"


def fmu_dir() -> Path:
    FMU_DIR.mkdir(parents=True, exist_ok=True)
    return FMU_DIR
