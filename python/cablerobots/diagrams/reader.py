"""Reads the structure and the annotations of a Modelica library: classes, components,
``extends``, ``connect`` equations and every annotation as a tree of values.

A reader of the subset the diagrams need, not a Modelica compiler: it keeps what OMEdit
draws (classes, their components with modifiers and placements, base classes, connections
with their lines) and skips over equations, algorithms and expressions it has no use for.
Annotation values become Python values: numbers, strings, booleans, lists for ``{...}``,
:class:`Name` for enumeration literals such as ``FillPattern.Solid`` and :class:`Record`
for ``Line(points = ...)``-style calls.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError

CLASS_KINDS = {"model", "block", "connector", "package", "function", "record", "type", "class", "operator"}
CLASS_PREFIXES = {"encapsulated", "partial", "final", "expandable", "pure", "impure", "replaceable", "redeclare",
                  "inner", "outer"}
COMPONENT_PREFIXES = {"parameter", "constant", "discrete", "input", "output", "flow", "stream", "final", "inner",
                      "outer", "replaceable", "redeclare", "each"}

_TOKEN = re.compile(r"""
    (?P<skip>\s+|//[^\n]*|/\*.*?\*/)
  | (?P<string>"(?:[^"\\]|\\.)*")
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_]*|'(?:[^'\\]|\\.)*')
  | (?P<op>\.[-+*/^]|==|<>|<=|>=|:=|[-+*/^=<>(){}\[\],;:.])
""", re.S | re.X)


@dataclass(frozen=True)
class Token:
    kind: str
    text: str
    start: int
    end: int


@dataclass(frozen=True)
class Name:
    """A name used as a value, e.g. the enumeration literal ``FillPattern.Solid``."""

    text: str

    @property
    def last(self) -> str:
        return self.text.split(".")[-1]


@dataclass
class Record:
    """A call-like annotation value, e.g. ``Line(points = {{0, 0}, {1, 1}}, color = {0, 0, 127})``."""

    name: str
    args: dict[str, Any] = field(default_factory=dict)
    positional: list[Any] = field(default_factory=list)

    def get(self, key: str, default: Any = None) -> Any:
        return self.args.get(key, default)


@dataclass
class Expression:
    """An expression the reader keeps as source text (a modifier value, a binding)."""

    text: str


@dataclass
class Component:
    type_name: str
    name: str
    modifiers: dict[str, str]
    description: str
    annotation: dict[str, Any]
    prefixes: frozenset[str]
    protected: bool
    dims: str = ""
    binding: str | None = None
    line: int = 0

    @property
    def placement(self) -> Record | None:
        value = self.annotation.get("Placement")
        return value if isinstance(value, Record) else None


@dataclass
class Extends:
    name: str
    modifiers: dict[str, str]
    annotation: dict[str, Any]


@dataclass
class Connect:
    a: str
    b: str
    annotation: dict[str, Any]
    in_loop: bool
    line: int = 0

    @property
    def line_annotation(self) -> Record | None:
        value = self.annotation.get("Line")
        return value if isinstance(value, Record) else None


@dataclass
class ModelicaClass:
    name: str
    kind: str
    description: str = ""
    partial: bool = False
    components: list[Component] = field(default_factory=list)
    extends: list[Extends] = field(default_factory=list)
    connects: list[Connect] = field(default_factory=list)
    annotation: dict[str, Any] = field(default_factory=dict)
    imports: dict[str, str] = field(default_factory=dict)
    classes: dict[str, ModelicaClass] = field(default_factory=dict)
    short_base: str | None = None
    short_prefixes: frozenset[str] = frozenset()
    short_modifiers: dict[str, str] = field(default_factory=dict)
    file: Path | None = None
    line: int = 0
    scope: str = ""  # full name of the enclosing class ('' at top level)

    @property
    def short_name(self) -> str:
        return self.name.split(".")[-1]

    def component(self, name: str) -> Component | None:
        return next((c for c in self.components if c.name == name), None)


class _Parser:
    def __init__(self, text: str, path: Path | None):
        self.text = text
        self.path = path
        self.tokens = _tokenize(text, path)
        self.i = 0

    # -- token helpers -------------------------------------------------------------------
    def peek(self, k: int = 0) -> Token | None:
        j = self.i + k
        return self.tokens[j] if j < len(self.tokens) else None

    def peek_text(self, k: int = 0) -> str | None:
        tok = self.peek(k)
        return None if tok is None else tok.text

    def peek_kind(self, k: int = 0) -> str | None:
        tok = self.peek(k)
        return None if tok is None else tok.kind

    def at(self, text: str, k: int = 0) -> bool:
        tok = self.peek(k)
        return tok is not None and tok.text == text and tok.kind in ("op", "ident")

    def next(self) -> Token:
        tok = self.peek()
        if tok is None:
            raise self.error("unexpected end of file")
        self.i += 1
        return tok

    def expect(self, text: str) -> Token:
        tok = self.next()
        if tok.text != text:
            raise self.error(f"expected {text!r}, found {tok.text!r}", tok)
        return tok

    def error(self, message: str, tok: Token | None = None) -> InputError:
        tok = tok or self.peek() or (self.tokens[-1] if self.tokens else None)
        line = self.text.count("\n", 0, tok.start) + 1 if tok else 1
        return InputError(f"{self.path or '<text>'}:{line}: {message}")

    def line_of(self, tok: Token) -> int:
        return self.text.count("\n", 0, tok.start) + 1

    def skip_balanced(self) -> tuple[int, int]:
        """Skip one bracketed group starting at the current token; its source span."""
        open_tok = self.next()
        closing = {"(": ")", "{": "}", "[": "]"}[open_tok.text]
        depth, stack = 1, [closing]
        while depth:
            tok = self.next()
            if tok.kind == "op" and tok.text in "({[":
                stack.append({"(": ")", "{": "}", "[": "]"}[tok.text])
                depth += 1
            elif tok.kind == "op" and tok.text in ")}]":
                if tok.text != stack.pop():
                    raise self.error(f"unbalanced {tok.text!r}", tok)
                depth -= 1
        return open_tok.start, tok.end

    def name(self) -> str:
        parts = []
        if self.at("."):
            self.next()
        parts.append(self.next().text)
        while self.at(".") and self.peek_kind(1) == "ident":
            self.next()
            parts.append(self.next().text)
        return ".".join(parts)

    def strings(self) -> str:
        """A description string, possibly written as "a" + "b"."""
        out = []
        while self.peek_kind() == "string":
            out.append(_unquote(self.next().text))
            if self.at("+") and self.peek_kind(1) == "string":
                self.next()
        return "".join(out)

    # -- files and classes ---------------------------------------------------------------
    def stored_definition(self) -> tuple[str, list[ModelicaClass]]:
        within = ""
        if self.at("within"):
            self.next()
            if not self.at(";"):
                within = self.name()
            self.expect(";")
        classes = []
        while self.peek() is not None:
            if self.at("final"):
                self.next()
            classes.append(self.class_definition(within))
            self.expect(";")
        return within, classes

    def class_definition(self, scope: str) -> ModelicaClass:
        prefixes = set()
        while self.peek_text() in CLASS_PREFIXES:
            prefixes.add(self.next().text)
        kind_tok = self.next()
        kind = kind_tok.text
        if kind == "operator" and self.peek_text() in ("record", "function"):
            kind = self.next().text
        if kind not in CLASS_KINDS:
            raise self.error(f"expected a class definition, found {kind!r}", kind_tok)
        name_tok = self.next()
        full = f"{scope}.{name_tok.text}" if scope else name_tok.text
        cls = ModelicaClass(full, kind, partial="partial" in prefixes, file=self.path,
                            line=self.line_of(kind_tok), scope=scope)
        if self.at("="):
            self.next()
            short_prefixes = set()
            while self.peek_text() in ("input", "output", "flow", "stream",
                                                                     "parameter", "constant", "discrete"):
                short_prefixes.add(self.next().text)
            if self.at("enumeration"):
                self.next()
                self.skip_balanced()
                cls.short_base = "enumeration"
            else:
                cls.short_base = self.name()
            cls.short_prefixes = frozenset(short_prefixes)
            if self.at("["):
                self.skip_balanced()
            if self.at("("):
                cls.short_modifiers = self.modification()
            cls.description = self.strings()
            if self.at("annotation"):
                cls.annotation = self.annotation()
            return cls
        if self.at("extends"):  # class extends Name ( ... ) -- not used here; read as plain
            raise self.error("'class extends' is not supported by the diagram reader")
        cls.description = self.strings()
        self.composition(cls)
        return cls

    def composition(self, cls: ModelicaClass) -> None:
        protected = False
        section = "elements"
        loop_depth = 0
        statement_start = True
        while True:
            tok = self.peek()
            if tok is None:
                raise self.error(f"missing 'end {cls.short_name};'")
            text = tok.text
            if tok.kind == "ident" and text == "end":
                after = self.peek(1)
                if after is not None and after.text == cls.short_name:
                    self.next()
                    self.next()
                    return
                if section != "elements" and after is not None and after.text in ("for", "if", "when", "while"):
                    if after.text == "for":
                        loop_depth -= 1
                    self.next()
                    self.next()
                    continue
            if tok.kind == "ident" and text in ("public", "protected"):
                self.next()
                protected = text == "protected"
                section = "elements"
                statement_start = True
                continue
            if tok.kind == "ident" and (text in ("equation", "algorithm") or (
                    text == "initial" and self.peek_text(1) in ("equation",
                                                                                            "algorithm"))):
                if text == "initial":
                    self.next()
                self.next()
                section = "equations"
                statement_start = True
                continue
            if tok.kind == "ident" and text == "annotation" and statement_start:
                cls.annotation = self.annotation()
                self.expect(";")
                continue
            if section == "elements":
                self.element(cls, protected)
                statement_start = True
                continue
            # equations/algorithms: only connect equations and for-loop nesting matter here
            if tok.kind == "ident" and text == "connect" and self.at("(", 1):
                cls.connects.append(self.connect(loop_depth > 0))
                statement_start = True
                continue
            if tok.kind == "ident" and text == "for":
                loop_depth += 1
            if tok.kind == "ident" and text == "loop":
                statement_start = True
                self.next()
                continue
            self.next()
            statement_start = tok.text in (";", "then", "else")

    def element(self, cls: ModelicaClass, protected: bool) -> None:
        if self.at("import"):
            self.next()
            if self.peek_text(1) == "=":
                alias = self.next().text
                self.next()
                cls.imports[alias] = self.name()
            else:
                target = self.name()
                if self.at("."):  # import A.B.*
                    self.next()
                    self.next()
                    cls.imports["*" + target] = target
                else:
                    cls.imports[target.split(".")[-1]] = target
            self._skip_to_semicolon()
            return
        if self.at("extends"):
            self.next()
            base = self.name()
            mods = self.modification() if self.at("(") else {}
            annotation = self.annotation() if self.at("annotation") else {}
            self._skip_to_semicolon()
            cls.extends.append(Extends(base, mods, annotation))
            return
        j = 0
        while self.peek_text(j) in CLASS_PREFIXES:
            j += 1
        kind = self.peek(j)
        if kind is not None and kind.kind == "ident" and kind.text in CLASS_KINDS:
            nested = self.class_definition(cls.name)
            cls.classes[nested.short_name] = nested
            self.expect(";")
            return
        prefixes = set()
        while self.peek_text() in COMPONENT_PREFIXES:
            prefixes.add(self.next().text)
        first = self.peek()
        if first is None:
            raise self.error("unexpected end of file")
        type_name = self.name()
        type_dims = ""
        if self.at("["):
            start, end = self.skip_balanced()
            type_dims = self.text[start:end]
        while True:
            name_tok = self.next()
            dims = type_dims
            if self.at("["):
                start, end = self.skip_balanced()
                dims = self.text[start:end]
            mods = self.modification() if self.at("(") else {}
            binding = None
            if self.at("=") or self.at(":="):
                self.next()
                binding = self.expression_text({",", ";", "annotation"}, stop_at_string=True)
            if self.at("if"):
                self.next()
                self.expression_text({",", ";", "annotation"}, stop_at_string=True)
            description = self.strings()
            annotation = self.annotation() if self.at("annotation") else {}
            cls.components.append(Component(type_name, name_tok.text, mods, description, annotation,
                                            frozenset(prefixes), protected, dims, binding,
                                            self.line_of(first)))
            if self.at(","):
                self.next()
                continue
            break
        self.expect(";")

    def _skip_to_semicolon(self) -> None:
        while not self.at(";"):
            if self.peek_kind() == "op" and self.peek_text() in ("(", "{", "["):
                self.skip_balanced()
            else:
                self.next()
        self.next()

    def expression_text(self, stops: set[str], stop_at_string: bool = False) -> str:
        """Source text of an expression up to a top-level stop token."""
        start_tok = self.peek()
        end = start_tok.start if start_tok else len(self.text)
        while True:
            tok = self.peek()
            if tok is None or (tok.text in stops and tok.kind in ("op", "ident")) or (
                    stop_at_string and tok.kind == "string" and self._string_is_comment()):
                break
            if tok.kind == "op" and tok.text in ")}]":
                break
            if tok.kind == "op" and tok.text in "({[":
                _, end = self.skip_balanced()
            else:
                end = self.next().end
        return self.text[start_tok.start:end].strip() if start_tok else ""

    def _string_is_comment(self) -> bool:
        """A string right after a complete expression is a description, not a value."""
        prev = self.tokens[self.i - 1] if self.i else None
        return prev is not None and prev.text not in ("=", "+", "(", ",", "{", "[", ":=", "then", "else")

    def modification(self) -> dict[str, str]:
        """``(a = 1, each b = x, c(d = 2))`` -> {'a': '1', 'b': 'x', 'c': '(d = 2)'} as source text."""
        mods: dict[str, str] = {}
        self.expect("(")
        while not self.at(")"):
            while self.peek_text() in ("each", "final", "redeclare", "replaceable"):
                self.next()
            key = self.name()
            if self.at("("):
                start, end = self.skip_balanced()
                mods[key] = self.text[start:end]
                if self.at("="):
                    self.next()
                    mods[key] = self.expression_text({",", ")"}, stop_at_string=True)
            elif self.at("="):
                self.next()
                mods[key] = self.expression_text({",", ")"}, stop_at_string=True)
            self.strings()
            if self.at(","):
                self.next()
        self.expect(")")
        return mods

    def connect(self, in_loop: bool) -> Connect:
        first = self.next()
        self.expect("(")
        a = self.expression_text({","})
        self.expect(",")
        b = self.expression_text({")"})
        self.expect(")")
        self.strings()
        annotation = self.annotation() if self.at("annotation") else {}
        self.expect(";")
        return Connect(_compact(a), _compact(b), annotation, in_loop, self.line_of(first))

    # -- annotation values ---------------------------------------------------------------
    def annotation(self) -> dict[str, Any]:
        self.expect("annotation")
        self.expect("(")
        return self.arguments(")").args

    def arguments(self, closing: str) -> Record:
        record = Record("")
        while not self.at(closing):
            while self.peek_text() in ("each", "final"):
                self.next()
            tok = self.peek()
            if tok is not None and tok.kind == "ident" and self.at("=", 1) and not self.at("==", 1):
                key = self.next().text
                self.next()
                record.args[key] = self.value()
            elif tok is not None and tok.kind == "ident" and self.at("(", 1) and tok.text not in _FUNCTIONS:
                value = self.value()
                record.args[value.name] = value
            else:
                record.positional.append(self.value())
            self.strings()  # choice = 1 "description"
            if self.at(","):
                self.next()
        self.expect(closing)
        return record

    def value(self) -> Any:
        return self._sum()

    def _sum(self) -> Any:
        left = self._product()
        while self.at("+") or self.at("-"):
            op = self.next().text
            right = self._product()
            left = _arith(op, left, right)
        return left

    def _product(self) -> Any:
        left = self._unary()
        while self.at("*") or self.at("/"):
            op = self.next().text
            right = self._unary()
            left = _arith(op, left, right)
        return left

    def _unary(self) -> Any:
        if self.at("-"):
            self.next()
            return _arith("-", 0, self._unary())
        if self.at("+"):
            self.next()
            return self._unary()
        return self._primary()

    def _primary(self) -> Any:
        tok = self.peek()
        if tok is None:
            raise self.error("unexpected end of annotation")
        if tok.kind == "number":
            self.next()
            number = float(tok.text)
            return int(number) if re.fullmatch(r"\d+", tok.text) else number
        if tok.kind == "string":
            return self.strings()
        if tok.text == "{" and tok.kind == "op":
            self.next()
            items = []
            while not self.at("}"):
                items.append(self.value())
                if self.at(","):
                    self.next()
            self.expect("}")
            return items
        if tok.text == "[" and tok.kind == "op":  # [a, b; c, d] -> rows
            self.next()
            rows, row = [], []
            while not self.at("]"):
                row.append(self.value())
                if self.at(","):
                    self.next()
                elif self.at(";"):
                    self.next()
                    rows.append(row)
                    row = []
            self.expect("]")
            rows.append(row)
            return rows
        if tok.text == "(" and tok.kind == "op":
            self.next()
            inner = self.value()
            self.expect(")")
            return inner
        if tok.kind == "ident":
            if tok.text in ("true", "false"):
                self.next()
                return tok.text == "true"
            if tok.text == "if":  # keep conditional values as text
                return Expression(self.expression_text({",", ")", "}"}))
            name = self.name()
            if self.at("("):
                if name in _FUNCTIONS:  # DynamicSelect(static, dynamic): the static value
                    self.next()
                    args = self.arguments(")")
                    return args.positional[0] if args.positional else None
                self.next()
                record = self.arguments(")")
                record.name = name
                return record
            if self.at("["):
                self.skip_balanced()
            return Name(name)
        raise self.error(f"unexpected {tok.text!r} in an annotation", tok)


_FUNCTIONS = {"DynamicSelect"}


def _arith(op: str, left: Any, right: Any) -> Any:
    if isinstance(left, (int, float)) and isinstance(right, (int, float)) and not isinstance(left, bool):
        if op == "+":
            return left + right
        if op == "-":
            return left - right
        if op == "*":
            return left * right
        return left / right
    if isinstance(left, str) and isinstance(right, str) and op == "+":
        return left + right
    return Expression(f"{_text(left)} {op} {_text(right)}")


def _text(value: Any) -> str:
    if isinstance(value, (Name, Expression)):
        return value.text
    return str(value)


def _compact(text: str) -> str:
    return re.sub(r"\s+", "", text)


def _unquote(text: str) -> str:
    body = text[1:-1]
    return re.sub(r"\\(.)", lambda m: {"n": "\n", "t": "\t"}.get(m.group(1), m.group(1)), body)


def _tokenize(text: str, path: Path | None) -> list[Token]:
    tokens = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            line = text.count("\n", 0, pos) + 1
            raise InputError(f"{path or '<text>'}:{line}: cannot read {text[pos:pos + 20]!r}")
        kind = m.lastgroup
        assert kind is not None  # every alternative of _TOKEN is a named group
        if kind != "skip":
            tokens.append(Token(kind, m.group(), m.start(), m.end()))
        pos = m.end()
    return tokens


def parse_text(text: str, path: Path | None = None) -> tuple[str, list[ModelicaClass]]:
    """The ``within`` prefix and the classes of one Modelica source text."""
    return _Parser(text, path).stored_definition()


class Library:
    """The classes of one or more Modelica libraries, looked up by full name."""

    def __init__(self) -> None:
        self.classes: dict[str, ModelicaClass] = {}

    def add_text(self, text: str, path: Path | None = None) -> list[ModelicaClass]:
        within, classes = parse_text(text, path)
        for cls in classes:
            self._register(cls)
        return classes

    def _register(self, cls: ModelicaClass) -> None:
        existing = self.classes.get(cls.name)
        if existing is not None and existing.kind == "package" and cls.kind == "package":
            existing.classes.update(cls.classes)
        self.classes[cls.name] = cls
        for nested in cls.classes.values():
            self._register(nested)
        if cls.scope and cls.scope in self.classes:
            self.classes[cls.scope].classes[cls.short_name] = cls

    def add_folder(self, folder: Path) -> None:
        """A package folder (with package.mo), its files and sub-packages, in package.order."""
        folder = Path(folder)
        top = folder / "package.mo"
        if not top.is_file():
            raise InputError(f"{folder} has no package.mo")
        self.add_text(top.read_text(encoding="utf-8"), top)
        for entry in sorted(folder.iterdir()):
            if entry.is_dir() and (entry / "package.mo").is_file():
                self.add_folder(entry)
            elif entry.suffix == ".mo" and entry.name != "package.mo":
                self.add_text(entry.read_text(encoding="utf-8"), entry)

    def get(self, name: str) -> ModelicaClass:
        try:
            return self.classes[name]
        except KeyError:
            raise InputError(f"no class {name} in the library") from None

    def lookup(self, name: str, scope: ModelicaClass) -> ModelicaClass | None:
        """Resolve ``name`` as written inside ``scope`` (nested classes, imports, enclosing scopes)."""
        head, _, rest = name.lstrip(".").partition(".")
        current: ModelicaClass | None = scope
        while current is not None:
            found = self._in_scope(head, current)
            if found is not None:
                return self._descend(found, rest)
            current = self.classes.get(current.scope) if current.scope else None
        found = self.classes.get(head)
        return self._descend(found, rest) if found is not None else None

    def _in_scope(self, head: str, scope: ModelicaClass) -> ModelicaClass | None:
        if head in scope.classes:
            return scope.classes[head]
        if head == scope.short_name and not scope.scope:
            return scope
        if head in scope.imports:
            return self.classes.get(scope.imports[head])
        for key, target in scope.imports.items():
            if key.startswith("*") and f"{target}.{head}" in self.classes:
                return self.classes[f"{target}.{head}"]
        return None

    def _descend(self, cls: ModelicaClass | None, rest: str) -> ModelicaClass | None:
        for part in filter(None, rest.split(".")):
            if cls is None:
                return None
            cls = cls.classes.get(part) or self.classes.get(f"{cls.name}.{part}")
        return cls

    def resolve_type(self, component: Component, owner: ModelicaClass) -> ModelicaClass | None:
        return self.lookup(component.type_name, owner)

    def bases(self, cls: ModelicaClass) -> list[ModelicaClass]:
        """Direct base classes (``extends`` and the base of a short class definition)."""
        scope = self.classes.get(cls.scope) if cls.scope else cls
        out = []
        names = [e.name for e in cls.extends] + ([cls.short_base] if cls.short_base else [])
        for name in names:
            base = self.lookup(name, scope or cls)
            if base is not None:
                out.append(base)
        return out

    def is_connector(self, cls: ModelicaClass) -> bool:
        if cls.kind == "connector":
            return True
        return any(self.is_connector(b) for b in self.bases(cls))

    def all_components(self, cls: ModelicaClass) -> list[tuple[Component, ModelicaClass]]:
        """Components of ``cls`` including inherited ones, each with the class that declares it."""
        out: list[tuple[Component, ModelicaClass]] = []
        for base in self.bases(cls):
            out.extend(self.all_components(base))
        out.extend((c, cls) for c in cls.components)
        return out

    def all_connects(self, cls: ModelicaClass) -> list[Connect]:
        out: list[Connect] = []
        for base in self.bases(cls):
            out.extend(self.all_connects(base))
        return out + cls.connects

    def parameter_value(self, cls: ModelicaClass, name: str) -> str | None:
        """The default of parameter ``name`` of ``cls`` (or of a base class) as source text."""
        for component, _ in reversed(self.all_components(cls)):
            if component.name == name:
                return component.binding
        return None


def load_library(folder: Path | str) -> Library:
    """Read a package folder such as ``modelica/CableRobots``."""
    library = Library()
    library.add_folder(Path(folder))
    return library
