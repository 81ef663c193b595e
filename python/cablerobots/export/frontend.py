"""Modelica front end: rumoca 0.9.13 parses and flattens a model into its DAE dictionary.

rumoca is used for flattening only (connect equations, arrays, modifiers, inheritance);
everything after the flat DAE is ours (see :mod:`cablerobots.export.translate`).
rumoca reads the libraries rewritten around its limits, from the cache of
:mod:`.libraries` (each library in a folder of its own: rumoca reads every sibling file).
Spans in rumoca's output are byte offsets into a source identified by a hash;
:class:`.source_map.SourceMap` turns them back into ``file:line`` of the user's files.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import CableRobotsError, ExportError, InputError
from . import frontend_checks, inner_outer, streams
from .libraries import PreparedLibraries, as_library_list, libraries_for, library_entry, prepare
from .source_map import SourceMap

RUMOCA_VERSION = "0.9.13"


@dataclass
class Experiment:
    """The ``experiment`` annotation of a model (FMI DefaultExperiment)."""

    start_time: float | None = None
    stop_time: float | None = None
    tolerance: float | None = None
    interval: float | None = None


@dataclass
class FrontEndResult:
    """What the front end hands to the translator."""

    model: str
    dae: dict[str, Any]
    flat: dict[str, Any]
    sources: SourceMap
    experiment: Experiment
    description: str
    source_files: list[Path]
    class_text: str = ""  # source of the model's own class (for bindings rumoca folded)


def library_sources(library: Path | str | Sequence[Path | str], model: str | None = None) -> list[Path]:
    """Every Modelica source file an export of ``model`` reads (for staleness checks): of the
    libraries given and of those found on the library path that they use."""
    if model is None:
        return [p for entry in as_library_list(library) for p in library_entry(entry).files]
    return [p for entry in libraries_for(library, model) for p in entry.files]


@dataclass(frozen=True)
class EnumerationLiteral:
    """An enumeration literal as an export modifier value: ``EnumerationLiteral(
    "CableRobots.Types.StiffnessRule", "series")`` is ``CableRobots.Types.StiffnessRule.series`` in
    the Modelica text and ``series`` in the FMU's name. A Python enumeration that stands for a
    Modelica one gives its literal as ``.modelica`` (``cablerobots.stiffness.StiffnessRule``)."""

    type_name: str
    literal: str

    def __post_init__(self) -> None:
        if not re.fullmatch(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*", self.type_name) or \
                not re.fullmatch(r"[A-Za-z_]\w*", self.literal):
            raise InputError(f"enumeration literal {self.type_name}.{self.literal} is not a Modelica name")

    def __str__(self) -> str:
        return f"{self.type_name}.{self.literal}"


def as_modifier_value(value: Any) -> Any:
    """``value``, or the EnumerationLiteral a Python enumeration stands for (its ``.modelica``)."""
    literal = getattr(value, "modelica", None)
    return literal if isinstance(literal, EnumerationLiteral) else value


def modelica_value(value: Any) -> str:
    """A Python number, bool, enumeration literal or (nested) sequence as a Modelica literal."""
    value = as_modifier_value(value)
    if isinstance(value, EnumerationLiteral):
        return str(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if value != value or value in (float("inf"), float("-inf")):
            raise InputError(f"modifier value {value} is not finite")
        return repr(value) if isinstance(value, int) else repr(float(value))
    if isinstance(value, (list, tuple)):
        return "{" + ", ".join(modelica_value(v) for v in value) + "}"
    if hasattr(value, "tolist"):
        return modelica_value(value.tolist())
    raise InputError(f"modifier value {value!r} is not a number, Boolean, enumeration literal or array")


WRAPPER = "CableRobotsExport__"


def _modification(modifiers: dict[str, Any]) -> str:
    """Modifier text with dotted names nested: {"cable.nElm": 3} -> "cable(nElm = 3)".
    (rumoca 0.9.13 silently drops a dotted name in an extends modification.)"""
    tree: dict[str, Any] = {}
    for name, value in modifiers.items():
        node = tree
        *path, last = name.split(".")
        for part in path:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise InputError(f"modifier {name!r} conflicts with a value given for {part!r}")
            node = child
        if isinstance(node.get(last), dict):
            raise InputError(f"modifier {name!r} conflicts with modifiers of its components")
        node[last] = value

    def text(node: dict[str, Any]) -> str:
        return ", ".join(f"{k}({text(v)})" if isinstance(v, dict) else f"{k} = {modelica_value(v)}"
                         for k, v in node.items())

    return text(tree)


def wrapper_source(model: str, modifiers: dict[str, Any], within: str | None) -> tuple[str, str]:
    """A class extending ``model`` with ``modifiers``: (its full name, its source)."""
    for name in modifiers:
        if not re.fullmatch(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*", name):
            raise InputError(f"modifier name {name!r} is not a Modelica component name")
    args = _modification(modifiers)
    short = WRAPPER + model.split(".")[-1]
    head = f"within {within};\n" if within else ""
    text = f"{head}model {short}\n  extends {model}({args});\nend {short};\n"
    return (f"{within}.{short}" if within else short), text


def flatten(library: Path | str | Sequence[Path | str], model: str,
            modifiers: dict[str, Any] | None = None) -> FrontEndResult:
    """Flatten ``model`` with rumoca. ``library`` is a ``.mo`` file or a package directory, or
    several; the libraries they use are also looked up on the library path (:mod:`.libraries`).

    ``modifiers`` (e.g. ``{"nElm": 7}``) are applied through a generated class that extends
    the model, so structural parameters can be chosen at export.
    """
    import rumoca

    if not re.fullmatch(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*", model):
        raise InputError(f"model name {model!r} is not a Modelica class name")
    if rumoca.version().split("+")[0] != RUMOCA_VERSION:
        raise ExportError(
            f"rumoca {rumoca.version()} is installed, the builtin backend needs exactly "
            f"{RUMOCA_VERSION} (its DAE format is internal)"
        )
    chosen = libraries_for(library, model)
    main = chosen[0]
    prepared = prepare(chosen)
    texts = prepared.texts
    load = prepared.tops[main.name]
    session = rumoca.Session(roots=[str(root) for root in prepared.roots])
    if modifiers:
        # The wrapper sits in the library's package (a single file's beside it).
        target, text = wrapper_source(model, modifiers, main.name if main.path.is_dir() else None)
    try:
        with _without_modelica_path():  # the libraries are given as roots, rewritten
            if modifiers:
                compiled = session.loads(text, model=target, filename=f"{target.split('.')[-1]}.mo")
            else:
                compiled = session.load(str(load), model=model)
            dae = compiled.to_dict("dae")
            flat = compiled.to_dict("flat")
    except rumoca.RumocaError as err:
        raise _front_end_error(err, model, prepared, texts) from None
    except BaseException as err:  # rumoca panics surface as pyo3 PanicException
        if isinstance(err, (KeyboardInterrupt, SystemExit)):
            raise
        raise ExportError(f"{model}: Modelica front end (rumoca) crashed: {_first_line(err)}") from None
    _check_enumeration_modifiers(modifiers or {}, flat, model)
    sources = SourceMap(files=texts)
    _index_sources(flat, sources)
    inner_outer.resolve(dae, flat, sources, prepared.declarations, prepared.copies)
    frontend_checks.refuse_dropped_record_bindings(flat, texts)
    streams.resolve_actual_stream(dae, flat, sources)
    main_text = _class_text(texts, model)
    return FrontEndResult(
        model=model,
        dae=dae,
        flat=flat,
        sources=sources,
        experiment=_experiment(main_text),
        description=flat.get("model_description") or _class_comment(main_text, model) or "",
        source_files=list(texts),
        class_text=main_text,
    )


@contextmanager
def _without_modelica_path() -> Iterator[None]:
    """rumoca reads $MODELICAPATH itself: hidden while it loads, so it reads the rewritten
    copies it is given and not the originals beside them (a duplicate class)."""
    saved = os.environ.pop("MODELICAPATH", None)
    try:
        yield
    finally:
        if saved is not None:
            os.environ["MODELICAPATH"] = saved


def _check_enumeration_modifiers(modifiers: dict[str, Any], flat: dict[str, Any], model: str) -> None:
    """Refuse a number for an enumeration parameter (``stiffnessRule = 2``): rumoca 0.9.13 takes
    it as the literal of that ordinal, so 3 would compare unequal to every literal and silently
    pick the models' else-branches."""
    types = flat.get("variable_type_names") or {}
    literals: dict[str, list[tuple[int, str]]] = {}  # short type name -> (ordinal, full literal)
    for key, ordinal in (flat.get("enum_literal_ordinals") or {}).items():
        if "'" not in key:
            literals.setdefault(key.rsplit(".", 1)[0].split(".")[-1], []).append((ordinal, key))
    for name, value in modifiers.items():
        declared = types.get(name)
        if isinstance(as_modifier_value(value), EnumerationLiteral) or not isinstance(declared, str):
            continue
        choices = literals.get(declared.split(".")[-1])
        if choices:
            longest: dict[int, str] = {}
            for ordinal, key in choices:  # the fully qualified spelling of each literal
                if len(key) > len(longest.get(ordinal, "")):
                    longest[ordinal] = key
            raise InputError(f"modifier {name} = {modelica_value(value)}: {name} of {model} is an enumeration "
                             f"({declared}): give a literal, {' or '.join(longest[k] for k in sorted(longest))} "
                             "(an EnumerationLiteral)")


def _front_end_error(err: BaseException, model: str, prepared: PreparedLibraries,
                     texts: dict[Path, str]) -> CableRobotsError:
    """One line for a failed flattening: a syntax error with its ``file:line`` (rumoca's
    compile error has none; its validator does), an unknown class, or rumoca's reason."""
    import rumoca

    main = prepared.libraries[0]
    for copy in sorted(prepared.tops[main.name].parent.rglob("*.mo")) if main.path.is_dir() \
            else [prepared.tops[main.name]]:
        for diagnostic in rumoca.validate(str(copy)):
            if getattr(diagnostic, "level", "error") != "error":
                continue
            text = str(getattr(diagnostic, "message", ""))
            at = re.search(r"\[(?:[^\]]*/)?([^/\]]+?):(\d+):\d+\]", text)
            cause = re.search(r"×\s*(.+)", text)
            where = f"{at.group(1)}:{at.group(2)}" if at else f"{copy.name}:{diagnostic.line}"
            return ExportError(f"Modelica syntax error: {cause.group(1).strip() if cause else _first_line(err)} "
                               f"({where})")
    short = model.split(".")[-1]
    declared = re.compile(rf"\b(?:model|block|class|package|connector|record|function)\s+{re.escape(short)}\b")
    if not any(declared.search(t) for t in texts.values()):
        return InputError(f"model {model} not found in {', '.join(str(lib.path) for lib in prepared.libraries)}")
    reason = _first_line(err)
    return ExportError(f"{model}: Modelica front end (rumoca): {reason} ({_locate_reason(reason, texts, model)})")


_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/|\"(?:[^\"\\]|\\.)*\"", re.S)


def _locate_reason(reason: str, texts: dict[Path, str], model: str) -> str:
    """``File.mo:LINE`` for a rumoca error, which names no line: the first line of the sources
    that has the name the message quotes (a component, a class, a reference), else the line
    declaring the model."""
    at = re.search(r"\[(?:[^\]]*/)?([^/\]]+?\.mo):(\d+):\d+", reason)
    if at:
        return f"{at.group(1)}:{at.group(2)}"
    names = re.findall(r"['`]([A-Za-z_][\w.]*)['`]", reason)
    names += re.findall(r"(?:reference|call|import|type reference|class|function): ([A-Za-z_][\w.]*)", reason)
    short = model.split(".")[-1]
    declared = re.compile(rf"\b(?:model|block|class|package)\s+{re.escape(short)}\b")
    code = {p: _COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), t) for p, t in texts.items()}
    # where to look first: the model's own class, then every file from its start
    starts = [(p, m.start()) for p in code if (m := declared.search(code[p]))]
    order = starts + [(p, 0) for p in code]
    for name in names:
        last = name.split(".")[-1]
        if last == short or last.startswith("__"):
            continue
        pattern = re.compile(rf"(?<![\w.]){re.escape(last)}\b")
        for path, start in order:
            m = pattern.search(code[path], start)
            if m:
                return f"{path.name}:{code[path].count(chr(10), 0, m.start()) + 1}"
    for path, start in starts:
        return f"{path.name}:{code[path].count(chr(10), 0, start) + 1}"
    return "?"


def _first_line(err: BaseException) -> str:
    text = str(err).strip() or type(err).__name__
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return lines[0] if lines else text


def _index_sources(flat: dict, sources: SourceMap) -> None:
    """Learn which file each rumoca source hash stands for.

    rumoca names sources by a hash only. Every variable reference in the flat equations has a
    span and a name, so the file a hash stands for is the one whose text at those spans shows
    the names: a vote over up to 40 references per hash."""
    samples: dict[int, list[tuple[int, int, str]]] = {}
    stack: list[Any] = [flat.get("equations", []), flat.get("initial_equations", []),
                        flat.get("assert_equations", [])]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            ref = node.get("VarRef")
            if isinstance(ref, dict):
                span = ref.get("span")
                name = ref.get("name", {})
                name = name.get("name") if isinstance(name, dict) else name
                if isinstance(span, dict) and isinstance(name, str) and "source" in span:
                    ident = name.split(".")[-1].split("[")[0]
                    bucket = samples.setdefault(span["source"], [])
                    if len(bucket) < 40 and ident:
                        bucket.append((span["start"], span["end"], ident))
            stack.extend(v for v in node.values() if isinstance(v, (dict, list)))
        elif isinstance(node, list):
            stack.extend(v for v in node if isinstance(v, (dict, list)))
    for source, refs in samples.items():
        scores = {path: sum(1 for a, b, ident in refs if ident in text[a:b])
                  for path, text in sources.files.items()}
        best = max(scores, key=lambda path: scores[path], default=None)
        if best is not None and scores[best] > 0:
            sources.by_hash[source] = best


def _class_text(texts: dict[Path, str], model: str) -> str:
    """The source text of the class ``model`` (its last name component), or ''."""
    short = model.split(".")[-1]
    pattern = re.compile(
        rf"\b(?:model|block|class)\s+{re.escape(short)}\b(.*?)\bend\s+{re.escape(short)}\s*;", re.S
    )
    for text in texts.values():
        m = pattern.search(text)
        if m:
            return m.group(0)
    return ""


def _class_comment(text: str, model: str) -> str | None:
    short = re.escape(model.split(".")[-1])
    m = re.match(rf"\s*(?:model|block|class)\s+{short}\s*\"((?:[^\"\\]|\\.)*)\"", text)
    return m.group(1) if m else None


_NUMBER = r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)"


def _experiment(text: str) -> Experiment:
    m = re.search(r"experiment\s*\((.*?)\)", text, re.S)
    if not m:
        return Experiment()
    args = m.group(1)

    def get(name: str) -> float | None:
        found = re.search(rf"\b{name}\s*=\s*{_NUMBER}", args)
        return float(found.group(1)) if found else None

    return Experiment(get("StartTime"), get("StopTime"), get("Tolerance"), get("Interval"))
