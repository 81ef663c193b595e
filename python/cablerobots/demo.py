"""``cablerobots demo``: the main job — build the FMUs and run the studies."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def run(out: Path, fmu_dir: Path, backend: str = "auto") -> int:
    from .export import ensure_fmu
    from .library import default_library, example_models

    library = default_library()
    models = example_models(library)
    for i, model in enumerate(models, 1):
        print(f"[{i}/{len(models)}] building {model}", file=sys.stderr, flush=True)
        print(f"built {ensure_fmu(library, model, fmu_dir, backend=backend)}")
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="the main job: build the FMUs, run the studies, write the report")
    p.add_argument("--out", default="results", help="results directory")
    p.add_argument("--fmus", default="fmus", help="where the FMUs are built")
    p.add_argument("--backend", default="auto", choices=["auto", "builtin", "openmodelica"])
    p.set_defaults(func=lambda a: run(Path(a.out), Path(a.fmus), a.backend))
