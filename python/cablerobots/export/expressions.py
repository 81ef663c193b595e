"""Evaluate rumoca DAE expressions into CasADi SX.

Values are numpy object arrays (0-d for scalars) whose elements are Python numbers or
``casadi.SX`` scalars, so constant sub-expressions fold as plain numbers and array
semantics (slicing, broadcasting, matrix products) come from numpy. Modelica functions are
inlined by interpreting their algorithm section symbolically.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeAlias

import casadi as ca
import numpy as np

from ..errors import ExportError, UnsupportedConstructError
from .source_map import SourceMap

Array = np.ndarray
# what an expression evaluates to: an array (numbers, SX, strings) or a record
Value: TypeAlias = "np.ndarray | RecordValue"
NAMED_ARG = "__rumoca_named_arg__."


def arr(value: Any) -> Array:
    """Wrap a number, SX scalar, list or array as a numpy object array."""
    if isinstance(value, np.ndarray):
        return value if value.dtype == object else value.astype(object)
    if isinstance(value, ca.SX):
        if value.is_scalar():
            out = np.empty((), dtype=object)
            out[()] = value
            return out
        rows = [[value[i, j] for j in range(value.size2())] for i in range(value.size1())]
        return np.array(rows, dtype=object)
    if isinstance(value, (list, tuple)):
        items = [arr(v) for v in value]
        if not items:
            return np.empty((0,), dtype=object)
        return np.stack(items)
    out = np.empty((), dtype=object)
    out[()] = value
    return out


def scalars(value: Array) -> list:
    """The elements of an array in row-major order (of a record: its fields' in turn)."""
    if isinstance(value, RecordValue):
        return value.scalars()
    return list(arr(value).reshape(-1))


class RecordValue:
    """The value of a record: its fields by name, each an array or a record. Only what
    equations and inlined functions need: fields read and set, records compared field by
    field (``r = f(x)``), added and subtracted."""

    def __init__(self, fields: dict[str, Any] | None = None, type_name: str = "record"):
        self.fields: dict[str, Any] = dict(fields or {})
        self.type_name = type_name

    def field(self, name: str) -> Any:
        if name not in self.fields:
            raise KeyError(name)
        return self.fields[name]

    def path(self, dotted: str) -> Any:
        value: Any = self
        for part in dotted.split("."):
            if not isinstance(value, RecordValue):
                raise KeyError(dotted)
            value = value.field(part)
        return value

    def with_field(self, path: list[str], value: Any) -> RecordValue:
        """A copy with the field at ``path`` set (records are values: copy on write)."""
        out = RecordValue(self.fields, self.type_name)
        if len(path) == 1:
            out.fields[path[0]] = value if isinstance(value, RecordValue) else arr(value).copy()
        else:
            inner = out.fields.get(path[0])
            inner = inner if isinstance(inner, RecordValue) else RecordValue()
            out.fields[path[0]] = inner.with_field(path[1:], value)
        return out

    def scalars(self) -> list:
        return [x for value in self.fields.values() for x in scalars(value)]

    def combine(self, other: RecordValue, fn: Callable, what: str) -> RecordValue:
        if set(self.fields) != set(other.fields):
            raise ExportError(f"{what} of records with the fields {list(self.fields)} and {list(other.fields)}")
        return RecordValue({k: _combine(v, other.fields[k], fn, what) for k, v in self.fields.items()},
                           self.type_name)


def record_of(name: str, names, lookup: Callable[[str], Any]) -> RecordValue | None:
    """The record variable ``name`` of a model, from its scalarised fields among ``names``
    (``r.a``, ``r.c.x``), or None where there are none."""
    prefix = name + "."
    fields: dict[str, Any] = {}
    for full in names:
        if full.startswith(prefix) and "[" not in full[len(prefix):]:
            value = lookup(full)
            if value is not None:
                fields[full[len(prefix):]] = value
    if not fields:
        return None
    out = RecordValue()
    for path, value in fields.items():
        out = out.with_field(path.split("."), value)
    return out


def _has_string(value: Any) -> bool:
    return isinstance(value, np.ndarray) and any(isinstance(v, str) for v in value.reshape(-1))


def _all_strings(value: Any) -> bool:
    return isinstance(value, np.ndarray) and all(isinstance(v, str) for v in value.reshape(-1))


def _combine(a: Any, b: Any, fn: Callable, what: str) -> Any:
    if isinstance(a, RecordValue) and isinstance(b, RecordValue):
        return a.combine(b, fn, what)
    if isinstance(a, RecordValue) or isinstance(b, RecordValue):
        raise ExportError(f"{what} of a record and a value that is not one")
    return _elementwise(fn, a, b)


def is_symbolic(x: Any) -> bool:
    return isinstance(x, ca.SX) and not x.is_constant()


def to_number(x: Any) -> float | None:
    """A plain float where ``x`` is numeric, else None."""
    if isinstance(x, (bool, int, float, np.integer, np.floating)):
        return float(x)
    if isinstance(x, ca.SX) and x.is_constant() and x.is_scalar():
        return float(ca.DM(x))
    return None


def _elementwise(fn: Callable, *args: Array) -> Array:
    arrays = np.broadcast_arrays(*[arr(a) for a in args])
    out = np.empty(arrays[0].shape, dtype=object)
    for idx in np.ndindex(out.shape):
        out[idx] = fn(*[a[idx] for a in arrays])
    return out


def _math(num_fn: Callable, sx_fn: Callable) -> Callable:
    def fn(*xs):
        nums = [to_number(x) for x in xs]
        if all(n is not None for n in nums):
            try:
                return num_fn(*nums)
            except (ValueError, ZeroDivisionError, OverflowError):
                return float("nan")
        return sx_fn(*xs)

    return fn


def _sign(x: float) -> float:
    return float((x > 0) - (x < 0))


SCALAR_FUNCTIONS: dict[str, Callable] = {
    "Sqrt": _math(math.sqrt, ca.sqrt),
    "Sin": _math(math.sin, ca.sin),
    "Cos": _math(math.cos, ca.cos),
    "Tan": _math(math.tan, ca.tan),
    "Asin": _math(math.asin, ca.asin),
    "Acos": _math(math.acos, ca.acos),
    "Atan": _math(math.atan, ca.atan),
    "Sinh": _math(math.sinh, ca.sinh),
    "Cosh": _math(math.cosh, ca.cosh),
    "Tanh": _math(math.tanh, ca.tanh),
    "Exp": _math(math.exp, ca.exp),
    "Log": _math(math.log, ca.log),
    "Log10": _math(math.log10, ca.log10),
    "Abs": _math(abs, ca.fabs),
    "Sign": _math(_sign, ca.sign),
    "Atan2": _math(math.atan2, ca.atan2),
}

def _builtin_external(external: dict) -> str | None:
    """The builtin an ``external "builtin"`` function stands for (``y = sin(u)`` of
    Modelica.Math.sin: ``Sin``), or None for another external function."""
    if external.get("language") != "builtin" or len(external.get("arg_names") or []) not in (1, 2):
        return None
    builtin = str(external.get("function_name") or "").capitalize()
    return builtin if builtin in SCALAR_FUNCTIONS and builtin not in ("Abs", "Sign") else None


# Builtins that only make sense on numbers: on symbolic arguments they would create events.
EVENT_FUNCTIONS: dict[str, Callable[..., float]] = {
    "Floor": math.floor,
    "Ceil": math.ceil,
    "Integer": math.floor,
    "Mod": lambda a, b: a - math.floor(a / b) * b,
    "Rem": lambda a, b: a - math.trunc(a / b) * b,
    "Div": lambda a, b: float(math.trunc(a / b)),
}

def _trunc(x: Any) -> Any:
    return ca.sign(x) * ca.floor(ca.fabs(x))


# The same of discrete-time values, symbolically (they change at events only, so no event
# of their own is needed).
SYMBOLIC_EVENT_FUNCTIONS: dict[str, Callable[..., Any]] = {
    "Floor": lambda a: ca.floor(a),
    "Ceil": lambda a: ca.ceil(a),
    "Integer": lambda a: ca.floor(a),
    "Mod": lambda a, b: a - ca.floor(a / b) * b,
    "Rem": lambda a, b: a - _trunc(a / b) * b,
    "Div": lambda a, b: _trunc(a / b),
}

# Builtins of events, evaluated by the event context (events.py) where the translator has one.
EVENT_BUILTINS = {"Pre", "Edge", "Change", "Initial", "Sample"}

UNSUPPORTED_BUILTINS = {
    "Pre": "pre() (discrete-time variables)",
    "Change": "change() (events)",
    "Edge": "edge() (events)",
    "Reinit": "reinit() (events)",
    "Sample": "sample() (clocked/sampled systems)",
    "Initial": "initial() (events)",
    "Terminal": "terminal() (events)",
    "Delay": "delay()",
    "Cardinality": "cardinality()",
}


class Scope:
    """Name lookup: a dictionary of locals (function variables, loop iterators) in front of
    the model's variables. Modelica functions have one flat namespace, so one dict serves."""

    def __init__(self, lookup: Callable[[str], Value | None], local: dict | None = None):
        self._lookup = lookup
        self.local: dict[str, Value] = local if local is not None else {}

    def get(self, name: str) -> Value | None:
        if name in self.local:
            return self.local[name]
        head, dot, rest = name.partition(".")
        record = self.local.get(head)
        if dot and isinstance(record, RecordValue):
            try:
                return record.path(rest)
            except KeyError:
                return None
        return self._lookup(name)

    def with_locals(self, extra: dict) -> Scope:
        """A new scope: these locals on top of a copy of the current ones."""
        return Scope(self._lookup, {**self.local, **extra})


class Evaluator:
    """Turns rumoca expression dictionaries into arrays of SX / numbers."""

    def __init__(
        self,
        lookup: Callable[[str], Value | None],
        functions: dict[str, Any],
        sources: SourceMap,
        der: Callable[[Array, dict], Array] | None = None,
        events: Any = None,
        types: dict[str, str] | None = None,
        continuous: set[str] | None = None,
    ):
        self.scope = Scope(lookup)
        self.functions = functions
        self.sources = sources
        self.der = der
        self._call_depth = 0
        # event constructs (relations, pre, sample, ...): an events.EventContext, or None
        self.events = events
        self._no_event = 0  # inside noEvent()/smooth()
        self.types = types  # declared type (Real, Integer, Boolean, String, other) by variable name
        self.continuous = continuous  # names of the continuous-time symbols (time, states, algebraics, inputs)

    def _events_on(self) -> bool:
        """Relations generate events here: not inside noEvent/smooth or a function body."""
        return self.events is not None and not self._no_event and not self._call_depth

    # -- errors ----------------------------------------------------------------------------
    def unsupported(self, what: str, node: Any) -> UnsupportedConstructError:
        return UnsupportedConstructError(f"unsupported Modelica construct: {what} ({self.where(node)})")

    def where(self, node: Any) -> str:
        span = _find_span(node)
        return self.sources.locate(span, _find_name(node))

    def check_tuple_targets(self, targets: list, node: Any) -> None:
        """Refuse ``(, b) = f(x)`` and ``(a, , c) := f(x)``: rumoca 0.9.13 drops the empty
        slots, which would shift the outputs onto the wrong targets. Seen only in the
        source text: the commas before a target."""
        for target in targets:
            before = self.sources.preceding(_find_span(target))
            # "(," or ", ," right before a target: an empty slot was dropped
            gap = before is not None and re.search(r"[(,]\s*,\s*$", before) is not None
            if gap:
                raise self.unsupported(
                    "a skipped output in a function call target list, like (, b) = f(x) "
                    "(rumoca 0.9.13 loses the position: name every output up to the last one used)",
                    node)

    # -- entry -----------------------------------------------------------------------------
    def eval(self, node: Any, scope: Scope | None = None) -> Array:
        """An expression's value; a call of a function with several outputs gives its first."""
        value = self.eval_multi(node, scope)
        if isinstance(value, TupleValue):
            return value.items[0]
        return value

    def eval_multi(self, node: Any, scope: Scope | None = None) -> Array | TupleValue:
        """Like :meth:`eval`, but keeps all outputs of a function call (for tuple equations)."""
        scope = scope or self.scope
        if node is None:
            raise ExportError("empty expression in the DAE")
        if not isinstance(node, dict) or len(node) != 1:
            raise ExportError(f"unexpected expression node {str(node)[:80]}")
        kind, body = next(iter(node.items()))
        method = getattr(self, f"_eval_{kind}", None)
        if method is None:
            raise self.unsupported(f"expression kind {kind}", node)
        return method(body, scope, node)

    def scalar(self, node: Any, scope: Scope | None = None) -> Any:
        value = self.eval(node, scope)
        if value.size != 1:
            raise ExportError(f"expected a scalar, got an array of shape {value.shape} ({self.where(node)})")
        return value.reshape(-1)[0]

    def integer(self, node: Any, scope: Scope | None = None) -> int:
        value = to_number(self.scalar(node, scope))
        if value is None or value != int(value):
            raise self.unsupported("a non-constant integer where a constant one is required", node)
        return int(value)

    # -- leaves ----------------------------------------------------------------------------
    def _eval_Literal(self, body, scope, node):
        (kind, value), = body["value"].items()
        if kind == "Boolean":
            return arr(1.0 if value else 0.0)
        if kind == "String":
            return arr(value)
        if kind == "Integer":
            return arr(int(value))
        return arr(float(value))

    def _eval_VarRef(self, body, scope, node):
        name = body["name"]["name"] if isinstance(body["name"], dict) else body["name"]
        value = scope.get(name)
        if value is None:
            raise ExportError(f"unknown variable {name!r} in an expression ({self.where(node)})")
        return self.subscript(value, body.get("subscripts") or [], scope, node)

    def _eval_FieldAccess(self, body, scope, node):
        # A component path with constant subscripts, e.g. cable.elm[iMid].frame_b.r
        name = self._component_path(node, scope)
        value = scope.get(name) if name else None
        if value is not None:
            return value
        field = body.get("field")
        base = body.get("base") or {}
        if "FunctionCall" in base:
            # rumoca writes a call's output `r` of `f(x)` as f(x).r: the output of that name
            call = base["FunctionCall"]
            function = self.functions.get(call["name"]["name"] if isinstance(call["name"], dict) else call["name"])
            outputs = [o["name"] for o in (function or {}).get("outputs") or []]
            if field in outputs:
                result = self.eval_multi(base, scope)
                items = result.items if isinstance(result, TupleValue) else [result]
                return items[outputs.index(field)]
        record = self.eval_multi(base, scope) if base else None
        if isinstance(record, RecordValue) and field in record.fields:
            return record.fields[field]
        raise self.unsupported(f"access to field {field} of {name or 'an expression'}", node)

    def _component_path(self, node: Any, scope: Scope) -> str | None:
        """The flat name a VarRef/Index/FieldAccess chain of components stands for."""
        (kind, body), = node.items()
        if kind == "VarRef":
            name = body["name"]["name"] if isinstance(body["name"], dict) else body["name"]
            subs = body.get("subscripts") or []
            return name + self._constant_subscripts(subs, scope, node) if subs else name
        if kind == "Index":
            base = self._component_path(body["base"], scope)
            return base + self._constant_subscripts(body.get("subscripts") or [], scope, node) if base else None
        if kind == "FieldAccess":
            base = self._component_path(body["base"], scope)
            return f"{base}.{body['field']}" if base else None
        return None

    def _constant_subscripts(self, subs: list, scope: Scope, node: Any) -> str:
        indices = []
        for sub in subs:
            (kind, body), = sub.items() if isinstance(sub, dict) else (("Colon", {}),)
            if kind == "Index":
                indices.append(int(body["value"]))
            elif kind == "Expr":
                indices.append(self.integer(body["expr"], scope))
            else:
                raise self.unsupported("a slice of an array of components", node)
        return "[" + ",".join(str(i) for i in indices) + "]"

    def _eval_Index(self, body, scope, node):
        return self.subscript(self.eval(body["base"], scope), body.get("subscripts") or [], scope, node)

    def _eval_Range(self, body, scope, node):
        start = self.integer(body["start"], scope)
        step = self.integer(body["step"], scope) if body.get("step") else 1
        end = self.integer(body["end"], scope)
        if step == 0:
            raise self.unsupported("a range with step 0", node)
        values = list(range(start, end + (1 if step > 0 else -1), step))
        out = np.empty((len(values),), dtype=object)
        out[:] = values
        return out

    def _eval_Tuple(self, body, scope, node):
        return TupleValue([None if element in (None, "Empty") else self.eval(element, scope)
                           for element in body["elements"]])

    def _eval_Empty(self, body, scope, node):
        return arr(None)

    def _is_reduction(self, call: dict, argument: Any, node: Any) -> bool:
        """Whether sum()/product() is a reduction ``sum(e(i) for i in u)``, element-wise for an
        array-valued e(i), rather than the sum of all elements of an array: rumoca 0.9.13 gives
        both, and ``sum({e(i) for i in u})``, the same Array or ArrayComprehension argument.
        Only the source text tells: a reduction has ``for`` at the top level of the call."""
        (kind, _), = argument.items()
        if kind not in ("Array", "ArrayComprehension"):
            return False
        text = self.sources.following(call.get("span"))
        found = None if text is None else _top_level_for(text)
        if found is None:
            raise self.unsupported(f"{call['function'].lower()}() of an array of arrays whose source text is "
                                   "unknown (a reduction works element-wise, an array is summed whole)", node)
        return found

    # -- arrays ----------------------------------------------------------------------------
    def _eval_Array(self, body, scope, node):
        elements = body["elements"]
        if not body.get("is_matrix"):
            return arr([self.eval(e, scope) for e in elements])
        rows = []
        for element in elements:
            (kind, inner), = element.items()
            blocks = inner["elements"] if kind == "Array" and inner.get("is_matrix") else [element]
            row = [_as_matrix(self.eval(b, scope)) for b in blocks]
            heights = {b.shape[0] for b in row}
            if len(heights) != 1:
                raise ExportError(f"matrix row blocks of different heights ({self.where(node)})")
            rows.append(np.concatenate(row, axis=1))
        widths = {r.shape[1] for r in rows}
        if len(widths) != 1:
            raise ExportError(f"matrix rows of different widths ({self.where(node)})")
        return np.concatenate(rows, axis=0)

    def _eval_ArrayComprehension(self, body, scope, node):
        if body.get("filter"):
            raise self.unsupported("an array comprehension with a filter", node)
        indices = body["indices"]

        def build(level: int, local: dict) -> Array:
            if level == len(indices):
                return self.eval(body["expr"], scope.with_locals(local))
            index = indices[level]
            name = index.get("name") or index.get("ident")
            values = self.eval(index["range"], scope.with_locals(local))
            return arr([build(level + 1, {**local, name: arr(v)}) for v in scalars(values)])

        return build(0, {})

    # -- operators -------------------------------------------------------------------------
    def _eval_Unary(self, body, scope, node):
        operand = self.eval(body.get("rhs") or body.get("arg"), scope)
        op = body["op"]
        if op in ("Minus", "DotMinus"):
            return _elementwise(lambda a: -a, operand)
        if op in ("Plus", "DotPlus"):
            return operand
        if op == "Not":
            return _elementwise(_not, operand)
        raise self.unsupported(f"unary operator {op}", node)

    def _eval_Binary(self, body, scope, node):
        op = body["op"]
        lhs = self.eval(body["lhs"], scope)
        rhs = self.eval(body["rhs"], scope)
        if _has_string(lhs) or _has_string(rhs):
            return self._string_operation(op, lhs, rhs, node)
        if isinstance(lhs, RecordValue) or isinstance(rhs, RecordValue):
            if op not in ("Add", "Sub") or not (isinstance(lhs, RecordValue) and isinstance(rhs, RecordValue)):
                raise self.unsupported(f"operator {op} on a record", node)
            try:
                return lhs.combine(rhs, (lambda a, b: a + b) if op == "Add" else (lambda a, b: a - b),
                                   "an equation" if op == "Sub" else "a sum")
            except ExportError as err:
                raise ExportError(f"{err} ({self.where(node)})") from None
        # rumoca 0.9.13 names the element-wise operators AddElem, SubElem, MulElem, ...
        if op in ("Add", "Sub", "AddElem", "SubElem"):
            if op in ("Add", "Sub") and lhs.shape != rhs.shape and lhs.ndim and rhs.ndim:
                raise ExportError(f"shape mismatch {lhs.shape} vs {rhs.shape} ({self.where(node)})")
            return _elementwise((lambda a, b: a + b) if op.startswith("Add") else (lambda a, b: a - b), lhs, rhs)
        if op == "Mul":
            return _modelica_mul(lhs, rhs)
        if op == "MulElem":
            return _elementwise(lambda a, b: a * b, lhs, rhs)
        if op in ("Div", "DivElem"):
            return _elementwise(_div, lhs, rhs)
        if op in ("Exp", "ExpElem"):
            if op == "Exp" and lhs.ndim == 2:
                return _matrix_power(lhs, self.integer(body["rhs"], scope))
            return _elementwise(_pow, lhs, rhs)
        if op in ("Lt", "Le", "Gt", "Ge", "Eq", "Neq"):
            if self._events_on():
                return self.events.compare(op, lhs, rhs, node)
            return _elementwise(COMPARE[op], lhs, rhs)
        if op == "And":
            return _elementwise(_and, lhs, rhs)
        if op == "Or":
            return _elementwise(_or, lhs, rhs)
        raise self.unsupported(f"binary operator {op}", node)

    def _string_operation(self, op: str, lhs: Array, rhs: Array, node) -> Array:
        """Strings are constants of the translation: concatenated, compared, and equated
        (the residual of ``s = "a"`` is 0 where s is "a", else 1: an inconsistent equation)."""
        if not (_all_strings(lhs) and _all_strings(rhs)):
            raise self.unsupported(f"operator {op} on a String and a value that is not one", node)
        if op in ("Add", "AddElem"):
            return _elementwise(lambda a, b: a + b, lhs, rhs)
        if op in ("Sub", "Neq"):
            return _elementwise(lambda a, b: float(a != b), lhs, rhs)
        if op == "Eq":
            return _elementwise(lambda a, b: float(a == b), lhs, rhs)
        raise self.unsupported(f"operator {op} on Strings", node)

    def _eval_If(self, body, scope, node):
        return self._if_chain(body["branches"], body["else_branch"], scope)

    def _if_chain(self, branches: list, else_node: Any, scope: Scope) -> Array:
        """Conditions known at translation time (parameters, loop indices) select their
        branch before the others are evaluated: the branch not taken may be invalid, like
        ``u[i+1]`` for the last ``i`` in ``{if i == n then 0 else u[i+1] for i in 1:n}``."""
        if not branches:
            return self.eval(else_node, scope)
        cond_node, value_node = branches[0]
        cond = self.scalar(cond_node, scope)
        number = to_number(cond)
        if number is not None:
            return self.eval(value_node, scope) if number else self._if_chain(branches[1:], else_node, scope)
        value = self.eval(value_node, scope)
        rest = self._if_chain(branches[1:], else_node, scope)
        if isinstance(value, RecordValue) or isinstance(rest, RecordValue):
            return _combine(value, rest, lambda a, b: _if_else(cond, a, b), "an if-expression")
        return _elementwise(lambda a, b: _if_else(cond, a, b), value, rest)

    # -- calls -----------------------------------------------------------------------------
    def _eval_BuiltinCall(self, body, scope, node):
        name = body["function"]
        args = body.get("args") or []
        if self.events is not None and name in EVENT_BUILTINS:
            return self.events.builtin(name, args, scope, node)
        if name in UNSUPPORTED_BUILTINS:
            raise self.unsupported(UNSUPPORTED_BUILTINS[name], node)
        if name in SCALAR_FUNCTIONS:
            handler = _scalar_function
        elif name in EVENT_FUNCTIONS:
            handler = _event_function
        else:
            handler = BUILTIN_CALLS.get(name)
        if handler is None:
            raise self.unsupported(f"builtin {name.lower()}()", node)
        return handler(self, BuiltinCall(name, args, scope, node, body))

    def _eval_FunctionCall(self, body, scope, node):
        name = body["name"]["name"] if isinstance(body["name"], dict) else body["name"]
        positional, named = [], {}
        for arg in body.get("args") or []:
            call = arg.get("FunctionCall") if isinstance(arg, dict) else None
            if call is not None:
                arg_name = call["name"]["name"] if isinstance(call["name"], dict) else call["name"]
                if arg_name.startswith(NAMED_ARG):
                    named[arg_name[len(NAMED_ARG):]] = self.eval(call["args"][0], scope)
                    continue
            positional.append(self.eval(arg, scope))
        if name == "String" and name not in self.functions:
            return arr(self._string_of(body, positional, named, node))
        if name == "Real" and name not in self.functions and len(positional) == 1 and not named:
            return positional[0]  # rumoca's form of the value of `redeclare Real x = 3.0`
        if self.events is not None and name == "__rumoca_sample" and len(positional) == 2:
            return arr(self.events.sample(*(scalars(a)[0] for a in positional), node))
        outputs = self.call(name, positional, named, node)
        return outputs[0] if len(outputs) == 1 else TupleValue(outputs)

    def _continuous_time(self, values: list[Array]) -> bool:
        """Whether a value depends on a continuous-time variable (or on time); without the
        list of them (``continuous``) every symbolic value counts as one."""
        symbolic = [v for x in values for v in scalars(x) if isinstance(v, ca.SX) and not v.is_constant()]
        if self.continuous is None:
            return bool(symbolic)
        return any(s.name() in self.continuous for v in symbolic for s in ca.symvar(v))

    def _string_of(self, body: dict, positional: list[Array], named: dict[str, Array], node) -> str:
        """String(x) of a value known at translation (Modelica 3.6, section 3.7.2): the type
        of x is read from a literal, or from the declaration of the variable x names."""
        if not positional or positional[0].size != 1:
            raise self.unsupported("String() of an array or without an argument", node)
        value = scalars(positional[0])[0]
        if isinstance(value, str):
            return value
        number = to_number(value)
        if number is None:
            raise self.unsupported("String() of a time-varying value", node)
        arg = (body.get("args") or [{}])[0]
        kind = None
        if "Literal" in arg:
            kind = next(iter(arg["Literal"]["value"]))
        elif "VarRef" in arg:
            ref = arg["VarRef"]["name"]
            kind = (self.types or {}).get(ref["name"] if isinstance(ref, dict) else ref)
        if kind == "Boolean":
            text = "true" if number else "false"
        elif kind == "Integer":
            text = str(int(number))
        elif kind != "Real":
            raise self.unsupported("String() of an expression whose type the builtin backend does not know "
                                   "(only of a literal or a Real, Integer or Boolean variable)", node)
        elif "format" in named:
            text = f"%{scalars(named['format'])[0]}" % number
        else:
            digits = int(self._constant_argument(named, "significantDigits", 6, node))
            text = f"{number:.{digits}g}"
        width = int(self._constant_argument(named, "minimumLength", 0, node))
        left = bool(self._constant_argument(named, "leftJustified", True, node))
        return text.ljust(width) if left else text.rjust(width)

    def call(self, name: str, positional: list[Array], named: dict[str, Array], node: Any) -> list[Value]:
        """Inline a Modelica function: run its algorithm on symbolic arguments."""
        function = self.functions.get(name)
        if function is None:
            raise self.unsupported(f"call of unknown function {name}", node)
        external = function.get("external")
        builtin = _builtin_external(external) if external else None
        if external and builtin is None:
            raise self.unsupported(f"external function {name}", node)
        self._call_depth += 1
        if self._call_depth > 50:
            raise self.unsupported(f"recursive function {name}", node)
        try:
            local: dict[str, Value] = {}
            fscope = Scope(self.scope._lookup, local)
            inputs = function["inputs"]
            if len(positional) > len(inputs):
                raise ExportError(f"too many arguments to {name} ({self.where(node)})")
            for i, inp in enumerate(inputs):
                if i < len(positional):
                    local[inp["name"]] = positional[i]
                elif inp["name"] in named:
                    local[inp["name"]] = named[inp["name"]]
                elif inp.get("default") is not None:
                    local[inp["name"]] = self.eval(inp["default"], fscope)
                else:
                    raise ExportError(f"missing argument {inp['name']} of {name} ({self.where(node)})")
            if function.get("is_constructor"):  # a record constructor: its inputs are the fields
                return [RecordValue({inp["name"]: local[inp["name"]] for inp in inputs}, name)]
            if builtin is not None:  # Modelica.Math.sin and its kind: the builtin of that name
                arguments: list[Array] = []
                for arg_name in external["arg_names"]:
                    value = local[arg_name]
                    if isinstance(value, RecordValue):
                        raise self.unsupported(f"a record argument of the external function {name}", node)
                    arguments.append(value)
                return [_elementwise(SCALAR_FUNCTIONS[builtin], *arguments)]
            for var in function.get("outputs", []) + function.get("locals", []):
                local[var["name"]] = self._initial_value(var, fscope)
            try:
                self.run(function.get("body") or [], fscope)
            except _Return:
                pass
            return [local[out["name"]] for out in function["outputs"]]
        finally:
            self._call_depth -= 1

    def _constant_argument(self, named: dict[str, Array], name: str, default: float, node: Any) -> float:
        """The number String()'s argument ``name`` is, ``default`` when it is not given."""
        if name not in named:
            return default
        number = to_number(scalars(named[name])[0])
        if number is None:
            raise self.unsupported(f"String() with a {name} that is not a constant", node)
        return number

    def _initial_value(self, var: dict, scope: Scope) -> Value:
        if var.get("default") is not None:
            return self.eval(var["default"], scope)
        if var.get("type_class") == "Record":
            if var.get("dims"):
                raise self.unsupported(f"an array of records ({var.get('name')})", var)
            return self._record_defaults(var.get("type_name") or "", scope)
        dims = []
        for dim, shape in zip(var.get("dims") or [], var.get("shape_expr") or []):
            if isinstance(shape, dict) and "Expr" in shape:
                dims.append(self.integer(shape["Expr"]["expr"], scope))
            elif isinstance(shape, dict) and "Index" in shape:
                dims.append(int(shape["Index"]["value"]))
            elif dim and dim > 0:
                dims.append(int(dim))
            else:
                return arr(None)  # size fixed by its first assignment
        return np.full(dims, 0.0, dtype=object) if dims else arr(0.0)

    def _record_defaults(self, type_name: str, scope: Scope) -> RecordValue:
        """A record variable of a function before its assignments: the fields with the
        defaults of the record's declaration (its constructor), 0 where it has none."""
        short = type_name.split(".")[-1]
        constructor = next((f for n, f in self.functions.items() if f.get("is_constructor")
                            and (n == type_name or n.endswith("." + short))), None)
        if constructor is None:
            return RecordValue({}, type_name)
        fields = {}
        for inp in constructor.get("inputs") or []:
            fields[inp["name"]] = self._initial_value(inp, scope)
        return RecordValue(fields, type_name)

    # -- algorithms ------------------------------------------------------------------------
    def run(self, statements: list, scope: Scope) -> None:
        for statement in statements:
            (kind, body), = statement.items()
            if kind == "Assignment":
                self._assign(body["comp"], self.eval(body["value"], scope), scope, statement)
            elif kind == "For":
                self._run_for(body, scope)
            elif kind == "If":
                self._run_if(body, scope, statement)
            elif kind == "While":
                self._run_while(body, scope, statement)
            elif kind == "Return":
                raise _Return()
            elif kind == "Break":
                raise _Break()
            elif kind == "Assert":
                continue  # asserts inside functions are not checked by the builtin backend
            elif kind == "FunctionCall":
                self._run_call_statement(body, scope, statement)
            elif kind == "Empty":
                continue
            else:
                raise self.unsupported(f"algorithm statement {kind}", statement)

    def _run_call_statement(self, body, scope, statement):
        # An algorithm call statement names its function and its targets by component
        # references ({"parts": [{"ident", "subs"}]}), not like a call expression.
        outputs = body.get("outputs") or []
        name = body.get("name")
        if name is None:
            name = ".".join(part["ident"] for part in body["comp"]["parts"])
        if name == "assert" and not outputs and name not in self.functions:
            return  # rumoca's form of an assert in a function (MSL's filter functions): as Assert above
        node = {"FunctionCall": {"name": name, "args": body.get("args") or [],
                                 "span": body.get("span")}}
        self.check_tuple_targets(outputs, statement)
        value = self.eval_multi(node, scope)
        values = value.items if isinstance(value, TupleValue) else [value]
        for target, val in zip(outputs, values):
            if not isinstance(target, dict) or not target.get("parts"):
                continue  # a skipped output: (, b) := f(x)
            self._assign(target, val, scope, statement)

    def _assign(self, comp: dict, value: Array, scope: Scope, node) -> None:
        parts = comp["parts"]
        if len(parts) != 1:
            record = scope.local.get(parts[0]["ident"])
            if not isinstance(record, RecordValue) or any(p.get("subs") for p in parts):
                raise self.unsupported("assignment to a field of a record that is not a variable of the "
                                       "function, or with subscripts", node)
            scope.local[parts[0]["ident"]] = record.with_field([p["ident"] for p in parts[1:]], value)
            return
        self._assign_name(parts[0]["ident"], parts[0].get("subs") or [], value, scope, node)

    def _assign_name(self, name: str, subs: list, value: Array, scope: Scope, node) -> None:
        if name not in scope.local:
            raise self.unsupported(f"assignment to {name}, which is not a variable of the function", node)
        current = scope.local[name]
        if isinstance(value, RecordValue) or isinstance(current, RecordValue):
            if subs or not isinstance(value, RecordValue):
                raise self.unsupported(f"assignment of a record to {name} that is not one", node)
            scope.local[name] = value
            return
        if not subs:
            scope.local[name] = arr(value).copy()
            return
        target = current.copy()  # copy on write: branch snapshots share arrays
        index = tuple(self._subscript_index(s, target.shape[i], scope, node) for i, s in enumerate(subs))
        target[index] = value
        scope.local[name] = target

    def _run_for(self, body, scope: Scope) -> None:
        statements = body.get("equations") or body.get("statements") or body.get("body") or []
        names = [index.get("ident") or index.get("name") for index in body["indices"]]
        saved = {n: scope.local[n] for n in names if n in scope.local}

        def loop(level: int) -> None:
            if level == len(names):
                self.run(statements, scope)
                return
            for v in scalars(self.eval(body["indices"][level]["range"], scope)):
                scope.local[names[level]] = arr(v)
                loop(level + 1)

        try:
            loop(0)
        except _Break:
            pass
        finally:
            for n in names:
                scope.local.pop(n, None)
            scope.local.update(saved)

    def _run_if(self, body, scope: Scope, node) -> None:
        blocks = [(b["cond"], b["stmts"]) for b in body.get("cond_blocks") or []]
        self._run_branches(blocks, body.get("else_block") or [], scope, node)

    def _run_branches(self, blocks, else_block, scope: Scope, node) -> None:
        if not blocks:
            self.run(else_block, scope)
            return
        cond = self.scalar(blocks[0][0], scope)
        number = to_number(cond)
        if number is not None:
            if number:
                self.run(blocks[0][1], scope)
            else:
                self._run_branches(blocks[1:], else_block, scope, node)
            return
        # A symbolic condition: run both branches on snapshots, merge with if_else.
        then_scope = Scope(scope._lookup, dict(scope.local))
        else_scope = Scope(scope._lookup, dict(scope.local))
        self.run(blocks[0][1], then_scope)
        self._run_branches(blocks[1:], else_block, else_scope, node)
        for name in scope.local:
            a, b = then_scope.local[name], else_scope.local[name]
            if a is b:
                continue
            if isinstance(a, RecordValue) or isinstance(b, RecordValue):
                try:
                    scope.local[name] = _combine(a, b, lambda x, y: _if_else(cond, x, y), "if-branches")
                except ExportError as err:
                    raise ExportError(f"{err} ({self.where(node)})") from None
                continue
            if a.shape != b.shape:
                raise self.unsupported(f"if-branches giving {name} different shapes", node)
            scope.local[name] = _elementwise(lambda x, y: _if_else(cond, x, y), a, b)

    def _run_while(self, body, scope: Scope, node) -> None:
        body = body.get("block", body)  # rumoca 0.9.13: {"While": {"block": {"cond", "stmts"}}}
        for _ in range(100000):
            cond = to_number(self.scalar(body["cond"], scope))
            if cond is None:
                raise self.unsupported("a while loop with a time-varying condition", node)
            if not cond:
                return
            try:
                self.run(body.get("stmts") or body.get("statements") or [], scope)
            except _Break:
                return
        raise self.unsupported("a while loop that does not terminate", node)

    # -- subscripts ------------------------------------------------------------------------
    def subscript(self, value: Array, subs: list, scope: Scope, node) -> Array:
        if not subs:
            return value
        if len(subs) > value.ndim:
            raise ExportError(f"too many subscripts for an array of shape {value.shape} ({self.where(node)})")
        index = tuple(self._subscript_index(s, value.shape[i], scope, node) for i, s in enumerate(subs))
        if any(isinstance(i, np.ndarray) for i in index):
            out = value
            axis = 0
            for i in index:
                if isinstance(i, slice):
                    axis += 1
                    continue
                out = np.take(out, i, axis=axis)
                if isinstance(i, np.ndarray):
                    axis += 1
            return out
        return arr(value[index])

    def _subscript_index(self, sub: Any, size: int, scope: Scope, node):
        (kind, body), = sub.items() if isinstance(sub, dict) else (("Colon", {}),)
        if kind == "Colon":
            return slice(None)
        if kind == "Index":
            i = int(body["value"])
        elif kind == "Expr":
            value = self.eval(body["expr"], scope)
            if value.ndim == 1:
                out = np.array([self._check_index(_int(v, self, node), size, node) for v in value], dtype=int)
                return out
            i = _int(value.reshape(-1)[0], self, node)
        else:
            raise self.unsupported(f"subscript kind {kind}", node)
        return self._check_index(i, size, node)

    def _check_index(self, i: int, size: int, node) -> int:
        if not 1 <= i <= size:
            raise ExportError(f"subscript {i} out of range 1..{size} ({self.where(node)})")
        return i - 1


class TupleValue:
    """The several outputs of a function call, or a tuple of equation targets."""

    def __init__(self, items: list):
        self.items = items


class _Return(Exception):
    pass


class _Break(Exception):
    pass


def _int(x: Any, ev: Evaluator, node) -> int:
    number = to_number(x)
    if number is None or number != int(number):
        raise ev.unsupported("a time-varying array subscript", node)
    return int(number)


def _as_matrix(value: Array) -> Array:
    if value.ndim == 0:
        return value.reshape(1, 1)
    if value.ndim == 1:
        return value.reshape(-1, 1)
    return value


# -- builtin calls -------------------------------------------------------------------------
@dataclass
class BuiltinCall:
    """A call of a Modelica builtin as the evaluator meets it."""

    name: str  # rumoca's name (``Size``, ``NoEvent``)
    args: list
    scope: Scope
    node: Any  # the whole expression node (for its source position)
    body: dict  # rumoca's BuiltinCall body


def _der(ev: Evaluator, call: BuiltinCall) -> Array:
    if ev.der is None:
        raise ev.unsupported("der() outside the model equations", call.node)
    return ev.der(ev.eval(call.args[0], call.scope), call.node)


def _no_event(ev: Evaluator, call: BuiltinCall) -> Array:
    """noEvent(e), smooth(p, e): e without events."""
    ev._no_event += 1
    try:
        return ev.eval(call.args[-1], call.scope)
    finally:
        ev._no_event -= 1


def _homotopy(ev: Evaluator, call: BuiltinCall) -> Array:
    return ev.eval(call.args[0], call.scope)


def _scalar_function(ev: Evaluator, call: BuiltinCall) -> Array:
    values = [ev.eval(a, call.scope) for a in call.args]
    return _elementwise(SCALAR_FUNCTIONS[call.name], *values)


def _event_function(ev: Evaluator, call: BuiltinCall) -> Array:
    """floor(), integer(), div(), mod(), ...: of numbers, or of discrete-time values."""
    name = call.name
    values = [ev.eval(a, call.scope) for a in call.args]
    nums = [[to_number(v) for v in scalars(x)] for x in values]
    if any(n is None for vs in nums for n in vs):
        if ev._continuous_time(values):
            raise ev.unsupported(f"{name.lower()}() of a time-varying argument (it generates events)", call.node)
        # of discrete-time values (pre(k) + 1): they change at events only, so does it
        return _elementwise(SYMBOLIC_EVENT_FUNCTIONS[name], *values)
    return _elementwise(lambda *xs: float(EVENT_FUNCTIONS[name](*[to_number(x) for x in xs])), *values)


def _extremum(ev: Evaluator, call: BuiltinCall) -> Array:
    """max()/min() of two values (an event where they cross, if time-varying) or of an array."""
    name = call.name
    values = [ev.eval(a, call.scope) for a in call.args]
    fn = _fmax if name == "Max" else _fmin
    if len(values) == 2 and ev._events_on():
        return _elementwise(lambda a, b: _first(ev.events.extremum(name, a, b, call.node), fn, a, b), *values)
    if len(values) == 1:
        items = scalars(values[0])
        out = items[0]
        for item in items[1:]:
            out = fn(out, item)
        return arr(out)
    return _elementwise(fn, *values)


def _reduction(ev: Evaluator, call: BuiltinCall) -> Array:
    """sum(), product() of an array or of a reduction expression."""
    name, args = call.name, call.args
    if len(args) != 1:
        raise ev.unsupported(f"{name.lower()}() with a reduction expression", call.node)
    value = ev.eval(args[0], call.scope)
    combine = (lambda a, b: a + b) if name == "Sum" else (lambda a, b: a * b)
    if value.ndim >= 2 and ev._is_reduction(call.body, args[0], call.node):
        # sum(e(i) for i in u) of array-valued e(i): element-wise over the iterations
        out = np.full(value.shape[1:], 0.0 if name == "Sum" else 1.0, dtype=object)
        for item in value:
            out = _elementwise(combine, out, item)
        return out
    total: Any = 0.0 if name == "Sum" else 1.0
    for item in scalars(value):
        total = combine(total, item)
    return arr(total)


def _size(ev: Evaluator, call: BuiltinCall) -> Array:
    value = ev.eval(call.args[0], call.scope)
    if len(call.args) == 1:
        return arr(list(value.shape))
    return arr(int(value.shape[ev.integer(call.args[1], call.scope) - 1]))


def _ndims(ev: Evaluator, call: BuiltinCall) -> Array:
    return arr(int(ev.eval(call.args[0], call.scope).ndim))


def _scalar(ev: Evaluator, call: BuiltinCall) -> Array:
    return arr(scalars(ev.eval(call.args[0], call.scope))[0])


def _vector(ev: Evaluator, call: BuiltinCall) -> Array:
    return np.array(scalars(ev.eval(call.args[0], call.scope)) + [], dtype=object).reshape(-1)


def _matrix(ev: Evaluator, call: BuiltinCall) -> Array:
    return _as_matrix(ev.eval(call.args[0], call.scope))


def _zeros_ones(ev: Evaluator, call: BuiltinCall) -> Array:
    dims = [ev.integer(a, call.scope) for a in call.args]
    return np.full(dims, 0.0 if call.name == "Zeros" else 1.0, dtype=object)


def _fill(ev: Evaluator, call: BuiltinCall) -> Array:
    value = ev.eval(call.args[0], call.scope)
    dims = [ev.integer(a, call.scope) for a in call.args[1:]]
    out = np.empty(tuple(dims) + value.shape, dtype=object)
    for idx in np.ndindex(*dims):
        out[idx] = value
    return out


def _identity(ev: Evaluator, call: BuiltinCall) -> Array:
    n = ev.integer(call.args[0], call.scope)
    return np.eye(n).astype(object)


def _diagonal(ev: Evaluator, call: BuiltinCall) -> Array:
    items = scalars(ev.eval(call.args[0], call.scope))
    out = np.zeros((len(items), len(items))).astype(object)
    for i, item in enumerate(items):
        out[i, i] = item
    return out


def _transpose(ev: Evaluator, call: BuiltinCall) -> Array:
    return ev.eval(call.args[0], call.scope).T


def _outer_product(ev: Evaluator, call: BuiltinCall) -> Array:
    a, b = (ev.eval(x, call.scope).reshape(-1) for x in call.args)
    return np.array([[ai * bj for bj in b] for ai in a], dtype=object)


def _symmetric(ev: Evaluator, call: BuiltinCall) -> Array:
    m = ev.eval(call.args[0], call.scope)
    out = m.copy()
    for i in range(m.shape[0]):
        for j in range(i):
            out[i, j] = m[j, i]
    return out


def _cross(ev: Evaluator, call: BuiltinCall) -> Array:
    a, b = (ev.eval(x, call.scope).reshape(-1) for x in call.args)
    return arr([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _skew(ev: Evaluator, call: BuiltinCall) -> Array:
    a = ev.eval(call.args[0], call.scope).reshape(-1)
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]], dtype=object)


def _cat(ev: Evaluator, call: BuiltinCall) -> Array:
    dim = ev.integer(call.args[0], call.scope)
    parts = [ev.eval(a, call.scope) for a in call.args[1:]]
    return np.concatenate(parts, axis=dim - 1)


def _linspace(ev: Evaluator, call: BuiltinCall) -> Array:
    x1, x2 = ev.scalar(call.args[0], call.scope), ev.scalar(call.args[1], call.scope)
    n = ev.integer(call.args[2], call.scope)
    return arr([x1 + (x2 - x1) * i / (n - 1) for i in range(n)])


def _semi_linear(ev: Evaluator, call: BuiltinCall) -> Array:
    x, k1, k2 = (ev.eval(a, call.scope) for a in call.args)
    return _elementwise(lambda a, b, c: _if_else(a >= 0, b * a, c * a), x, k1, k2)


# rumoca's builtin name -> its evaluation; the elementary functions (SCALAR_FUNCTIONS) and the
# event-generating ones (EVENT_FUNCTIONS) by their tables, event operators by the event context
BUILTIN_CALLS: dict[str, Callable[[Evaluator, BuiltinCall], Array]] = {
    "Der": _der, "NoEvent": _no_event, "Smooth": _no_event, "Homotopy": _homotopy,
    "Max": _extremum, "Min": _extremum, "Sum": _reduction, "Product": _reduction,
    "Size": _size, "Ndims": _ndims, "Scalar": _scalar, "Vector": _vector, "Matrix": _matrix,
    "Zeros": _zeros_ones, "Ones": _zeros_ones, "Fill": _fill, "Identity": _identity, "Diagonal": _diagonal,
    "Transpose": _transpose, "OuterProduct": _outer_product, "Symmetric": _symmetric, "Cross": _cross,
    "Skew": _skew, "Cat": _cat, "Linspace": _linspace, "SemiLinear": _semi_linear,
}


_STRING_OR_COMMENT = re.compile(r'"(?:[^"\\]|\\.)*"|//[^\n]*|/\*.*?\*/', re.S)


def _top_level_for(text: str) -> bool | None:
    """For the text after a function name, ``(args) ...``: whether ``for`` stands at the top level
    of the argument list (a reduction); None where the text is not a complete call."""
    match = re.match(r"\s*\(", text)
    if not match:
        return None
    depth, k = 0, match.end()
    while k < len(text):
        char = text[k]
        skipped = _STRING_OR_COMMENT.match(text, k)
        if skipped:
            k = skipped.end()
            continue
        if char == '"':
            return None  # an unterminated string
        if char in "([{":
            depth += 1
        elif char in ")]}":
            if depth == 0:
                return False  # the call's closing parenthesis
            depth -= 1
        elif depth == 0 and re.match(r"for\b", text[k:]) and not (text[k - 1].isalnum() or text[k - 1] == "_"):
            return True
        k += 1
    return None


def _modelica_mul(a: Array, b: Array) -> Array:
    if a.ndim == 0 or b.ndim == 0:
        return _elementwise(lambda x, y: x * y, a, b)
    if a.ndim == 1 and b.ndim == 1:
        if a.shape != b.shape:
            raise ExportError(f"vector product of sizes {a.shape[0]} and {b.shape[0]}")
        total: Any = 0.0
        for x, y in zip(a, b):
            total = total + x * y
        return arr(total)
    return arr(_matmul(a, b))


def _matmul(a: Array, b: Array) -> Array:
    a2 = a if a.ndim == 2 else a.reshape(1, -1)
    b2 = b if b.ndim == 2 else b.reshape(-1, 1)
    if a2.shape[1] != b2.shape[0]:
        raise ExportError(f"matrix product of shapes {a.shape} and {b.shape}")
    out = np.empty((a2.shape[0], b2.shape[1]), dtype=object)
    for i in range(a2.shape[0]):
        for j in range(b2.shape[1]):
            total: Any = 0.0
            for k in range(a2.shape[1]):
                total = total + a2[i, k] * b2[k, j]
            out[i, j] = total
    if a.ndim == 1:
        return out.reshape(-1)
    if b.ndim == 1:
        return out.reshape(-1)
    return out


def _matrix_power(m: Array, n: int) -> Array:
    if n < 0:
        raise ExportError("negative matrix power")
    out = np.eye(m.shape[0]).astype(object)
    for _ in range(n):
        out = _matmul(out, m)
    return out


def _div(a, b):
    na, nb = to_number(a), to_number(b)
    if na is not None and nb is not None:
        return na / nb if nb != 0 else (math.copysign(math.inf, na) if na else math.nan)
    return a / b


def _pow(a, b):
    na, nb = to_number(a), to_number(b)
    if na is not None and nb is not None:
        try:
            return na ** nb if not (na < 0 and nb != int(nb)) else math.nan
        except (OverflowError, ZeroDivisionError):
            return math.inf
    if nb is not None and nb == int(nb) and 0 <= nb <= 4:
        out = 1.0
        for _ in range(int(nb)):
            out = out * a
        return out
    if nb is not None:
        return ca.power(a, nb)
    return ca.power(a, b)


def _fmax(a, b):
    na, nb = to_number(a), to_number(b)
    if na is not None and nb is not None:
        return max(na, nb)
    return ca.fmax(a, b)


def _fmin(a, b):
    na, nb = to_number(a), to_number(b)
    if na is not None and nb is not None:
        return min(na, nb)
    return ca.fmin(a, b)


def _first(value, fn, *args):
    """``value`` unless it is None, else ``fn(*args)``."""
    return fn(*args) if value is None else value


def _if_else(cond, a, b):
    number = to_number(cond)
    if number is not None:
        return a if number else b
    return ca.if_else(cond, a, b)


def _cmp(num_fn, sx_fn):
    def fn(a, b):
        na, nb = to_number(a), to_number(b)
        if na is not None and nb is not None:
            return 1.0 if num_fn(na, nb) else 0.0
        return sx_fn(a, b)

    return fn


COMPARE = {
    "Lt": _cmp(lambda a, b: a < b, lambda a, b: a < b),
    "Le": _cmp(lambda a, b: a <= b, lambda a, b: a <= b),
    "Gt": _cmp(lambda a, b: a > b, lambda a, b: a > b),
    "Ge": _cmp(lambda a, b: a >= b, lambda a, b: a >= b),
    "Eq": _cmp(lambda a, b: a == b, lambda a, b: a == b),
    "Neq": _cmp(lambda a, b: a != b, lambda a, b: a != b),
}


def _and(a, b):
    na, nb = to_number(a), to_number(b)
    if na is not None and nb is not None:
        return 1.0 if (na and nb) else 0.0
    if na is not None:
        return b if na else 0.0
    if nb is not None:
        return a if nb else 0.0
    return ca.logic_and(a, b)


def _or(a, b):
    na, nb = to_number(a), to_number(b)
    if na is not None and nb is not None:
        return 1.0 if (na or nb) else 0.0
    if na is not None:
        return 1.0 if na else b
    if nb is not None:
        return 1.0 if nb else a
    return ca.logic_or(a, b)


def _not(a):
    na = to_number(a)
    if na is not None:
        return 0.0 if na else 1.0
    return ca.logic_not(a)


def _find_span(node: Any) -> dict | None:
    """The first span found in an expression tree (depth-first)."""
    stack = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            span = item.get("span")
            if isinstance(span, dict) and "start" in span:
                return span
            stack.extend(reversed([v for v in item.values() if isinstance(v, (dict, list))]))
        elif isinstance(item, list):
            stack.extend(reversed(item))
    return None


def _find_name(node: Any) -> str | None:
    stack = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            if "VarRef" in item and isinstance(item["VarRef"], dict):
                name = item["VarRef"].get("name")
                return name.get("name") if isinstance(name, dict) else name
            stack.extend(v for v in item.values() if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend(item)
    return None
