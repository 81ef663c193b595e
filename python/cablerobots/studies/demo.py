"""``cablerobots demo``: the main job — build the FMUs, run the sag validation and the CABLAR
trajectory, write the report."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..library import FMUS_HELP


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def run(out: Path, fmu_dir: Path | None = None, backend: str = "auto", rules: tuple[str, ...] = ("paper", "series"),
        mode: str = "cs") -> int:
    """Returns 0 when every check passed, 1 otherwise (the report is written either way)."""
    from ..export import ensure_fmu
    from ..library import default_library, example_models, resolve_fmu_dir
    from ..output import prepare_output_dir
    from . import cablar, sag
    from .report import write_report

    prepare_output_dir(out)
    library = default_library()
    fmu_dir = resolve_fmu_dir(fmu_dir)
    models = example_models(library)
    fmus = []
    for i, model in enumerate(models, 1):
        _say(f"[{i}/{len(models)}] FMU {model}")
        fmus.append(str(ensure_fmu(library, model, fmu_dir, backend=backend, progress=_say)))
        print(f"built {fmus[-1]}")
    _say("sag validation (Table 6)")
    sag_report = sag.run(out=out / "sag", fmu_dir=fmu_dir, backend=backend)
    print(sag.format_report(sag_report))
    runs, dirs = {}, {}
    for rule in rules:
        name = f"{rule} stiffness, {mode}"
        _say(f"CABLAR trajectory: {name}")
        directory = out / f"cablar_{rule}"
        result = cablar.run(rule=rule, mode=mode, out=directory, fmu_dir=fmu_dir, backend=backend)
        print(cablar.format_summary(result.summary))
        runs[name], dirs[name] = result.summary, directory
    report = write_report(out, sag_report.summary, out / "sag", runs, dirs, fmus)
    print(f"report: {report}")
    return 0 if sag_report.passed else 1


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="the main job: build the FMUs, run the studies, write the report")
    p.add_argument("--out", default="results", help="results directory")
    p.add_argument("--fmus", help=FMUS_HELP)
    p.add_argument("--backend", default="auto", choices=["auto", "builtin", "openmodelica"])
    p.add_argument("--mode", default="cs", choices=["me", "cs", "cosim"], help="how to run CABLAR")
    p.set_defaults(func=lambda a: run(Path(a.out), a.fmus, a.backend, mode=a.mode))
