"""``cablerobots demo``: the main job — build the FMUs, run the sag validation and the CABLAR
trajectory (animated for the paper's stiffness rule), check the examples and the sag study
against their references, write the report: ``index.html`` to open first, ``report.md`` and
``report.json``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..library import FMUS_HELP, add_backend_argument
from ..stiffness import StiffnessRule

# the regression cases the demo runs (~20 s): the examples and the sag study; `make regress`
# runs every case, the 70 s CABLAR runs too
REGRESSION_CASES = ["Examples.*", "Sag"]


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def run(out: Path, fmu_dir: Path | None = None, backend: str = "auto",
        rules: tuple[StiffnessRule, ...] = tuple(StiffnessRule), mode: str = "cs") -> int:
    """Returns 0 when every check passed, 1 otherwise (the report is written either way)."""
    from ..export import ensure_fmus
    from ..library import default_library, example_models, resolve_fmu_dir
    from ..output import prepare_output_dir, study_outputs
    from . import cablar, regress, sag
    from .index_page import write_index
    from .report import write_report

    prepare_output_dir(out)
    library = default_library()
    fmu_dir = resolve_fmu_dir(fmu_dir)
    models = example_models(library)
    # the examples and the CABLAR FMUs of the trajectory runs, two builds at a time, largest first
    rules = tuple(StiffnessRule.of(rule) for rule in rules)
    robots = [(cablar.CABLAR_MODEL, cablar.cablar_modifiers(rule=rule)) for rule in rules]
    requests: list[tuple[str, Mapping[str, Any] | None]] = [*robots, *((model, {}) for model in models)]
    _say(f"FMUs: {len(requests)} (built two at a time when missing or stale)")
    built = ensure_fmus(library, requests, fmu_dir, backend=backend,
                        done=lambda model, fmu: print(f"built {fmu}", flush=True))
    fmus = [str(f) for f in built]  # the CABLAR FMUs too: the report says how each was built
    with study_outputs(out) as stage:  # the studies' folders and the report as one unit
        _say("sag validation (Table 6)")
        sag_report = sag.run(out=stage / "sag", fmu_dir=fmu_dir, backend=backend)
        print(sag.format_report(sag_report))
        runs, dirs = {}, {}
        for rule in rules:
            name = f"{rule.name} stiffness, {mode}"
            _say(f"CABLAR trajectory: {name}")
            directory = stage / f"cablar_{rule.name}"
            animate = rule == rules[0]  # one animation: the paper's rule, the run the paper shows
            if animate:
                _say("  with its animation (animation.html, animation.gif)")
            result = cablar.run(rule=rule, mode=mode, out=directory, fmu_dir=fmu_dir, backend=backend,
                                animate=animate)
            print(cablar.format_summary(result.summary))
            runs[name], dirs[name] = result.summary, directory
        _say("regression: the examples and the sag study against their references")
        check = regress.run(REGRESSION_CASES, out=stage / "regress", fmu_dir=fmu_dir, backend=backend)
        print(f"regression: {'PASS' if check.passed else 'FAIL'} ({len(check.table)} signals of "
              f"{check.table['case'].nunique()} cases)")
        report = Path(out) / write_report(stage, sag_report.summary, stage / "sag", runs, dirs, fmus).relative_to(stage)
    print(f"report: {report}")
    print(f"open first: {write_index(out)}")  # after the studies' folders are in place: it reads them
    return 0 if sag_report.passed and check.passed else 1


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="the main job: build the FMUs, run the studies, write the report")
    p.add_argument("--out", default="results", help="results directory")
    p.add_argument("--fmus", help=FMUS_HELP)
    add_backend_argument(p)
    p.add_argument("--mode", default="cs", choices=["me", "cs", "cosim"], help="how to run CABLAR")
    p.set_defaults(func=lambda a: run(Path(a.out), a.fmus, a.backend, mode=a.mode))
