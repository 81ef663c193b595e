"""``inner``/``outer`` elements, resolved on rumoca's flat model.

rumoca 0.9.13 does not resolve ``outer`` elements: it instantiates each as a variable of its
own. :func:`.source_rewrite.rewrite_inner_outer` makes every outer element an ``input`` (or
leaves an outer parameter without a value) before rumoca reads the source; here every
variable of an outer element is replaced, in the DAE and the flat model, by the variable of
the ``inner`` element it stands for: the element of the same name declared ``inner`` in the
nearest enclosing instance (Modelica 3.6, section 5.4). An ``inner outer`` element's inner
half is the variable ``<name>__cablerobots_inner`` beside it.

A variable of a predefined type is known to be inner by its declaration (its span starts at
an ``inner`` declaration of that name); a component of a record type by its name only (the
fields' spans are the record's), the nearest enclosing instance with a non-outer component of
that name that some ``inner`` declaration declares.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import UnsupportedConstructError
from .source_map import SourceMap
from .source_rewrite import INNER_SUFFIX, InnerOuterDeclaration

PRE_PREFIX = "__pre__."  # rumoca's name of pre(v) (as in events.py)
_DAE_VARIABLES = ("x", "y", "u", "w", "p", "constants", "z", "m")


@dataclass
class _Outer:
    declaration: InnerOuterDeclaration
    file: Path
    parts: list[str]  # the instance path of the outer component, e.g. ["sub", "c[2]", "env"]
    rest: str  # what follows the component in the variable's name (".g" of a record field)


def split_name(name: str) -> list[str]:
    """``a.b[1,2].c`` -> ``["a", "b[1,2]", "c"]`` (dots inside subscripts kept)."""
    parts, depth, start = [], 0, 0
    for i, c in enumerate(name):
        if c == "[":
            depth += 1
        elif c == "]":
            depth -= 1
        elif c == "." and depth == 0:
            parts.append(name[start:i])
            start = i + 1
    parts.append(name[start:])
    return parts


def _ident(part: str) -> str:
    return part.split("[", 1)[0]


def resolve(dae: dict, flat: dict, sources: SourceMap,
            declarations: dict[Path, list[InnerOuterDeclaration]], copies: dict[str, Path]) -> None:
    """Replace the variables of outer elements by their inner ones in ``dae`` and ``flat``.

    ``declarations`` are the inner/outer declarations of every file (by the user's path);
    ``copies`` maps the path rumoca read (its token locations name it) to the user's path."""
    variables: dict[str, dict] = flat.get("variables") or {}
    _refuse_shared_alone(variables, declarations)
    if not any(d.kind == "outer" for ds in declarations.values() for d in ds):
        return
    outers = {name: found for name, entry in variables.items()
              if (found := _outer_of(name, entry, declarations, copies, sources)) is not None}
    if not outers:
        return
    _refuse_folded(dae, outers, sources)
    inner_names = {n for ds in declarations.values() for d in ds if d.kind == "inner" for n in d.names}
    renames = {name: _resolved(name, outers, variables, inner_names, declarations, sources) for name in outers}
    _refuse_outer_equations(dae, outers, renames)
    # the `= pre(name)` placeholders of discrete outer elements, and the bindings an outer
    # component's class gives its fields (the inner component has the same ones)
    bindings = {f"binding equation for {name}" for name in renames}
    for key in ("f_x", "f_z", "f_m"):
        if dae.get(key):
            dae[key] = [eq for eq in dae[key] if eq.get("origin") not in bindings]
    for name in renames:
        variables.pop(name, None)
        (dae.get("p") or {}).pop(PRE_PREFIX + name, None)
        for table in ("variable_type_names", "variable_final_flags"):
            (flat.get(table) or {}).pop(name, None)
        for key in _DAE_VARIABLES:
            (dae.get(key) or {}).pop(name, None)
    _rename(dae, renames)
    _rename(flat, renames)


def _refuse_shared_alone(variables: dict[str, dict], declarations: dict[Path, list[InnerOuterDeclaration]]) -> None:
    """An outer component without any inner of its name is left to rumoca, which adds one
    inner at the top of the model for all its instances. Should it ever make one copy per
    instance instead, that is refused: they are one element in Modelica."""
    for path, found in declarations.items():
        for declaration in (d for d in found if d.kind == "alone"):
            for name in declaration.names:
                instances = {".".join(parts[:k + 1]) for v in variables
                             for parts in [split_name(v)] for k in range(len(parts)) if _ident(parts[k]) == name}
                if len(instances) > 1:
                    raise UnsupportedConstructError(
                        f"unsupported Modelica construct: outer element {name} without an inner declaration in "
                        f"{len(instances)} instances ({path.name}:{declaration.line}); declare an inner {name} "
                        "in the model")


def _resolved(name: str, outers: dict[str, _Outer], variables: dict[str, dict], inner_names: set[str],
              declarations: dict[Path, list[InnerOuterDeclaration]], sources: SourceMap) -> str:
    """The inner variable an outer one stands for, following outer elements inside outer
    components (an outer component's field may itself be an outer element)."""
    seen = {name}
    while name in outers:
        outer = outers[name]
        target = _inner_for(outer, variables, outers, inner_names, declarations, sources)
        if target is None:
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: outer element {_ident(outer.parts[-1])} of "
                f"{'.'.join(outer.parts[:-1]) or 'the model'} has no inner declaration in an enclosing "
                f"instance ({outer.file.name}:{outer.declaration.line})")
        if target in seen:
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: outer element {_ident(outer.parts[-1])} refers to itself "
                f"({outer.file.name}:{outer.declaration.line})")
        seen.add(target)
        name = target
    return name


def _refuse_folded(dae: dict, outers: dict[str, _Outer], sources: SourceMap) -> None:
    """rumoca 0.9.13 folds an Integer or Boolean input into the bindings that use it, with
    the value it does not have yet (``Integer x = r.k + 1`` becomes ``1``). The rewrite
    avoids inputs for discrete outer variables, but not for the discrete fields of an outer
    record: a literal whose source text names an outer record is such a fold."""
    idents = {_ident(o.parts[-1]): o for o in outers.values() if o.rest}
    if not idents:
        return
    pattern = re.compile(r"\b(" + "|".join(re.escape(i) for i in idents) + r")\b")
    for key in ("f_x", "f_z", "f_m", "f_c", "initial_equations"):
        for literal in _literals(dae.get(key) or []):
            text = sources.text(literal.get("span")) or ""
            m = pattern.search(text)
            if m and not re.fullmatch(r"\s*[-+]?[\d.eE+-]+\s*|\s*(true|false)\s*", text):
                outer = idents[m.group(1)]
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: outer element {m.group(1)} of a type with Integer or Boolean "
                    f"components in `{text.strip()}` ({sources.locate(literal.get('span'), m.group(1))}); "
                    f"rumoca 0.9.13 folds it into a constant (declared at {outer.file.name}:{outer.declaration.line})")


def _literals(node: Any):
    stack = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            if isinstance(item.get("Literal"), dict):
                yield item["Literal"]
            stack.extend(v for v in item.values() if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend(item)


def _refuse_outer_equations(dae: dict, outers: dict[str, _Outer], renames: dict[str, str]) -> None:
    """An outer component stands for its inner one: the equations of its class are the inner
    component's. rumoca instantiates them for the outer one too; they would be counted twice."""
    components = {".".join(o.parts): o for o in outers.values() if o.rest}
    if not components:
        return
    pattern = re.compile(r"\b(" + "|".join(re.escape(c) for c in sorted(components, key=len, reverse=True))
                         + r")(?=$|[.\[\s])")
    bindings = {f"binding equation for {name}" for name in renames}
    for key in ("f_x", "f_z", "f_m", "initial_equations"):
        for eq in dae.get(key) or []:
            origin = str(eq.get("origin") or "")
            m = pattern.search(origin)
            if m and origin not in bindings:
                outer = components[m.group(1)]
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: outer component {_ident(outer.parts[-1])} of a class with "
                    f"equations ({outer.file.name}:{outer.declaration.line}); the builtin backend resolves "
                    "outer variables and records")


def _outer_of(name: str, entry: dict, declarations: dict[Path, list[InnerOuterDeclaration]],
              copies: dict[str, Path], sources: SourceMap) -> _Outer | None:
    """The outer element a flat variable belongs to: a field of an outer component (record
    or model) by the type prefix the rewrite wrote (rumoca gives every field the location of
    its component's prefixes), a variable of a predefined type by its span (it starts at
    the declaration's type)."""
    parts = split_name(name)
    for key in ("causality", "variability"):
        token = entry.get(key)
        if not isinstance(token, dict) or not token:
            continue
        location = next(iter(token.values())).get("location") or {}
        path = copies.get(str(Path(location.get("file_name", "")).resolve()))
        if path is None:
            continue
        for declaration in declarations.get(path, []):
            if declaration.kind == "outer" and location.get("start") in declaration.prefix_starts:
                for k in range(len(parts) - 1):
                    if _ident(parts[k]) in declaration.names:
                        return _Outer(declaration, path, parts[:k + 1], "." + ".".join(parts[k + 1:]))
    span = entry.get("source_span") or {}
    path = sources.file_of(span, _ident(parts[-1]))
    if path is None:
        return None
    for declaration in declarations.get(path, []):
        if declaration.kind == "outer" and declaration.type_start == span.get("start") \
                and _ident(parts[-1]) in declaration.names:
            return _Outer(declaration, path, parts, "")
    return None


def _inner_for(outer: _Outer, variables: dict[str, dict], outers: dict[str, _Outer], inner_names: set[str],
               declarations: dict[Path, list[InnerOuterDeclaration]], sources: SourceMap) -> str | None:
    """The variable of the inner element an outer one stands for: the nearest enclosing
    instance's element of that name declared inner (or the inner half of an `inner outer`)."""
    element = outer.parts[-1]
    ident, subscripts = _ident(element), element[len(_ident(element)):]
    for k in range(len(outer.parts) - 2, -1, -1):
        prefix = outer.parts[:k]
        inner_half = ".".join(prefix + [ident + INNER_SUFFIX + subscripts]) + outer.rest
        if inner_half in variables:
            return inner_half
        name = ".".join(prefix + [element]) + outer.rest
        if name not in variables:
            continue
        if outer.rest:  # a field of a component: the component is known by its name only
            found = outers.get(name)
            if ident in inner_names and (found is None or found.rest != outer.rest or
                                         found.parts != prefix + [element]):
                return name
        elif name not in outers and _declared_inner(name, variables[name], declarations, sources):
            return name
    return None


def _declared_inner(name: str, entry: dict, declarations: dict[Path, list[InnerOuterDeclaration]],
                    sources: SourceMap) -> bool:
    ident = _ident(split_name(name)[-1])
    span = entry.get("source_span") or {}
    path = sources.file_of(span, ident)
    return path is not None and any(d.kind == "inner" and d.type_start == span.get("start") and ident in d.names
               for d in declarations.get(path, []))


def _rename(node: Any, renames: dict[str, str]) -> None:
    """Rename variable references (``name`` fields, equation targets) in place; a name with
    subscripts (``a.T[2]``) follows its variable."""
    pattern = re.compile("|".join(re.escape(n) for n in sorted(renames, key=len, reverse=True)))
    stack = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            for key, value in item.items():
                if key in ("name", "lhs") and isinstance(value, str):
                    pre = PRE_PREFIX if value.startswith(PRE_PREFIX) else ""
                    m = pattern.match(value, len(pre))
                    if m and (m.end() == len(value) or value[m.end()] in "[."):
                        item[key] = pre + renames[m.group(0)] + value[m.end():]
                elif isinstance(value, (dict, list)):
                    stack.append(value)
        elif isinstance(item, list):
            stack.extend(v for v in item if isinstance(v, (dict, list)))
