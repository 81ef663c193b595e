"""The pictures of the library's documentation and README: the diagrams of the paper's
Figures 2-4 (the three cable layers) and of CABLAR, rendered from the annotations into
``modelica/CableRobots/Resources/Images``."""

from __future__ import annotations

from pathlib import Path

from .graphics import Renderer
from .reader import Library
from .render import write

# file stem -> (class, icon layer?)
FIGURES: dict[str, tuple[str, bool]] = {
    "Figure2_ElementaryCable": ("CableRobots.Cables.ElementaryCable", False),
    "Figure3_IntermediateCable": ("CableRobots.Cables.IntermediateCable", False),
    "Figure4_ExtensibleCable": ("CableRobots.Cables.ExtensibleCable", False),
    "CABLAR": ("CableRobots.Robots.CABLAR", False),
}


def render_figures(library: Library, out_dir: Path | str, formats: tuple[str, ...] = ("svg", "png")) -> list[Path]:
    """Write every figure of :data:`FIGURES` in each format to ``out_dir``; the paths written."""
    renderer = Renderer(library)
    written = []
    for stem, (name, icon) in FIGURES.items():
        cls = library.get(name)
        drawing = renderer.icon(cls) if icon else renderer.diagram(cls)
        for suffix in formats:
            written.append(write(drawing, Path(out_dir) / f"{stem}.{suffix}"))
    return written
