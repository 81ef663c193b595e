"""Writes a :class:`~.graphics.Drawing` as SVG (directly) or PNG (through matplotlib)."""

from __future__ import annotations

import math
import os
import tempfile
from html import escape
from pathlib import Path

from ..errors import InputError
from .graphics import Drawing, TextShape

PIXELS_PER_UNIT = 3.0
MARGIN = 10.0  # drawing units around the bounds
_DASHES = {"Dash": (6, 3), "Dot": (1, 2), "DashDot": (6, 2, 1, 2), "DashDotDot": (6, 2, 1, 2, 1, 2)}
_HATCH_SVG = {
    "Horizontal": ["M0,2 L4,2"], "Vertical": ["M2,0 L2,4"], "Cross": ["M0,2 L4,2", "M2,0 L2,4"],
    "Forward": ["M0,4 L4,0", "M-1,1 L1,-1", "M3,5 L5,3"], "Backward": ["M0,0 L4,4", "M-1,3 L1,5", "M3,-1 L5,1"],
    "CrossDiag": ["M0,4 L4,0", "M0,0 L4,4"],
}
_HATCH_MPL = {"Horizontal": "---", "Vertical": "|||", "Cross": "+++", "Forward": "///", "Backward": "\\\\\\",
              "CrossDiag": "xxx"}


def _stroke_px(width: float) -> float:
    """Line thickness in pixels: the 0.25 mm default is one pixel, as in OMEdit at 100 %."""
    return max(1.0, width * 4.0)


def _fit_text_height(shape: TextShape) -> float:
    """Height of a text that fills its box (fontSize = 0), in drawing units."""
    width, height = shape.width, shape.height
    lines = shape.text.split("\n")
    longest = max((len(line) for line in lines), default=1) or 1
    h = height / len(lines)
    return min(h * 0.9, width / (0.58 * longest)) if width > 0 else h * 0.9


def _arrow_head(a: tuple[float, float], b: tuple[float, float], size: float) -> list[tuple[float, float]]:
    """Triangle with its tip at b, pointing from a to b."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(dx, dy) or 1.0
    ux, uy = dx / n, dy / n
    base = (b[0] - ux * size, b[1] - uy * size)
    half = size / 3
    return [b, (base[0] - uy * half, base[1] + ux * half), (base[0] + uy * half, base[1] - ux * half)]


def _text_anchor(shape: TextShape, h: float) -> tuple[str, float, float]:
    """SVG text-anchor and the anchor point of a text (centre, or the left/right end of its box)."""
    r = math.radians(shape.angle)
    shift = {"Left": -1.0, "Right": 1.0}.get(shape.align, 0.0) * shape.width / 2
    x, y = shape.center[0] + shift * math.cos(r), shape.center[1] + shift * math.sin(r)
    return {"Left": "start", "Right": "end"}.get(shape.align, "middle"), x, y


def _rgb(color: tuple[int, int, int]) -> str:
    return "#{:02x}{:02x}{:02x}".format(*color)


def to_svg(drawing: Drawing) -> str:
    x0, y0, x1, y1 = drawing.bounds()
    x0, y0, x1, y1 = x0 - MARGIN, y0 - MARGIN, x1 + MARGIN, y1 + MARGIN
    s = PIXELS_PER_UNIT
    width, height = (x1 - x0) * s, (y1 - y0) * s

    def xy(p: tuple[float, float]) -> str:
        return f"{(p[0] - x0) * s:.2f},{(y1 - p[1]) * s:.2f}"

    defs: dict[str, str] = {}
    body: list[str] = []
    for shape in drawing.shapes:
        if isinstance(shape, TextShape):
            if not shape.text:
                continue
            h = shape.size or _fit_text_height(shape)
            anchor, x, y = _text_anchor(shape, h)
            weight = ' font-weight="bold"' if shape.bold else ""
            style = ' font-style="italic"' if shape.italic else ""
            X, Y = (x - x0) * s, (y1 - y) * s
            rotate = f' transform="rotate({-shape.angle:.2f} {X:.2f} {Y:.2f})"' if shape.angle else ""
            lines = shape.text.split("\n")
            tspans = "".join(f'<tspan x="{X:.2f}" dy="{(0 if k == 0 else h * s):.2f}">{escape(line)}</tspan>'
                             for k, line in enumerate(lines))
            body.append(f'<text x="{X:.2f}" y="{Y - (len(lines) - 1) * h * s / 2:.2f}" font-family="sans-serif" '
                        f'font-size="{h * s:.2f}" text-anchor="{anchor}" dominant-baseline="central" '
                        f'fill="{_rgb(shape.color)}"{weight}{style}{rotate}>{tspans}</text>')
            continue
        pts = " ".join(xy(p) for p in shape.points)
        stroke = f'stroke="{_rgb(shape.stroke)}" stroke-width="{_stroke_px(shape.width):.2f}"' if shape.stroke \
            else 'stroke="none"'
        dash = _DASHES.get(shape.dash)
        if dash:
            stroke += f' stroke-dasharray="{",".join(str(d * _stroke_px(shape.width)) for d in dash)}"'
        if shape.closed:
            fill = _rgb(shape.fill) if shape.fill else "none"
            if shape.hatch:
                key = f"h{shape.hatch}{_rgb(shape.stroke or (0, 0, 0))[1:]}{_rgb(shape.fill or (255, 255, 255))[1:]}"
                hatch_lines = "".join(f'<path d="{d}" stroke="{_rgb(shape.stroke or (0, 0, 0))}" stroke-width="0.5"/>'
                                for d in _HATCH_SVG.get(shape.hatch, []))
                background = f'<rect width="4" height="4" fill="{fill}"/>' if shape.fill else ""
                defs[key] = (f'<pattern id="{key}" width="4" height="4" patternUnits="userSpaceOnUse" '
                             f'patternTransform="scale({s / 1.5:.2f})">{background}{hatch_lines}</pattern>')
                fill = f"url(#{key})"
            body.append(f'<polygon points="{pts}" fill="{fill}" {stroke} stroke-linejoin="round"/>')
        else:
            body.append(f'<polyline points="{pts}" fill="none" {stroke} stroke-linejoin="round"/>')
            for end, (a, b) in zip(shape.arrows, ((shape.points[1], shape.points[0]),
                                                  (shape.points[-2], shape.points[-1]))):
                if end in ("Filled", "Open", "Half") and shape.stroke:
                    head = " ".join(xy(p) for p in _arrow_head(a, b, shape.arrow_size))
                    fill = _rgb(shape.stroke) if end == "Filled" else "none"
                    body.append(f'<polygon points="{head}" fill="{fill}" {stroke}/>')
    title = f"<title>{escape(drawing.title)}</title>" if drawing.title else ""
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
            f'viewBox="0 0 {width:.2f} {height:.2f}">{title}'
            f'<rect width="100%" height="100%" fill="white"/>'
            f'<defs>{"".join(defs.values())}</defs>\n' + "\n".join(body) + "\n</svg>\n")


def to_png(drawing: Drawing, path: Path, dpi: int = 100) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    x0, y0, x1, y1 = drawing.bounds()
    x0, y0, x1, y1 = x0 - MARGIN, y0 - MARGIN, x1 + MARGIN, y1 + MARGIN
    s = PIXELS_PER_UNIT
    fig = plt.figure(figsize=((x1 - x0) * s / dpi, (y1 - y0) * s / dpi), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.axis("off")
    px_to_pt = 72.0 / dpi

    def rgb(c: tuple[int, int, int]) -> tuple[float, float, float]:
        return (c[0] / 255, c[1] / 255, c[2] / 255)

    for z, shape in enumerate(drawing.shapes):
        if isinstance(shape, TextShape):
            if not shape.text:
                continue
            h = shape.size or _fit_text_height(shape)
            anchor, x, y = _text_anchor(shape, h)
            ax.text(x, y, shape.text, ha={"start": "left", "end": "right"}.get(anchor, "center"), va="center",
                    fontsize=h * s * px_to_pt / 1.15, color=rgb(shape.color), zorder=z, rotation=shape.angle,
                    rotation_mode="anchor", fontweight="bold" if shape.bold else "normal",
                    fontstyle="italic" if shape.italic else "normal", linespacing=1.0)
            continue
        lw = _stroke_px(shape.width) * px_to_pt
        dash = _DASHES.get(shape.dash)
        linestyle = (0, tuple(d * _stroke_px(shape.width) * px_to_pt / lw for d in dash)) if dash else "solid"
        if shape.closed:
            ax.add_patch(Polygon(shape.points, closed=True, zorder=z, linewidth=lw if shape.stroke else 0,
                                 edgecolor=rgb(shape.stroke) if shape.stroke else "none",
                                 facecolor=rgb(shape.fill) if shape.fill else "none", linestyle=linestyle,
                                 hatch=_HATCH_MPL.get(shape.hatch or "", None), joinstyle="round"))
            continue
        if not shape.stroke:
            continue
        xs, ys = zip(*shape.points)
        ax.plot(xs, ys, color=rgb(shape.stroke), linewidth=lw, linestyle=linestyle, zorder=z,
                solid_joinstyle="round", solid_capstyle="round")
        ends = ((shape.points[1], shape.points[0]), (shape.points[-2], shape.points[-1]))
        for end, (a, b) in zip(shape.arrows, ends):
            if end in ("Filled", "Open", "Half"):
                ax.add_patch(Polygon(_arrow_head(a, b, shape.arrow_size), closed=True, zorder=z, linewidth=lw,
                                     edgecolor=rgb(shape.stroke),
                                     facecolor=rgb(shape.stroke) if end == "Filled" else "none"))
    fig.savefig(path, dpi=dpi, facecolor="white")
    plt.close(fig)


def write(drawing: Drawing, out: Path | str) -> Path:
    """Write ``drawing`` to ``out`` (``.svg`` or ``.png``) through a temporary file and a rename."""
    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".svg", ".png"):
        raise InputError(f"{out}: the diagram file must end in .svg or .png")
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.stem}-", suffix=suffix, dir=out.parent)
    os.close(fd)
    try:
        if suffix == ".svg":
            Path(tmp).write_text(to_svg(drawing), encoding="utf-8")
        else:
            to_png(drawing, Path(tmp))
        os.chmod(tmp, 0o644)  # mkstemp makes it private; a picture is for everyone
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return out
