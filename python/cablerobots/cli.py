"""Command line interface: ``cablerobots <command>``. The only place that maps errors to
exit codes: 0 success, 1 a failed check or an error with a one-line message, 2 bad usage."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import CableRobotsError


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def cmd_export(args: argparse.Namespace) -> int:
    from .export import export_fmu_report

    report = export_fmu_report(args.library, args.model, args.out, backend=args.backend,
                               fmi_type=args.fmi_type, progress=_say if args.verbose else None)
    if args.verbose and not report.rebuilt:
        _say(f"{report.fmu} is up to date: another export built it while this one waited")
    print(report.fmu)
    return 0


def cmd_fmus(args: argparse.Namespace) -> int:
    from .export import ensure_fmu, export_fmu
    from .library import default_library, example_models

    library = Path(args.library) if args.library else default_library()
    models = args.model or example_models(library)
    if not models:
        raise CableRobotsError(f"no example models found in {library}")
    for i, model in enumerate(models, 1):
        _say(f"[{i}/{len(models)}] {model}")
        build = export_fmu if args.force else ensure_fmu
        print(build(library, model, args.out, backend=args.backend))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cablerobots", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("export", help="export one Modelica model to an FMU")
    p.add_argument("--library", required=True, help="a .mo file or a package directory with package.mo")
    p.add_argument("--model", required=True, help="full class name, e.g. CableRobots.Examples.SagTest")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--backend", default="auto", choices=["auto", "builtin", "openmodelica"])
    p.add_argument("--fmi-type", default="me_cs", choices=["me", "cs", "me_cs"])
    p.add_argument("-v", "--verbose", action="store_true", help="show the export stages")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("fmus", help="export every example model of the library (when missing or stale)")
    p.add_argument("--library", help="package directory (default: modelica/CableRobots)")
    p.add_argument("--model", action="append", help="only this model (repeatable)")
    p.add_argument("--out", default="fmus")
    p.add_argument("--backend", default="auto", choices=["auto", "builtin", "openmodelica"])
    p.add_argument("--force", action="store_true", help="rebuild even when up to date")
    p.set_defaults(func=cmd_fmus)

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
