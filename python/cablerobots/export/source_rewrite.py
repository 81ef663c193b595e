"""Source rewrites applied to the copy of a library that the front end reads.

rumoca 0.9.13 lowers ``end`` inside a subscript to the integer 0, so ``T[end]`` would
read ``T[0]``. Before the front end sees the source, every such ``end`` is rewritten to
``size(<array>, <dimension>)`` -- ``T[end - 1]`` becomes ``T[size(T, 1) - 1]`` -- which
is the meaning the Modelica specification gives it (section 10.5). The rewrite never adds
or removes a newline, so ``file:line`` of every span stays that of the user's file.
"""

from __future__ import annotations

import re

# Words after which a `[` opens a matrix constructor, not a subscript.
_KEYWORDS = {"then", "else", "elseif", "in", "and", "or", "not", "return", "equation", "algorithm",
             "loop", "if", "for", "while", "when", "elsewhen"}
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|'(?:[^'\\]|\\.)*'")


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
