"""Source rewrites applied to the copy of a library that the front end reads.

Each one works around a limit of rumoca 0.9.13 by writing the same Modelica in a form it
reads right, and none adds or removes a newline, so ``file:line`` of every span stays that of
the user's file:

- ``end`` in a subscript, which rumoca lowers to the integer 0 (``T[end]`` would read
  ``T[0]``), becomes ``size(<array>, <dimension>)`` -- ``T[end - 1]`` becomes
  ``T[size(T, 1) - 1]`` -- the meaning the Modelica specification gives it (section 10.5);
- ``outer`` elements, which rumoca instantiates as variables of their own, become inputs that
  :mod:`.inner_outer` replaces by their inner elements after flattening;
- ``reinit`` of one variable in several branches of a when-equation, ``flow`` outside
  connectors, record-valued assignments in algorithms and positional arguments of functions
  with modified defaults, which rumoca refuses (see each section below).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

# Words after which a `[` opens a matrix constructor, not a subscript.
_KEYWORDS = {"then", "else", "elseif", "in", "and", "or", "not", "return", "equation", "algorithm",
             "loop", "if", "for", "while", "when", "elsewhen"}
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|'(?:[^'\\]|\\.)*'")
_NUMBER_OR_SYMBOL = re.compile(r"\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|.", re.DOTALL)


def rewrite_end_subscripts(text: str) -> str:
    """``text`` with every ``end`` inside an array subscript replaced by ``size(a, k)``."""
    if "end" not in text or "[" not in text:
        return text
    out: list[str] = []
    # Open brackets: (kind, base expression or None, dimension index); kind in "[({".
    stack: list[list] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "/" and text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(text[i:j])
            i = j
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(text[i:j])
            i = j
            continue
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
            continue
        m = _IDENT.match(text, i)
        if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            word = m.group(0)
            subscript = next((entry for entry in reversed(stack) if entry[0] == "[" and entry[1]), None)
            if word == "end" and subscript is not None:
                out.append(f"size({subscript[1]}, {subscript[2]})")
            else:
                out.append(word)
            i = m.end()
            continue
        if c == "[":
            base = _subscripted_base("".join(out))
            stack.append(["[", base, 1])
        elif c in "({":
            stack.append([c, None, 0])
        elif c in ")]}":
            if stack:
                stack.pop()
        elif c == "," and stack and stack[-1][0] == "[" and stack[-1][1]:
            stack[-1][2] += 1
        out.append(c)
        i += 1
    return "".join(out)


def _subscripted_base(before: str) -> str | None:
    """The component reference just before a ``[`` (``a.b[2].c`` in ``a.b[2].c[``), or None
    where the bracket opens a matrix constructor."""
    k = len(before)
    while k > 0 and before[k - 1] in " \t":
        k -= 1
    end = k
    depth = 0
    while k > 0:
        ch = before[k - 1]
        if depth:
            if ch == "]":
                depth += 1
            elif ch == "[":
                depth -= 1
            elif ch in "\n;":
                return None
            k -= 1
            continue
        if ch == "]":
            depth = 1
            k -= 1
        elif ch.isalnum() or ch in "_.'":
            k -= 1
        else:
            break
    base = before[k:end]
    if not base or not (base[0].isalpha() or base[0] in "_'") or base.endswith("."):
        return None
    if base in _KEYWORDS:
        return None
    return base


# -- inner / outer ------------------------------------------------------------------------
# rumoca 0.9.13 instantiates an `outer` element as a variable of its own (unbalancing the
# model or leaving it without an equation). Before the front end sees the source, every
# `outer` declaration becomes an `input` (an unknown rumoca does not count) that
# :mod:`.inner_outer` then replaces by the `inner` element it stands for. An element
# declared `inner outer` is two elements (Modelica 3.6, section 5.4): the outer one, which
# local references mean, and an inner one for the components below, which carries the
# modification; the inner one is declared beside it as ``<name>__cablerobots_inner``.

INNER_SUFFIX = "__cablerobots_inner"
_TYPE_PREFIXES = ("flow", "stream", "discrete", "parameter", "constant", "input", "output")
_CLASS_WORDS = {"class", "model", "block", "connector", "record", "package", "function", "type",
                "operator", "partial", "encapsulated", "expandable", "impure", "pure"}


@dataclass
class InnerOuterDeclaration:
    """A component declaration with ``inner`` and/or ``outer`` in the text the front end reads."""

    kind: str  # "inner", "outer" (the outer half of an `inner outer` one included), "alone" (no inner)
    type_start: int  # offset of its type name (where rumoca's span of each component starts)
    names: list[str]
    line: int
    prefix_starts: list[int] = field(default_factory=list)  # offsets of an outer one's type prefixes
    also_inner: bool = False  # the outer half of an `inner outer` declaration


@dataclass
class _Token:
    text: str
    start: int
    end: int


def _tokens(text: str) -> list[_Token]:
    """Identifiers, numbers, strings and symbols of Modelica source, comments left out."""
    out: list[_Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(_Token(text[i:j + 1], i, j + 1))
            i = j + 1
        else:
            m = _IDENT.match(text, i) or _NUMBER_OR_SYMBOL.match(text, i)
            assert m is not None  # `.` matches any one character (DOTALL), and i < n
            out.append(_Token(m.group(0), i, m.end()))
            i = m.end()
    return out


def _matching(tokens: list[_Token], k: int) -> int:
    """Index of the bracket closing the one at ``k``."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    depth = 0
    for j in range(k, len(tokens)):
        if tokens[j].text in pairs:
            depth += 1
        elif tokens[j].text in pairs.values():
            depth -= 1
            if depth == 0:
                return j
    return len(tokens) - 1


@dataclass
class _Component:
    name: str
    subscripts: str  # "[3]" or ""
    start: int  # token index of its name
    end: int  # token index after its declaration (modification, comment included)


def _components(tokens: list[_Token], k: int, text: str) -> tuple[list[_Component], int]:
    """The components declared from token ``k`` (just after the type) up to the `;`."""
    out: list[_Component] = []
    while k < len(tokens) and tokens[k].text != ";":
        if tokens[k].text == ",":
            k += 1
            continue
        name_index = k
        name = tokens[k].text
        k += 1
        subscripts = ""
        if k < len(tokens) and tokens[k].text == "[":
            close = _matching(tokens, k)
            subscripts = text[tokens[k].start:tokens[close].end]
            k = close + 1
        while k < len(tokens) and tokens[k].text not in (",", ";"):
            k = _matching(tokens, k) + 1 if tokens[k].text in "([{" else k + 1
        out.append(_Component(name, subscripts, name_index, k))
    return out, k


def discrete_type_names(texts: list[str]) -> set[str]:
    """Boolean, Integer, String and the short names of types declared as them or as
    enumerations in ``texts``."""
    names = set(_PREDEFINED_DISCRETE)
    for text in texts:
        names.update(re.findall(r"\btype\s+(\w+)\s*=\s*(?:Boolean|Integer|String|enumeration)\b", text))
    return names


_PREDEFINED_DISCRETE = frozenset(("Boolean", "Integer", "String"))


def inner_names(texts: list[str]) -> set[str]:
    """The names of every component declared ``inner`` (or ``inner outer``) in ``texts``."""
    out: set[str] = set()
    for text in texts:
        if "inner" in text:
            _, declarations = rewrite_inner_outer(text)
            out.update(n for d in declarations if d.kind == "inner" or d.also_inner for n in d.names)
    return out


def rewrite_inner_outer(text: str, discrete_types: set[str] | frozenset[str] = _PREDEFINED_DISCRETE,
                        inners: set[str] | None = None) -> tuple[str, list[InnerOuterDeclaration]]:
    """``text`` with every ``outer`` component made an ``input`` and every ``inner outer``
    one split in two (see above), and where each inner/outer declaration now is. Lines
    stay where they were.

    An outer element of a discrete type (``discrete_types``) is declared as a variable
    with the placeholder binding ``= pre(name)`` instead: rumoca 0.9.13 folds a Boolean or
    Integer input, or a discrete variable without an equation, into the bindings that use it
    (``Boolean c = b and x > 0`` becomes ``false``)."""
    if "outer" not in text and "inner" not in text:
        return text, []
    tokens = _tokens(text)
    out: list[str] = []
    declarations: list[InnerOuterDeclaration] = []
    copied = 0  # text[:copied] is in `out`
    k = 0
    while k < len(tokens):
        if tokens[k].text not in ("inner", "outer") or (k and tokens[k - 1].text == "."):
            k += 1
            continue
        first = k
        kind = []
        while k < len(tokens) and tokens[k].text in ("inner", "outer"):
            kind.append(tokens[k].text)
            k += 1
        if k < len(tokens) and tokens[k].text == "replaceable":
            k += 1
        if k >= len(tokens) or tokens[k].text in _CLASS_WORDS:
            continue  # an inner/outer class definition: left to the front end
        prefix_first = k
        prefixes = []
        while k < len(tokens) and tokens[k].text in _TYPE_PREFIXES:
            prefixes.append(tokens[k].text)
            k += 1
        type_first = k
        while k + 2 < len(tokens) and tokens[k + 1].text == ".":
            k += 2
        type_last = k
        k += 1
        type_subscripts = ""
        if k < len(tokens) and tokens[k].text == "[":
            close = _matching(tokens, k)
            type_subscripts = text[tokens[k].start:tokens[close].end]
            k = close + 1
        components, semicolon = _components(tokens, k, text)
        if semicolon >= len(tokens) or not components:
            k = semicolon
            continue
        type_name = text[tokens[type_first].start:tokens[type_last].end]
        line = text.count("\n", 0, tokens[first].start) + 1
        names = [c.name for c in components]
        kind_text = " ".join(dict.fromkeys(kind))
        out.append(text[copied:tokens[first].start])
        position = sum(len(s) for s in out)
        if kind_text == "inner":
            declarations.append(InnerOuterDeclaration("inner", position + tokens[type_first].start
                                                      - tokens[first].start, names, line))
            out.append(text[tokens[first].start:tokens[semicolon].end])
        elif kind_text == "outer" and inners is not None and not set(names) & inners and \
                type_name.split(".")[-1] not in discrete_types | {"Real"}:
            # a component without an inner of that name anywhere: left as it is, rumoca adds the
            # inner at the top of the model, as a tool may (Modelica 3.6, section 5.4). (An
            # outer variable without an inner has no value: it is rewritten, and refused.)
            declarations.append(InnerOuterDeclaration("alone", position + tokens[type_first].start
                                                      - tokens[first].start, names, line))
            out.append(text[tokens[first].start:tokens[semicolon].end])
        else:
            discrete = type_name.split(".")[-1] in discrete_types
            head = " ".join(_outer_prefixes(prefixes, discrete))
            head = f"{head} " if head else ""
            # a discrete one gets the placeholder binding `= pre(name)` (removed after flattening)
            outer = (f"{head}{type_name}{type_subscripts} "
                     + ", ".join(c.name + c.subscripts + (f" = pre({c.name})" if discrete else "")
                                 for c in components) + ";")
            starts, at = [], position
            for word in head.split():
                starts.append(at)
                at += len(word) + 1
            declarations.append(InnerOuterDeclaration("outer", position + len(head), names, line, starts,
                                                      kind_text == "inner outer"))
            out.append(outer)
            if kind_text == "inner outer":
                # the inner element: the declaration as written, its names suffixed
                pieces, at = [], tokens[prefix_first].start
                for c in components:
                    pieces.append(text[at:tokens[c.start].start] + c.name + INNER_SUFFIX)
                    at = tokens[c.start].end
                pieces.append(text[at:tokens[semicolon].end])
                out.append(" " + "".join(pieces).replace("\n", " "))
            out.append("\n" * text.count("\n", tokens[first].start, tokens[semicolon].end))
        copied = tokens[semicolon].end
        k = semicolon + 1
    out.append(text[copied:])
    return "".join(out), declarations


def _outer_prefixes(prefixes: list[str], discrete: bool) -> list[str]:
    """The type prefixes of an outer element as rumoca should see it: an input, or, for a
    discrete type, a plain variable. Its own prefixes go: a parameter or constant would be
    folded into the bindings that use it with the value it does not have, and rumoca
    refuses `parameter input`."""
    del prefixes  # the inner element's variability is the one that counts
    return [] if discrete else ["input"]


# -- reinit in several branches of a when-equation ----------------------------------------
# rumoca 0.9.13 refuses `when c1 then reinit(v, a); elsewhen c2 then reinit(v, b); end when;`
# ("multiple reinit calls for 'v' in one when-branch"), although each branch reinitialises v
# once. The reinit statements of a variable reinitialised in more than one branch leave the
# chain for a when-equation of their own after it, on the same line:
#   when {c1, c2} then reinit(v, if edge(c1) then a elseif edge(c2) then b else v); end when;
# It fires when the chain does and takes the value of the first branch whose condition became
# true, which is the branch the chain takes (Modelica 3.6, section 8.3.5.1); where that branch
# does not reinitialise v, v keeps its value.

_BLOCK_OPEN = {"if", "for", "while", "when"}


@dataclass
class _Branch:
    condition: str  # source text of the condition
    elements: list[str]  # the condition's elements (several for a vector condition `{a, b}`)
    reinits: dict[str, tuple[int, int, str]]  # target -> (first token, last token, value text)


def rewrite_reinit_branches(text: str) -> str:
    """``text`` with the reinit statements of variables reinitialised in several branches of
    one when-equation moved into a when-equation of their own (see above); lines stay."""
    if "elsewhen" not in text or "reinit" not in text:
        return text
    tokens = _tokens(text)
    edits: list[tuple[int, int, str]] = []  # (start offset, end offset, replacement)
    section = ""
    k = 0
    while k < len(tokens):
        word = tokens[k].text
        if word in ("equation", "algorithm"):
            section = word
        elif word in ("public", "protected"):
            section = ""
        if word == "when" and section == "equation" and (k == 0 or tokens[k - 1].text != "end"):
            chain = _when_chain(tokens, k, text)
            if chain is not None:
                branches, end = chain
                edits += _reinit_edits(branches, tokens, end, text)
                k = end
                continue
        k += 1
    out, at = [], 0
    for start, stop, replacement in sorted(edits):
        out.append(text[at:start])
        out.append(replacement)
        at = stop
    out.append(text[at:])
    return "".join(out)


def _when_chain(tokens: list[_Token], k: int, text: str) -> tuple[list[_Branch], int] | None:
    """The branches of the when-equation at token ``k`` and the index of its final `;`, or
    None where it is not one this rewrite reads (an if-expression as condition)."""
    branches: list[_Branch] = []
    while True:  # at `when` or `elsewhen`
        then = k + 1
        depth = 0
        while then < len(tokens) and not (depth == 0 and tokens[then].text == "then"):
            t = tokens[then].text
            depth += t in "([{"
            depth -= t in ")]}"
            if depth == 0 and t == "if":
                return None
            then += 1
        if then >= len(tokens):
            return None
        condition = text[tokens[k + 1].start:tokens[then - 1].end]
        elements = [condition]
        if tokens[k + 1].text == "{" and _matching(tokens, k + 1) == then - 1:
            elements = _split_top_level(tokens, k + 2, then - 1, text)
        branch = _Branch(condition, elements, {})
        branches.append(branch)
        k = then + 1
        while True:  # the equations of the branch
            if k >= len(tokens):
                return None
            t = tokens[k].text
            if t == "elsewhen":
                break
            if t == "end" and k + 1 < len(tokens) and tokens[k + 1].text == "when":
                semicolon = k + 2
                return (branches, semicolon) if semicolon < len(tokens) else None
            stop = _statement_end(tokens, k)
            if t == "reinit" and tokens[k + 1].text == "(":
                close = _matching(tokens, k + 1)
                comma = next((j for j in range(k + 2, close) if tokens[j].text == "," and
                              _depth(tokens, k + 2, j) == 0), None)
                if comma is not None:
                    target = text[tokens[k + 2].start:tokens[comma - 1].end]
                    value = text[tokens[comma + 1].start:tokens[close - 1].end]
                    branch.reinits["".join(target.split())] = (k, stop, value)
            k = stop + 1


def _depth(tokens: list[_Token], start: int, stop: int) -> int:
    depth = 0
    for j in range(start, stop):
        depth += tokens[j].text in "([{"
        depth -= tokens[j].text in ")]}"
    return depth


def _split_top_level(tokens: list[_Token], start: int, stop: int, text: str) -> list[str]:
    """The comma-separated parts of tokens[start:stop] at bracket depth 0, as text."""
    parts, first, depth = [], start, 0
    for j in range(start, stop):
        t = tokens[j].text
        depth += t in "([{"
        depth -= t in ")]}"
        if t == "," and depth == 0:
            parts.append(text[tokens[first].start:tokens[j - 1].end])
            first = j + 1
    parts.append(text[tokens[first].start:tokens[stop - 1].end])
    return parts


def _statement_end(tokens: list[_Token], k: int) -> int:
    """Index of the `;` ending the equation that starts at token ``k`` (nested if/for/when
    blocks included)."""
    depth = blocks = 0
    j = k
    while j < len(tokens):
        t = tokens[j].text
        depth += t in "([{"
        depth -= t in ")]}"
        if depth == 0:
            if t in _BLOCK_OPEN and (j == 0 or tokens[j - 1].text != "end") and \
                    not (t == "if" and j > k and tokens[j - 1].text not in (";", "then", "else", "loop")):
                blocks += 1
            elif t == "end" and j + 1 < len(tokens) and tokens[j + 1].text in _BLOCK_OPEN:
                blocks -= 1
            elif t == ";" and blocks == 0:
                return j
        j += 1
    return len(tokens) - 1


def _reinit_edits(branches: list[_Branch], tokens: list[_Token], end: int, text: str) -> list[tuple[int, int, str]]:
    targets = [t for t in dict.fromkeys(t for b in branches for t in b.reinits)
               if sum(t in b.reinits for b in branches) > 1]
    if not targets:
        return []
    edits = []
    for branch in branches:
        for target in targets:
            if target in branch.reinits:
                first, last, _ = branch.reinits[target]
                span = text[tokens[first].start:tokens[last].end]
                edits.append((tokens[first].start, tokens[last].end, re.sub(r"[^\n]", " ", span)))
    conditions = ", ".join(" ".join(e.split()) for b in branches for e in b.elements)
    statements = []
    for target in targets:
        chain = []
        for index, branch in enumerate(branches):
            value = " ".join(branch.reinits[target][2].split()) if target in branch.reinits else target
            fired = " or ".join(f"edge({' '.join(e.split())})" for e in branch.elements)
            if index < len(branches) - 1:
                chain.append(f"{'if' if index == 0 else 'elseif'} {fired} then {value}")
            else:
                chain.append(f"else {value}")
        statements.append(f"reinit({target}, {' '.join(chain)});")
    addition = f" when {{{conditions}}} then {' '.join(statements)} end when;"
    edits.append((tokens[end].end, tokens[end].end, addition))
    return edits


# -- flow outside connectors ----------------------------------------------------------------
# rumoca 0.9.13 refuses the `flow` prefix outside a connector ("component 'x' cannot have
# 'flow' prefix outside a connector declaration"), which Modelica allows (it has no effect
# there; Modelica-Compliance Components/Prefixes/FlowValidClassType), and refuses to connect
# instances of an old-style (Modelica 1) connector declared as `class`. A `class` without
# equations that declares flow variables is made a `connector`; in any other class but a
# connector the prefix is dropped.

_CLASS_KINDS = {"class", "model", "block", "connector", "record", "package", "function", "type"}


@dataclass
class _ClassSpan:
    kind: str
    keyword: int  # token index of the class keyword
    flows: list[int] = field(default_factory=list)  # token indices of its own `flow` prefixes
    has_equations: bool = False


def rewrite_flow_outside_connectors(text: str) -> str:
    """``text`` with old-style flow connectors declared as connectors and `flow` dropped
    outside connectors (see above); lines stay."""
    if "flow" not in text:
        return text
    tokens = _tokens(text)
    stack: list[_ClassSpan] = []
    done: list[_ClassSpan] = []
    for k, token in enumerate(tokens):
        t = token.text
        before = tokens[k - 1].text if k else ""
        if t in _CLASS_KINDS and before not in ("end", ".") and k + 2 < len(tokens):
            name_at = k + 2 if tokens[k + 1].text == "extends" else k + 1
            if _IDENT.fullmatch(tokens[name_at].text) and tokens[name_at + 1].text != "=":
                stack.append(_ClassSpan("connector" if before == "expandable" else t, k))
        elif t == "end" and k + 2 < len(tokens) and tokens[k + 2].text == ";" and \
                _IDENT.fullmatch(tokens[k + 1].text) and tokens[k + 1].text not in _BLOCK_OPEN and stack:
            done.append(stack.pop())
        elif stack and t in ("equation", "algorithm"):
            stack[-1].has_equations = True
        elif stack and t == "flow" and before != ".":
            stack[-1].flows.append(k)
    chars = list(text)
    for span in done:
        if span.kind == "connector" or not span.flows:
            continue
        if span.kind == "class" and not span.has_equations:
            keyword = tokens[span.keyword]
            # "class" -> "connector" would move the line's text, not its line
            chars[keyword.start:keyword.end] = ["connector"] + [""] * (keyword.end - keyword.start - 1)
            continue
        for k in span.flows:
            chars[tokens[k].start:tokens[k].end] = [" "] * (tokens[k].end - tokens[k].start)
    return "".join(chars)


# -- record-valued assignments in model algorithms -------------------------------------------
# rumoca 0.9.13 refuses `r := f(x)` in a model's algorithm when f returns a record ("algorithm
# assignment target `r` is missing from DAE variables": it has only r's fields). Such an
# assignment at the top level of an algorithm section becomes the equation `r = f(x)` between
# two algorithm sections. That is the same where the statements before it do not use r or
# any variable the statements after it assign, and the two parts assign different variables
# (an algorithm section assigns each of its variables once for its whole run).


def _record_functions(tokens: list[_Token]) -> set[str]:
    """Short names of the records and of the functions with a record output in ``tokens``."""
    records = {tokens[k + 1].text for k in range(len(tokens) - 1)
               if tokens[k].text == "record" and (k == 0 or tokens[k - 1].text != "end")}
    out = set(records)
    current = None
    for k, token in enumerate(tokens):
        if token.text == "function" and (k == 0 or tokens[k - 1].text != "end") and k + 1 < len(tokens):
            current = tokens[k + 1].text
        elif token.text == "end" and current and k + 1 < len(tokens) and tokens[k + 1].text == current:
            current = None
        elif current and token.text == "output" and k + 1 < len(tokens):
            j = k + 1
            while j + 2 < len(tokens) and tokens[j + 1].text == ".":
                j += 2
            if tokens[j].text in records:
                out.add(current)
    return out


def rewrite_record_assignments(text: str) -> str:
    """``text`` with top-level record-valued assignments of model algorithms made equations
    (see above); lines stay."""
    for _ in range(100):  # one assignment per algorithm section and pass
        rewritten = _rewrite_record_assignments(text)
        if rewritten == text:
            return text
        text = rewritten
    return text


def _rewrite_record_assignments(text: str) -> str:
    if "algorithm" not in text or ":=" not in text:
        return text
    tokens = _tokens(text)
    producers = _record_functions(tokens)
    if not producers:
        return text
    edits: list[tuple[int, int, str]] = []
    k = 0
    in_function: list[str] = []
    while k < len(tokens):
        t = tokens[k].text
        if t == "function" and (k == 0 or tokens[k - 1].text != "end"):
            in_function.append(tokens[k + 1].text if k + 1 < len(tokens) else "")
        elif t == "end" and in_function and k + 1 < len(tokens) and tokens[k + 1].text == in_function[-1]:
            in_function.pop()
        if t == "algorithm" and not in_function and (k == 0 or tokens[k - 1].text != "initial"):
            keyword = k
            statements, k = _algorithm_statements(tokens, k + 1)
            edits += _record_assignment_edits(keyword, statements, tokens, producers, text)
            continue
        k += 1
    out, at = [], 0
    for start, stop, replacement in sorted(edits):
        out.append(text[at:start])
        out.append(replacement)
        at = stop
    out.append(text[at:])
    return "".join(out)


_SECTION_END = {"equation", "algorithm", "public", "protected", "initial", "annotation", "end"}


def _algorithm_statements(tokens: list[_Token], k: int) -> tuple[list[tuple[int, int]], int]:
    """(first, last) token indices of the statements of the algorithm section from token k,
    and the index where the section ends."""
    statements = []
    while k < len(tokens) and not (tokens[k].text in _SECTION_END and
                                   not (tokens[k].text == "end" and k + 1 < len(tokens)
                                        and tokens[k + 1].text in _BLOCK_OPEN)):
        last = _statement_end(tokens, k)
        statements.append((k, last))
        k = last + 1
    return statements, k


def _assigned(tokens: list[_Token], first: int, last: int) -> set[str]:
    """The names the assignments in tokens[first:last + 1] assign to (with any identifier in
    their subscripts: more names only make the rewrite more careful)."""
    out: set[str] = set()
    for j in range(first, last):
        if tokens[j].text == ":" and tokens[j + 1].text == "=":  # `:=` is two tokens
            k = j - 1
            while k >= first and tokens[k].text not in (";", "then", "else", "loop"):
                k -= 1
            out.update(tokens[i].text for i in range(k + 1, j)
                       if _IDENT.fullmatch(tokens[i].text) and tokens[i - 1].text != ".")
    return out


def _record_assignment_edits(keyword: int, statements: list[tuple[int, int]], tokens: list[_Token],
                             producers: set[str], text: str) -> list[tuple[int, int, str]]:
    """The edit making the first record-valued assignment of the algorithm section at token
    ``keyword`` an equation, where that is safe (see above); no empty sections are left
    (rumoca refuses them)."""
    for index, (first, last) in enumerate(statements):
        # `target := F(...);` with F a record producer
        if not (first + 3 <= last and _IDENT.fullmatch(tokens[first].text) and tokens[first + 1].text == ":"
                and tokens[first + 2].text == "="):
            continue
        j = first + 3
        while j + 2 <= last and tokens[j + 1].text == ".":
            j += 2
        if tokens[j].text not in producers or j + 1 > last or tokens[j + 1].text != "(":
            continue
        close = _matching(tokens, j + 1)
        if close >= last or any(not tokens[i].text.startswith('"') for i in range(close + 1, last)):
            continue  # more than `F(...)` and a comment
        target = tokens[first].text
        before = statements[:index]
        after = statements[index + 1:]
        used_before = {tokens[i].text for a, b in before for i in range(a, b + 1)}
        assigned_before = set().union(*(_assigned(tokens, a, b) for a, b in before)) if before else set()
        assigned_after = set().union(*(_assigned(tokens, a, b) for a, b in after)) if after else set()
        if target in used_before or target in assigned_after or assigned_after & used_before or \
                assigned_before & assigned_after:
            continue
        value = text[tokens[first + 3].start:tokens[last - 1].end]
        start = tokens[first if before else keyword].start
        equation = f"equation {target} = {value};" + (" algorithm" if after else "")
        newlines = text.count("\n", start, tokens[last].end)
        return [(start, tokens[last].end, equation + "\n" * newlines)]
    return []


# -- calls of functions with modified defaults ----------------------------------------------
# rumoca 0.9.13 calls `function f2 = f(k = 3)` as `f(..., k = 3)`, so a call that gives k by
# position, `f2(5, 2)`, fails ("named argument `k` fills a slot already taken positionally";
# Modelica-Compliance Redeclare/Flattening/InheritanceDirection). Such a call names its
# arguments from the first modified input on: `f2(5, k = 2)`, which rumoca reads right.


@dataclass
class _Function:
    inputs: list[str]  # in order, those of its base functions first
    base: str | None = None  # the function a short definition `function f2 = f(...)` names
    modified: set[str] = field(default_factory=set)  # the components such a definition modifies
    extends: list[str] = field(default_factory=list)
    # of a short definition: modified name -> the offsets of its modification, with its comma
    modifications: dict[str, tuple[int, int]] = field(default_factory=dict)
    assigned: set[str] = field(default_factory=set)  # names its algorithm assigns


def _functions(tokens: list[_Token], text: str) -> dict[str, _Function]:
    """Short name -> inputs (and modifications) of every function defined in ``tokens``."""
    out: dict[str, _Function] = {}
    k = 0
    while k < len(tokens):
        if tokens[k].text != "function" or (k and tokens[k - 1].text in ("end", ".")) or k + 2 >= len(tokens):
            k += 1
            continue
        name = tokens[k + 1].text
        if tokens[k + 2].text == "=":  # short definition
            j = k + 3
            while j + 2 < len(tokens) and tokens[j + 1].text == ".":
                j += 2
            function = _Function([], base=tokens[j].text)
            if j + 1 < len(tokens) and tokens[j + 1].text == "(":
                close = _matching(tokens, j + 1)
                starts = _argument_starts(tokens, j + 2, close)
                for n, first in enumerate(starts):
                    # the modified name: the last identifier before the argument's `=` or `(`
                    i, names = first, []
                    while i < close and tokens[i].text not in ("=", "(", ","):
                        if _IDENT.fullmatch(tokens[i].text):
                            names.append(tokens[i].text)
                        i += 1
                    if names:
                        function.modified.add(names[-1])
                        # with the comma after it, or (the last one) the comma before it
                        end = tokens[starts[n + 1]].start if n + 1 < len(starts) else tokens[close].start
                        begin = tokens[first].start
                        if n + 1 == len(starts) and n > 0:
                            begin = tokens[first - 1].start
                        function.modifications[names[-1]] = (begin, end)
            out[name] = function
            k = j + 1
            continue
        function = _Function([])
        j = k + 2
        while j < len(tokens) and not (tokens[j].text == "end" and j + 1 < len(tokens) and tokens[j + 1].text == name):
            t = tokens[j].text
            if t == "extends" and j + 1 < len(tokens):
                i = j + 1
                while i + 2 < len(tokens) and tokens[i + 1].text == ".":
                    i += 2
                function.extends.append(tokens[i].text)
            elif t == "input" and tokens[j - 1].text != ".":
                i = j + 1
                while i + 2 < len(tokens) and (tokens[i + 1].text == "." or tokens[i].text in _TYPE_PREFIXES):
                    i += 1 if tokens[i].text in _TYPE_PREFIXES else 2
                i += 1
                if i < len(tokens) and tokens[i].text == "[":
                    i = _matching(tokens, i) + 1
                components, _ = _components(tokens, i, text)
                function.inputs += [c.name for c in components]
            elif t == ":" and j + 1 < len(tokens) and tokens[j + 1].text == "=" and \
                    _IDENT.fullmatch(tokens[j - 1].text):
                function.assigned.add(tokens[j - 1].text)
            elif t == "function" and tokens[j - 1].text != "end":
                break  # a nested function: not read
            j += 1
        out[name] = function
        k = j
    return out


def _inputs_of(name: str, functions: dict[str, _Function], depth: int = 0) -> list[str] | None:
    function = functions.get(name)
    if function is None or depth > 20:
        return None
    if function.base is not None:
        return _inputs_of(function.base, functions, depth + 1)
    inputs: list[str] = []
    for base in function.extends:
        inherited = _inputs_of(base, functions, depth + 1)
        if inherited is None:
            return None
        inputs += inherited
    return inputs + function.inputs


def rewrite_modified_function_calls(texts: dict) -> dict:
    """``texts`` (of every file of a library) with the calls of functions with modified
    defaults naming their arguments from the first modified input on (see above)."""
    if not any("function" in t for t in texts.values()):
        return texts
    tokens = {path: _tokens(text) for path, text in texts.items()}
    functions: dict[str, _Function] = {}
    for path, toks in tokens.items():
        functions.update(_functions(toks, texts[path]))
    modified = {name: f for name, f in functions.items() if f.base is not None and f.modified}
    if not modified:
        return texts
    out = {}
    for path, text in texts.items():
        toks = tokens[path]
        edits: list[tuple[int, str]] = []
        removals = _output_modifications(path, toks, functions, modified)
        for k in range(len(toks) - 1):
            name = toks[k].text
            if name not in modified or toks[k + 1].text != "(" or (k and toks[k - 1].text in ("function", "end")):
                continue
            inputs = _inputs_of(name, functions)
            if not inputs:
                continue
            close = _matching(toks, k + 1)
            args = _argument_starts(toks, k + 2, close)
            for position, start in enumerate(args):
                named = toks[start + 1].text == "=" and toks[start + 2].text != "=" if start + 2 < close else False
                if named or position >= len(inputs):
                    break
                if inputs[position] in modified[name].modified or \
                        any(i in modified[name].modified for i in inputs[:position]):
                    edits.append((toks[start].start, f"{inputs[position]} = "))
        for begin, end in removals:
            edits.append((begin, "\0" * (end - begin)))
        out[path] = _insert(text, edits)
    return out


def _output_modifications(path, tokens: list[_Token], functions: dict[str, _Function],
                          modified: dict[str, _Function]) -> list[tuple[int, int]]:
    """Offsets of the modifications of outputs in the short function definitions of this
    file (rumoca passes them as arguments: "named argument `y` does not match any input"),
    where the function's algorithm assigns that output (so its default is never used)."""
    out = []
    for k in range(len(tokens) - 2):
        if tokens[k].text != "function" or tokens[k + 2].text != "=" or tokens[k + 1].text not in modified:
            continue
        function = modified[tokens[k + 1].text]
        inputs = _inputs_of(tokens[k + 1].text, functions) or []
        base = functions.get(function.base or "")
        for name, span in function.modifications.items():
            if name not in inputs and base is not None and name in base.assigned:
                out.append(span)
    return out


def _argument_starts(tokens: list[_Token], start: int, stop: int) -> list[int]:
    """Token indices where the arguments between start and stop begin."""
    if start >= stop:
        return []
    starts, depth = [start], 0
    for j in range(start, stop):
        t = tokens[j].text
        depth += t in "([{"
        depth -= t in ")]}"
        if t == "," and depth == 0:
            starts.append(j + 1)
    return starts


def _insert(text: str, edits: list[tuple[int, str]]) -> str:
    """``text`` with the additions inserted at their offsets; an addition of NUL characters
    blanks as many characters of the text (newlines kept)."""
    out, at = [], 0
    for offset, addition in sorted(edits):
        if offset < at:
            continue
        out.append(text[at:offset])
        if addition and set(addition) == {"\0"}:
            out.append(re.sub(r"[^\n]", " ", text[offset:offset + len(addition)]))
            at = offset + len(addition)
        else:
            out.append(addition)
            at = offset
    out.append(text[at:])
    return "".join(out)
