"""Command line interface: ``cablerobots <command>``. The only place that maps errors to
exit codes: 0 success, 1 a failed check or an error with a one-line message, 2 bad usage."""

from __future__ import annotations

import argparse
import sys

from .errors import CableRobotsError
from .library import FMUS_HELP, LIBRARY_HELP


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def cmd_export(args: argparse.Namespace) -> int:
    from .export import export_fmu_report
    from .library import resolve_library

    report = export_fmu_report(resolve_library(args.library), args.model, args.out, backend=args.backend,
                               fmi_type=args.fmi_type, progress=_say if args.verbose else None)
    print(report.fmu)
    return 0


def cmd_fmus(args: argparse.Namespace) -> int:
    from .export import ensure_fmu, export_fmu
    from .library import example_models, resolve_fmu_dir, resolve_library

    library = resolve_library(args.library)
    out = resolve_fmu_dir(args.out)
    models = args.model or example_models(library)
    if not models:
        raise CableRobotsError(f"no example models found in {library}")
    for i, model in enumerate(models, 1):
        _say(f"[{i}/{len(models)}] {model}")
        build = export_fmu if args.force else ensure_fmu
        print(build(library, model, out, backend=args.backend))
    return 0


def cmd_library(args: argparse.Namespace) -> int:
    from .library import resolve_fmu_dir, resolve_library

    library = resolve_library(args.library)
    if not (library / "package.mo").is_file():
        raise CableRobotsError(f"Modelica library not found at {library} (no package.mo)")
    print(library.resolve())
    _say(f"FMUs: {resolve_fmu_dir(args.fmus).resolve()}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cablerobots", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("export", help="export one Modelica model to an FMU")
    p.add_argument("--library", help="a .mo file or a package directory with package.mo "
                   "(default: $CABLEROBOTS_LIBRARY, else the CableRobots library this package carries)")
    p.add_argument("--model", required=True, help="full class name, e.g. CableRobots.Examples.SagTest")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--backend", default="auto", choices=["auto", "builtin", "openmodelica"])
    p.add_argument("--fmi-type", default="me_cs", choices=["me", "cs", "me_cs"])
    p.add_argument("-v", "--verbose", action="store_true", help="show the export stages")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("fmus", help="export every example model of the library (when missing or stale)")
    p.add_argument("--library", help=LIBRARY_HELP)
    p.add_argument("--model", action="append", help="only this model (repeatable)")
    p.add_argument("--out", help=FMUS_HELP)
    p.add_argument("--backend", default="auto", choices=["auto", "builtin", "openmodelica"])
    p.add_argument("--force", action="store_true", help="rebuild even when up to date")
    p.set_defaults(func=cmd_fmus)

    p = sub.add_parser("library", help="print the path of the CableRobots Modelica library (for OMEdit: "
                       "File > Load Library) and where FMUs are built")
    p.add_argument("--library", help=LIBRARY_HELP)
    p.add_argument("--fmus", help=FMUS_HELP)
    p.set_defaults(func=cmd_library)

    from . import studies

    studies.add_commands(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except CableRobotsError as err:
        _say(f"error: {err}")
        return 1
    except KeyboardInterrupt:
        _say("interrupted")
        return 130


if __name__ == "__main__":
    sys.exit(main())
