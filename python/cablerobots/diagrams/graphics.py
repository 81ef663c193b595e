"""From annotations to shapes: the icon or diagram layer of a class as a flat list of polygons,
polylines and texts in the layer's coordinates, with every placement transformation applied.

Follows the Modelica specification's graphical annotations (section 18.6): a component's icon
coordinate system is mapped to its ``extent``, rotated counter-clockwise about ``{0, 0}``,
then shifted to ``origin``; base-class graphics are drawn behind a class's own; connectors
show their diagram layer in a diagram and their icon layer in an icon; texts substitute
``%name``, ``%class`` and ``%parameter``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any, overload

from ..errors import InputError
from .reader import Component, Library, ModelicaClass, Name, Record

Point = tuple[float, float]
Box = tuple[float, float, float, float]  # xmin, ymin, xmax, ymax
DEFAULT_EXTENT = ((-100.0, -100.0), (100.0, 100.0))
PT_TO_UNITS = 0.3528  # 1 pt in drawing units (mm)


@dataclass(frozen=True)
class Affine:
    """x' = a*x + b*y + e, y' = c*x + d*y + f."""

    a: float = 1.0
    b: float = 0.0
    c: float = 0.0
    d: float = 1.0
    e: float = 0.0
    f: float = 0.0

    def __matmul__(self, o: Affine) -> Affine:  # self after o
        return Affine(self.a * o.a + self.b * o.c, self.a * o.b + self.b * o.d,
                      self.c * o.a + self.d * o.c, self.c * o.b + self.d * o.d,
                      self.a * o.e + self.b * o.f + self.e, self.c * o.e + self.d * o.f + self.f)

    def apply(self, p: Point) -> Point:
        x, y = p
        return (self.a * x + self.b * y + self.e, self.c * x + self.d * y + self.f)

    @property
    def scale(self) -> float:
        return math.sqrt(abs(self.a * self.d - self.b * self.c))

    @staticmethod
    def translate(x: float, y: float) -> Affine:
        return Affine(e=x, f=y)

    @staticmethod
    def rotate(degrees: float) -> Affine:
        r = math.radians(degrees)
        return Affine(math.cos(r), -math.sin(r), math.sin(r), math.cos(r))


@dataclass
class Shape:
    """A polyline (closed or open) in final coordinates with its style."""

    points: list[Point]
    closed: bool
    stroke: tuple[int, int, int] | None
    width: float  # drawing units (mm), not scaled
    dash: str = "Solid"
    fill: tuple[int, int, int] | None = None
    hatch: str | None = None  # FillPattern name for hatched fills
    arrows: tuple[str, str] = ("None", "None")
    arrow_size: float = 3.0


@dataclass
class TextShape:
    """A text in its box: centre, width and height along the text's own axes, angle in degrees
    (counter-clockwise, kept within (-90, 90] so that no text reads upside down)."""

    center: Point
    width: float
    height: float
    angle: float
    text: str
    color: tuple[int, int, int]
    size: float  # text height in final units; 0 = fit the box
    align: str = "Center"
    bold: bool = False
    italic: bool = False

    def corners(self) -> list[Point]:
        r = math.radians(self.angle)
        ux, uy, vx, vy = math.cos(r), math.sin(r), -math.sin(r), math.cos(r)
        cx, cy = self.center
        return [(cx + sx * self.width / 2 * ux + sy * self.height / 2 * vx,
                 cy + sx * self.width / 2 * uy + sy * self.height / 2 * vy) for sx, sy in
                ((-1, -1), (1, -1), (1, 1), (-1, 1))]


@dataclass
class Drawing:
    extent: Box  # the layer's coordinate system
    shapes: list[Shape | TextShape] = field(default_factory=list)
    title: str = ""

    def bounds(self) -> Box:
        xs = [self.extent[0], self.extent[2]]
        ys = [self.extent[1], self.extent[3]]
        for s in self.shapes:
            if isinstance(s, Shape):
                xs += [p[0] for p in s.points]
                ys += [p[1] for p in s.points]
            elif s.text:
                xs += [p[0] for p in s.corners()]
                ys += [p[1] for p in s.corners()]
        return min(xs), min(ys), max(xs), max(ys)


# -- annotation helpers ---------------------------------------------------------------------

def _points(value: Any) -> list[Point]:
    if not isinstance(value, list):
        return []
    return [(float(p[0]), float(p[1])) for p in value if isinstance(p, list) and len(p) == 2
            and all(isinstance(v, (int, float)) for v in p)]


@overload
def _color(value: Any, default: tuple[int, int, int]) -> tuple[int, int, int]: ...
@overload
def _color(value: Any, default: None) -> tuple[int, int, int] | None: ...
def _color(value: Any, default: tuple[int, int, int] | None) -> tuple[int, int, int] | None:
    if isinstance(value, list) and len(value) == 3 and all(isinstance(v, (int, float)) for v in value):
        return (int(value[0]), int(value[1]), int(value[2]))
    return default


def _enum(value: Any, default: str) -> str:
    return value.last if isinstance(value, Name) else default


def _number(value: Any, default: float) -> float:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else default


def layer(cls: ModelicaClass, which: str) -> Record | None:
    value = cls.annotation.get(which)
    return value if isinstance(value, Record) else None


def coordinate_extent(library: Library, cls: ModelicaClass, which: str) -> tuple[Point, Point]:
    """The layer's coordinate system: the class's own, else the first base's, else the default."""
    lay = layer(cls, which)
    system = lay.get("coordinateSystem") if lay else None
    if isinstance(system, Record):
        pts = _points(system.get("extent"))
        if len(pts) == 2:
            (x1, y1), (x2, y2) = pts
            return (min(x1, x2), min(y1, y2)), (max(x1, x2), max(y1, y2))
    for base in library.bases(cls):
        return coordinate_extent(library, base, which)
    return DEFAULT_EXTENT


def transformation(record: Record, child_extent: tuple[Point, Point]) -> Affine:
    """The map of a Placement ``transformation(...)`` from the child's coordinates to the parent's."""
    pts = _points(record.get("extent"))
    if len(pts) != 2:
        raise InputError(f"a placement {record.name} has no extent")
    (x1, y1), (x2, y2) = pts
    (cx1, cy1), (cx2, cy2) = child_extent
    sx, sy = (x2 - x1) / (cx2 - cx1), (y2 - y1) / (cy2 - cy1)
    fit = Affine(sx, 0, 0, sy, x1 - cx1 * sx, y1 - cy1 * sy)
    origin = _points([record.get("origin", [0, 0])])
    ox, oy = origin[0] if origin else (0.0, 0.0)
    return Affine.translate(ox, oy) @ Affine.rotate(_number(record.get("rotation"), 0.0)) @ fit


def placement_record(component: Component, icon_layer: bool) -> Record | None:
    placement = component.placement
    if placement is None:
        return None
    if icon_layer and isinstance(placement.get("iconTransformation"), Record):
        return placement.get("iconTransformation")
    value = placement.get("transformation")
    return value if isinstance(value, Record) else None


def _visible(component: Component, icon_layer: bool) -> bool:
    placement = component.placement
    if placement is None:
        return False
    key = "iconVisible" if icon_layer and "iconVisible" in placement.args else "visible"
    return placement.get(key, True) is not False


# -- drawing ----------------------------------------------------------------------------------

@dataclass
class _Context:
    """What %-macros of a text refer to: the component drawn and the modifiers applied to it."""

    name: str
    cls: ModelicaClass
    modifiers: dict[str, str]


class Renderer:
    def __init__(self, library: Library):
        self.library = library

    # public
    def icon(self, cls: ModelicaClass) -> Drawing:
        (x1, y1), (x2, y2) = coordinate_extent(self.library, cls, "Icon")
        drawing = Drawing((x1, y1, x2, y2), title=cls.name)
        self._class_icon(cls, Affine(), _Context(cls.short_name, cls, {}), drawing.shapes, depth=0)
        return drawing

    def diagram(self, cls: ModelicaClass) -> Drawing:
        (x1, y1), (x2, y2) = coordinate_extent(self.library, cls, "Diagram")
        drawing = Drawing((x1, y1, x2, y2), title=cls.name)
        context = _Context(cls.short_name, cls, {})
        self._primitives(cls, "Diagram", Affine(), context, drawing.shapes)
        for component, owner in self.library.all_components(cls):
            record = placement_record(component, icon_layer=False)
            if record is None or not _visible(component, icon_layer=False):
                continue
            child = self.library.resolve_type(component, owner)
            if child is None:
                continue
            which = shown_layer(self.library, child, icon_layer=False)
            child_context = _Context(component.name, child, component.modifiers)
            t = transformation(record, coordinate_extent(self.library, child, which))
            if which == "Diagram":
                self._primitives(child, "Diagram", t, child_context, drawing.shapes)
            else:
                self._class_icon(child, t, child_context, drawing.shapes, depth=1)
        for connect in self.library.all_connects(cls):
            line = connect.line_annotation
            if line is not None:
                self._line(line, Affine(), drawing.shapes)
        return drawing

    # internals
    def _class_icon(self, cls: ModelicaClass, t: Affine, context: _Context, out: list, depth: int) -> None:
        if depth > 8:
            raise InputError(f"icons nested too deeply at {cls.name}")
        self._primitives(cls, "Icon", t, context, out)
        for component, owner in self.library.all_components(cls):
            if component.protected:
                continue
            record = placement_record(component, icon_layer=True)
            if record is None or not _visible(component, icon_layer=True):
                continue
            child = self.library.resolve_type(component, owner)
            if child is None or not self.library.is_connector(child):
                continue
            ct = t @ transformation(record, coordinate_extent(self.library, child, "Icon"))
            self._class_icon(child, ct, _Context(component.name, child, component.modifiers), out, depth + 1)

    def _primitives(self, cls: ModelicaClass, which: str, t: Affine, context: _Context, out: list) -> None:
        for base in self.library.bases(cls):
            self._primitives(base, which, t, context, out)
        lay = layer(cls, which)
        graphics = lay.get("graphics") if lay else None
        for item in graphics if isinstance(graphics, list) else []:
            if isinstance(item, Record) and item.get("visible", True) is not False:
                self._primitive(item, t, context, out)

    def _primitive(self, item: Record, t: Affine, context: _Context, out: list) -> None:
        origin = _points([item.get("origin", [0, 0])])
        ox, oy = origin[0] if origin else (0.0, 0.0)
        t = t @ Affine.translate(ox, oy) @ Affine.rotate(_number(item.get("rotation"), 0.0))
        kind = item.name.split(".")[-1]
        if kind == "Line":
            self._line(item, t, out)
        elif kind in ("Rectangle", "Ellipse", "Polygon"):
            outline = _outline(kind, item)
            if len(outline) >= 2:
                out.append(self._filled(item, [t.apply(p) for p in outline],
                                        closed=kind != "Ellipse" or _closure(item) != "None"))
        elif kind == "Text":
            pts = _points(item.get("extent"))
            if len(pts) == 2:
                (x1, y1), (x2, y2) = pts
                angle = math.degrees(math.atan2(t.c, t.a))
                if angle > 90.0 + 1e-9:
                    angle -= 180.0
                elif angle <= -90.0 + 1e-9:
                    angle += 180.0
                styles = item.get("textStyle", [])
                styles = {s.last for s in styles if isinstance(s, Name)} if isinstance(styles, list) else set()
                font = _number(item.get("fontSize"), 0.0)
                text = self._substitute(str(item.get("textString", item.get("string", ""))), context)
                out.append(TextShape(t.apply(((x1 + x2) / 2, (y1 + y2) / 2)), abs(x2 - x1) * math.hypot(t.a, t.c),
                                     abs(y2 - y1) * math.hypot(t.b, t.d), angle, text,
                                     _color(item.get("textColor", item.get("lineColor")), (0, 0, 0)),
                                     font * PT_TO_UNITS * t.scale if font else 0.0,
                                     _enum(item.get("horizontalAlignment"), "Center"),
                                     "Bold" in styles, "Italic" in styles))

    def _line(self, item: Record, t: Affine, out: list) -> None:
        pts = _points(item.get("points"))
        if len(pts) < 2:
            return
        if _enum(item.get("smooth"), "None") == "Bezier":
            pts = _bezier(pts)
        arrows = item.get("arrow")
        arrow = (_enum(arrows[0], "None"), _enum(arrows[1], "None")) if isinstance(arrows, list) and len(
            arrows) == 2 else ("None", "None")
        pattern = _enum(item.get("pattern"), "Solid")
        if pattern == "None":
            return
        out.append(Shape([t.apply(p) for p in pts], False, _color(item.get("color"), (0, 0, 0)),
                         _number(item.get("thickness"), 0.25), pattern, arrows=arrow,
                         arrow_size=_number(item.get("arrowSize"), 3.0) * t.scale))

    def _filled(self, item: Record, points: list[Point], closed: bool) -> Shape:
        pattern = _enum(item.get("fillPattern"), "None")
        fill = _color(item.get("fillColor"), (0, 0, 0)) if pattern != "None" and closed else None
        hatch = pattern if pattern not in ("None", "Solid", "HorizontalCylinder", "VerticalCylinder",
                                           "Sphere") else None
        line = _enum(item.get("pattern"), "Solid")
        stroke = _color(item.get("lineColor"), (0, 0, 0)) if line != "None" else None
        if hatch:  # the hatch lines take the line colour, over the fill colour
            hatch_fill = fill
            return Shape(points, closed, stroke, _number(item.get("lineThickness"), 0.25), line,
                         hatch_fill, hatch=hatch)
        return Shape(points, closed, stroke, _number(item.get("lineThickness"), 0.25), line, fill)

    def _substitute(self, text: str, context: _Context) -> str:
        def value(m: re.Match) -> str:
            key = m.group(1) or m.group(2)
            if key == "%":
                return "%"
            if key == "name":
                return context.name
            if key == "class":
                return context.cls.short_name
            if key in context.modifiers:
                return context.modifiers[key]
            default = self.library.parameter_value(context.cls, key)
            return default if default is not None else m.group(0)

        return re.sub(r"%(?:\{([^}]*)\}|(%|[A-Za-z_][A-Za-z0-9_.]*))", value, text)


def _closure(item: Record) -> str:
    start, end = _number(item.get("startAngle"), 0.0), _number(item.get("endAngle"), 360.0)
    default = "Chord" if (start, end) == (0.0, 360.0) else "Radial"
    return _enum(item.get("closure"), default)


def _outline(kind: str, item: Record) -> list[Point]:
    if kind == "Polygon":
        pts = _points(item.get("points"))
        if _enum(item.get("smooth"), "None") == "Bezier" and len(pts) > 2:
            pts = _bezier(pts + [pts[0]])
        return pts
    ext = _points(item.get("extent"))
    if len(ext) != 2:
        return []
    (x1, y1), (x2, y2) = ext
    xmin, xmax, ymin, ymax = min(x1, x2), max(x1, x2), min(y1, y2), max(y1, y2)
    if kind == "Rectangle":
        r = min(_number(item.get("radius"), 0.0), (xmax - xmin) / 2, (ymax - ymin) / 2)
        if r <= 0:
            return [(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]
        corners: list[Point] = []
        for cx, cy, a0 in ((xmax - r, ymin + r, -90), (xmax - r, ymax - r, 0), (xmin + r, ymax - r, 90),
                           (xmin + r, ymin + r, 180)):
            corners += [(cx + r * math.cos(math.radians(a0 + k * 15)), cy + r * math.sin(math.radians(a0 + k * 15)))
                        for k in range(7)]
        return corners
    cx, cy, rx, ry = (xmin + xmax) / 2, (ymin + ymax) / 2, (xmax - xmin) / 2, (ymax - ymin) / 2
    start, end = _number(item.get("startAngle"), 0.0), _number(item.get("endAngle"), 360.0)
    n = max(8, int(abs(end - start) / 5))
    arc = [(cx + rx * math.cos(math.radians(start + (end - start) * k / n)),
            cy + ry * math.sin(math.radians(start + (end - start) * k / n))) for k in range(n + 1)]
    if _closure(item) == "Radial" and (start, end) != (0.0, 360.0):
        arc.append((cx, cy))
    return arc


def _bezier(pts: list[Point]) -> list[Point]:
    """Quadratic splines through the segment midpoints, as the specification's Smooth.Bezier."""
    if len(pts) < 3:
        return pts
    mids = [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in zip(pts, pts[1:])]
    out = [pts[0], mids[0]]
    for k in range(1, len(pts) - 1):
        p0, c, p1 = mids[k - 1], pts[k], mids[k]
        for j in range(1, 9):
            s = j / 8
            out.append(((1 - s) ** 2 * p0[0] + 2 * (1 - s) * s * c[0] + s ** 2 * p1[0],
                        (1 - s) ** 2 * p0[1] + 2 * (1 - s) * s * c[1] + s ** 2 * p1[1]))
    out.append(pts[-1])
    return out


def has_graphics(library: Library, cls: ModelicaClass, which: str) -> bool:
    """Whether the layer ``which`` of ``cls`` or of a base class draws anything."""
    lay = layer(cls, which)
    if lay is not None and lay.get("graphics"):
        return True
    return any(has_graphics(library, b, which) for b in library.bases(cls))


def shown_layer(library: Library, cls: ModelicaClass, icon_layer: bool) -> str:
    """The layer of ``cls`` that stands for an instance of it: its icon, except for a connector
    in a diagram layer, which shows its own diagram layer where it has one (spec 18.6.4)."""
    if not icon_layer and library.is_connector(cls) and has_graphics(library, cls, "Diagram"):
        return "Diagram"
    return "Icon"


def _mapped_box(t: Affine, box: Box) -> Box:
    corners = [t.apply(p) for p in ((box[0], box[1]), (box[2], box[3]), (box[0], box[3]), (box[2], box[1]))]
    xs, ys = [p[0] for p in corners], [p[1] for p in corners]
    return min(xs), min(ys), max(xs), max(ys)


def placement_box(library: Library, component: Component, owner: ModelicaClass, icon_layer: bool = False) -> Box | None:
    """The extent a component's placement covers in its owner's diagram (or icon) layer."""
    record = placement_record(component, icon_layer)
    cls = library.resolve_type(component, owner)
    if record is None or cls is None:
        return None
    (x1, y1), (x2, y2) = ext = coordinate_extent(library, cls, shown_layer(library, cls, icon_layer))
    return _mapped_box(transformation(record, ext), (x1, y1, x2, y2))


def connector_box(library: Library, cls: ModelicaClass, reference: str) -> Box | None:
    """Where the connector ``reference`` (``a.b`` or ``b``, subscripts ignored) of a connect
    equation of ``cls`` sits in the diagram layer of ``cls``: its transformed extent."""
    parts = [re.sub(r"\[.*?\]", "", p) for p in _split_reference(reference)]
    components = {c.name: (c, owner) for c, owner in library.all_components(cls)}
    if len(parts) not in (1, 2) or parts[0] not in components:
        return None
    first, owner = components[parts[0]]
    if len(parts) == 1:
        return placement_box(library, first, owner)
    first_cls = library.resolve_type(first, owner)
    record = placement_record(first, icon_layer=False)
    if first_cls is None or record is None:
        return None
    inner = {c.name: (c, o) for c, o in library.all_components(first_cls)}
    if parts[1] not in inner:
        return None
    box = placement_box(library, *inner[parts[1]], icon_layer=True)
    outer = transformation(record, coordinate_extent(library, first_cls, "Icon"))
    return _mapped_box(outer, box) if box is not None else None


def _split_reference(reference: str) -> list[str]:
    parts, depth, current = [], 0, ""
    for ch in reference:
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        if ch == "." and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += ch
    parts.append(current)
    return parts
