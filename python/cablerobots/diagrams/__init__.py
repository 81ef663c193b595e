"""Diagrams and icons of the Modelica library, drawn from its annotations.

:mod:`.reader` reads classes, components, connections and annotations; :mod:`.graphics` turns
a class's icon or diagram layer into shapes; :mod:`.render` writes them as SVG or PNG.
``cablerobots diagram CLASS [--icon] [--out FILE]`` is the command line.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import InputError
from .graphics import Drawing, Renderer
from .reader import Library, load_library
from .render import to_svg, write

__all__ = ["Drawing", "Library", "Renderer", "draw", "load_library", "to_svg", "write"]


def draw(library: Library, class_name: str, icon: bool = False) -> Drawing:
    """The diagram (or with ``icon`` the icon) layer of ``class_name`` as shapes."""
    cls = library.get(class_name)
    renderer = Renderer(library)
    return renderer.icon(cls) if icon else renderer.diagram(cls)


def cmd_diagram(args: argparse.Namespace) -> int:
    from ..library import default_library

    folder = Path(args.library) if args.library else default_library()
    library = load_library(folder)
    if args.check:
        from .checks import all_problems

        problems = all_problems(library)
        for problem in problems:
            print(problem)
        print(f"{len(problems)} annotation problem(s) in {folder}", file=sys.stderr)
        return 1 if problems else 0
    if args.figures:
        from .figures import render_figures

        for path in render_figures(library, Path(args.out) if args.out else folder / "Resources" / "Images"):
            print(path)
        return 0
    if not args.cls:
        raise InputError("name a CLASS to draw (or --figures, --check)")
    name = args.cls
    if name not in library.classes and f"{folder.name}.{name}" in library.classes:
        name = f"{folder.name}.{name}"
    out = Path(args.out) if args.out else Path(f"{name}{'.icon' if args.icon else ''}.svg")
    print(write(draw(library, name, icon=args.icon), out))
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("diagram", help="draw a library class's diagram or icon from its annotations")
    p.add_argument("cls", metavar="CLASS", nargs="?", help="class name, e.g. CableRobots.Cables.ElementaryCable "
                                                "(the library's name may be left out)")
    p.add_argument("--icon", action="store_true", help="draw the icon layer instead of the diagram")
    p.add_argument("--out", help="output file, .svg or .png (default: CLASS.svg in the current folder); "
                                   "with --figures a folder")
    p.add_argument("--figures", action="store_true",
                   help="draw the documentation's figures (the cable layers, CABLAR) into --out "
                        "(default: the library's Resources/Images)")
    p.add_argument("--check", action="store_true",
                   help="check the library's annotations instead (placements, lines, icons, units); exit 1 on problems")
    p.add_argument("--library", help="package directory (default: modelica/CableRobots)")
    p.set_defaults(func=cmd_diagram)
