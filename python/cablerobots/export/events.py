"""Events of the builtin exporter: relations, discrete variables, when-clauses, samples.

rumoca lowers a model's event constructs into its DAE: ``f_c`` defines a condition array
(``c[k] = h <= 0``, ``c[k] = sample(0, Ts)``, ...), when-clauses become guarded equations in
``f_z`` (discrete Reals, and ``guarded reinit(x)``) and ``f_m`` (Integers, Booleans) whose guards
read ``c[k] and not pre(c[k])``, and ``pre(v)`` is a reference to ``__pre__.v``.

Modelica semantics, as the FMU implements them:

- every relation on time-varying values (and ``max``/``min`` of them, ``sample``) is a *held
  condition*: between events it keeps the value it had at the last event (``r`` below); at an
  event it is evaluated afresh ("live"). A relation of states or inputs has an event indicator
  ``lhs - rhs`` (FMI state event); one of time alone, affine in time, is a time event whose
  instant is known in advance (right-limit semantics at that instant: ``time > t0`` is true at
  ``t0``); one of discrete variables only changes at events. ``noEvent``/``smooth`` and
  function bodies evaluate relations directly, without events.
- at an event the FMU iterates: with the discrete values ``d`` of the previous iteration as
  ``pre(d)`` and the held conditions ``r`` as ``pre`` of the conditions, it solves the whole
  system (continuous and discrete equations together, relations live, the equations index
  reduction differentiated included) for the new ``d``, applies ``reinit``, and repeats until
  nothing changes (``cr_event`` in the C code). A discrete variable in an algebraic loop (a
  when-guard reading the variable it assigns, an ideal diode's ``off = s < 0``) is torn: in the
  loop it takes its previous iterate (the ``d`` input), so the iteration converges to the
  loop's fixed point. ``pre(d)`` is an input of its own: during initialisation it stays at the
  values the start values and initial equations give.
- a relation whose indicator is exactly zero at an event takes the value it has just after it,
  by the direction its indicator leaves zero (``cr_rate``, the indicators' time derivatives),
  in every iteration: no importer's root finder would see that switch.
- ``initial()`` is true in the initialisation iteration only, ``pre(initial())`` also in the
  first iteration after it; a when-clause does not fire at initialisation unless its condition
  is ``initial()``. An entry of rumoca's condition array that reads pre() (``pre(b)``,
  ``edge(c)``) has a held value of its own, its value at the previous iteration (its pre()).

Three evaluation modes of the model's expressions: ``CONT`` (continuous time: conditions are
the held symbols, ``pre(v) = v``), ``EVENT`` (conditions live, ``pre(d)`` the previous
iteration) and ``PRE`` (the value of an expression before the event: held conditions, ``pre``
values of discrete variables).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from ..errors import ExportError, UnsupportedConstructError
from . import blt
from .expressions import COMPARE, Array, Evaluator, _and, _elementwise, _if_else, _not, arr, scalars, to_number
from .model import DISCRETE_CHANGE, SAMPLE, STATE_EVENT, TIME_EVENT, Condition, EventSystem, ScalarVariable

CONT, EVENT, PRE = "continuous", "event", "pre"
PRE_PREFIX = "__pre__."
SAMPLE_FUNCTION = "__rumoca_sample"

class EventContext:
    """Hooks of the expression evaluator for event constructs, and their registry."""

    def __init__(self, sources, where, varying: list[ca.SX], env_lookup):
        self.sources = sources
        self._env = env_lookup  # name -> the translator's value (states, algebraics, d)
        self._where = where  # node -> "File.mo:LINE"
        self.mode = CONT
        self.conditions: list[Condition] = []
        self._keys: dict[tuple, int] = {}
        self.initial = ca.SX.sym("initial()")
        # pre(initial()): true in the initialisation and in the first iteration after it
        self.pre_initial = ca.SX.sym("pre(initial())")
        self.pre_env: dict[str, Array] = {}  # discrete variable -> its pre() symbols
        self.condition_array: str | None = None  # rumoca's name of the condition array
        self.condition_nodes: list[Any] = []  # f_c[k] right-hand sides
        self._condition_values: dict[str, Array] = {}
        self._evaluator: Evaluator | None = None  # set by the translator once its evaluator exists
        self._varying = varying  # symbols that make an expression time-varying
        self._varying_names: set[str] | None = None
        # pre() of continuous variables at an event: markers, so that a relation of them is
        # known for the pre() of the relation (its held value); elsewhere pre(v) = v
        self._markers: dict[str, tuple[ca.SX, Any]] = {}  # marker name -> (marker, variable)
        # entries of the condition array that read pre() (``pre(b)``, ``c[2] and not pre(c[2])``):
        # their own pre() is their value at the previous event iteration, a held condition
        self._slot_entries: set[int] | None = None
        self._entry_slots: dict[int, Condition] = {}

    # -- registry ----------------------------------------------------------------------------
    def is_varying(self, value: Any) -> bool:
        if to_number(value) is not None or not isinstance(value, ca.SX):
            return False
        if self._varying_names is None:  # the variables, and the conditions (they change at events)
            self._varying_names = {s.name() for s in self._varying} | \
                {c.held.name() for c in self.conditions} | {c.live.name() for c in self.conditions}
        return any(s.name() in self._varying_names for s in ca.symvar(value))

    def _new(self, key: tuple, node: Any, **kw) -> Condition:
        index = len(self.conditions)
        text = (self.sources.text(_span(node)) or "").strip() or key[0]
        cond = Condition(index, ca.SX.sym(f"cond[{index + 1}]"), ca.SX.sym(f"live[{index + 1}]"),
                         self._where(node), " ".join(text.split()), **kw)
        self.conditions.append(cond)
        self._keys[key] = index
        self._varying_names = None
        return cond

    def _value(self, cond: Condition) -> ca.SX:
        return cond.live if self.mode == EVENT else cond.held

    def _held_form(self, value: Any) -> Any:
        """An expression with the live placeholders of inner conditions replaced by their held
        symbols (the form conditions are stored and compared in)."""
        if not isinstance(value, ca.SX) or not self.conditions:
            return value
        live = ca.vertcat(*[c.live for c in self.conditions])
        held = ca.vertcat(*[c.held for c in self.conditions])
        return ca.substitute(value, live, held)

    def relation(self, op: str, a: Any, b: Any, node: Any) -> Any:
        """A relation on scalars where either side is time-varying: its held condition."""
        a, b = self._held_form(a), self._held_form(b)
        key = (op, str(a), str(b))
        index = self._keys.get(key)
        cond = self.conditions[index] if index is not None else self._new(key, node, op=op, lhs=a, rhs=b)
        return self._value(cond)

    def sample(self, start: Any, interval: Any, node: Any) -> Any:
        for what, value in (("start", start), ("interval", interval)):
            if self.is_varying(value):
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: sample() with a time-varying {what} ({self._where(node)})")
        number = to_number(interval)
        if number is not None and not number > 0:
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: sample() with interval {number:g} <= 0 ({self._where(node)})")
        key = ("sample", str(start), str(interval))
        index = self._keys.get(key)
        cond = self.conditions[index] if index is not None else self._new(
            key, node, start=start, interval=interval, kind=SAMPLE)
        return self._value(cond)

    # -- pre() of continuous variables -------------------------------------------------------
    def _marked(self, name: str, value: Array) -> Array:
        out = np.empty(value.shape, dtype=object)
        for idx in np.ndindex(value.shape):
            v = value[idx]
            if not self.is_varying(v):
                out[idx] = v
                continue
            key = f"pre:{name}{list(idx) if idx else ''}"
            if key not in self._markers:
                self._markers[key] = (ca.SX.sym(key), v)
            out[idx] = self._markers[key][0]
        return out

    def _has_marker(self, value: Any) -> bool:
        return bool(self._markers) and isinstance(value, ca.SX) and \
            any(s.name() in self._markers for s in ca.symvar(value))

    def unmark(self, value: Any) -> Any:
        """pre(v) = v for a continuous variable (its left limit at the event)."""
        if not self._has_marker(value):
            return value
        markers = list(self._markers.values())
        return ca.substitute(ca.SX(value), ca.vertcat(*[m for m, _ in markers]), ca.vertcat(*[v for _, v in markers]))

    # -- evaluator hooks ---------------------------------------------------------------------
    def compare(self, op: str, lhs: Array, rhs: Array, node: Any) -> Array:
        fn = COMPARE[op]

        def one(a, b):
            if self._has_marker(a) or self._has_marker(b):
                # rumoca writes pre(u > 0.5) as pre(u) > 0.5: the relation before the event
                saved, self.mode = self.mode, PRE
                try:
                    return self.relation(op, self.unmark(a), self.unmark(b), node)
                finally:
                    self.mode = saved
            if self.is_varying(a) or self.is_varying(b):
                return self.relation(op, a, b, node)
            return fn(a, b)

        return _elementwise(one, lhs, rhs)

    def extremum(self, name: str, a: Any, b: Any, node: Any) -> Any:
        """max(a, b) / min(a, b) of time-varying values: an event at a == b."""
        if not (self.is_varying(a) or self.is_varying(b)):
            return None
        above = self.relation("Gt", a, b, node)
        return _if_else(above, a, b) if name == "Max" else _if_else(above, b, a)

    @property
    def evaluator(self) -> Evaluator:
        """The evaluator of the model equations whose event hooks this context is."""
        if self._evaluator is None:
            raise AssertionError("the event context is used before the translator set its evaluator")
        return self._evaluator

    @evaluator.setter
    def evaluator(self, evaluator: Evaluator) -> None:
        self._evaluator = evaluator

    def builtin(self, name: str, args: list, scope, node: Any) -> Array | None:
        """Pre, Edge, Change, Initial, Sample; None for other builtins."""
        ev = self.evaluator
        if name == "Initial":
            return arr({CONT: 0.0, EVENT: self.initial, PRE: self.pre_initial}[self.mode])
        if name == "Sample":
            if len(args) != 2:
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: sample() with {len(args)} arguments (clocks) "
                    f"({self._where(node)})")
            return arr(self.sample(ev.scalar(args[0], scope), ev.scalar(args[1], scope), node))
        if name not in ("Pre", "Edge", "Change"):
            return None
        value = ev.eval(args[0], scope)
        before = self.pre(args[0], scope)
        if name == "Pre":
            return before
        if name == "Edge" and isinstance(node, dict) and (node.get("BuiltinCall") or {}).get(WHEN_GUARD):
            # a when-clause fires at initialisation only by initial(): there pre(c) is c
            before = _elementwise(lambda now, old: _if_else(self.initial, now, old), value, before) \
                if self.mode == EVENT else before
        if name == "Edge":
            return _elementwise(lambda a, b: _and(a, _not(b)), value, before)
        return _elementwise(COMPARE["Neq"], value, before)

    def pre(self, node: Any, scope) -> Array:
        """The value of an expression before the event (its value itself in continuous time)."""
        if self.mode == CONT:
            return self.evaluator.eval(node, scope)
        saved, self.mode = self.mode, PRE
        try:
            return self.evaluator.eval(node, scope)
        finally:
            self.mode = saved

    def lookup(self, name: str) -> Array | None:
        """Names whose value depends on the mode: ``__pre__.v``, the condition array, and
        discrete variables inside pre()."""
        if name.startswith(PRE_PREFIX):
            base = name[len(PRE_PREFIX):]
            if base == self.condition_array:
                return self._conditions_pre()
            if self.mode == CONT:
                return self._env(base)
            if base in self.pre_env:
                return self.pre_env[base]
            value = self._env(base)
            return self._marked(base, value) if self.mode == EVENT and value is not None else value
        if name == self.condition_array:
            return self._conditions(self.mode)
        if self.mode == PRE and name in self.pre_env:
            return self.pre_env[name]
        return None

    # -- rumoca's condition array -------------------------------------------------------------
    def _conditions(self, mode: str) -> Array:
        if mode in self._condition_values:
            return self._condition_values[mode]
        slots = self._slots()
        saved, self.mode = self.mode, mode
        try:
            values = np.empty(len(self.condition_nodes), dtype=object)
            self._condition_values[mode] = values  # references to earlier entries
            for k in _dependency_order(self.condition_nodes, self.condition_array):
                if mode == PRE and k in slots:
                    values[k] = self._entry_slot(k).held
                    continue
                values[k] = scalars(self.evaluator.eval(self.condition_nodes[k]))[0]
                if mode == EVENT and k in slots:
                    self._entry_slot(k).value = values[k]  # relations live (placeholders), pre() held
            return values
        finally:
            self.mode = saved

    def _slots(self) -> set[int]:
        """The entries of the condition array that read pre() of a variable or of the array."""
        if self._slot_entries is None:
            self._slot_entries = set()
            for k, node in enumerate(self.condition_nodes):
                if _calls(node, ("Pre", "Edge", "Change")):  # a when-condition as written
                    self._slot_entries.add(k)
                for name in _var_refs(node):
                    if not name.startswith(PRE_PREFIX):
                        continue
                    base = name[len(PRE_PREFIX):]
                    value = self._env(base)
                    if base == self.condition_array or (value is not None and any(
                            self.is_varying(v) for v in scalars(arr(value)))):
                        self._slot_entries.add(k)
        return self._slot_entries

    def _entry_slot(self, k: int) -> Condition:
        if k not in self._entry_slots:
            self._entry_slots[k] = self._new(("entry", k), self.condition_nodes[k], kind=DISCRETE_CHANGE)
        return self._entry_slots[k]

    def _conditions_pre(self) -> Array:
        if self.mode == CONT:
            return self._conditions(CONT)
        if self.mode == PRE:
            return self._conditions(PRE)
        live = self._conditions(EVENT)
        before = self._conditions(PRE)
        # At initialisation a when-clause does not fire: pre(c) is taken equal to c (where c is
        # known yet: an entry that reads pre() of a later one keeps the value before).
        return _elementwise(lambda now, old: old if now is None else _if_else(self.initial, now, old), live, before)

    def complete_entries(self) -> None:
        """Evaluate every entry of the condition array at the event (the values of its slots)."""
        if self.condition_nodes:
            saved, self.mode = self.mode, EVENT
            try:
                self._conditions(EVENT)
            finally:
                self.mode = saved

    def reset_mode_cache(self) -> None:
        self._condition_values.clear()


def _dependency_order(nodes: list, array: str | None) -> list[int]:
    """Indices of the condition array in an order where every entry comes after the entries
    it reads, and, where that closes no cycle, after those whose pre() it reads (pre(c) at
    initialisation is c)."""
    deps, soft = [], []
    for node in nodes:
        found: set[int] = set()
        found_pre: set[int] = set()
        for ref in _refs(node):
            name = ref.get("name")
            name = name.get("name") if isinstance(name, dict) else name
            if name not in (array, PRE_PREFIX + str(array)):
                continue
            for sub in ref.get("subscripts") or []:
                if isinstance(sub, dict) and "Index" in sub:
                    (found if name == array else found_pre).add(int(sub["Index"]["value"]) - 1)
        deps.append({j for j in found if 0 <= j < len(nodes)})
        soft.append({j for j in found_pre if 0 <= j < len(nodes)} - found)
    order: list[int] = []
    state = [0] * len(nodes)

    def visit(k: int) -> None:
        if state[k] == 2:
            return
        if state[k] == 1:
            raise UnsupportedConstructError("unsupported Modelica construct: conditions that depend on each other")
        state[k] = 1
        for j in sorted(deps[k]):
            visit(j)
        for j in sorted(soft[k]):
            if state[j] == 0 and not _reaches(deps, soft, j, k):
                visit(j)
        state[k] = 2
        order.append(k)

    for k in range(len(nodes)):
        visit(k)
    return order


def _reaches(deps: list[set[int]], soft: list[set[int]], start: int, target: int) -> bool:
    """Whether entry ``start`` reads ``target`` (directly, through others or their pre())."""
    seen, stack = set(), [start]
    while stack:
        k = stack.pop()
        if k == target:
            return True
        if k in seen:
            continue
        seen.add(k)
        stack.extend(deps[k] | soft[k])
    return False


def _refs(node: Any):
    """Every VarRef body in an expression tree."""
    stack = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            ref = item.get("VarRef")
            if isinstance(ref, dict):
                yield ref
            stack.extend(v for v in item.values() if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend(item)


def _calls(node: Any, functions: tuple[str, ...]) -> bool:
    """Whether an expression tree calls one of these builtins."""
    stack = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            call = item.get("BuiltinCall")
            if isinstance(call, dict) and call.get("function") in functions:
                return True
            stack.extend(v for v in item.values() if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend(item)
    return False


def _var_refs(node: Any) -> list[str]:
    names = []
    for ref in _refs(node):
        name = ref.get("name")
        names.append(str(name.get("name")) if isinstance(name, dict) else str(name))
    return names


WHEN_GUARD = "__cablerobots_when_guard"


def with_edges(node: Any, array: str | None, when_guard: bool = False) -> Any:
    """``c and not c'`` as rumoca writes edge(c) where it loses the pre(): ``c'`` is ``c`` with
    its variables in pre() (``time >= t0 and not time >= pre(t0)``) or ``c`` itself (a literal
    bound, or edge(b) of a Boolean b given by an equation, inlined), which would never be true.
    Rewritten to edge(c): c's value against its value before. ``when_guard``: the guard of a
    when-equation (rumoca's, for a condition it has from an if-expression), which does not fire
    at initialisation."""
    if isinstance(node, list):
        return [with_edges(v, array, when_guard) for v in node]
    if not isinstance(node, dict):
        return node
    body = node.get("Binary")
    if isinstance(body, dict) and body.get("op") == "And":
        negated = (body.get("rhs") or {}).get("Unary") or {}
        first = body.get("lhs")
        if negated.get("op") == "Not" and array not in {n.split("[")[0] for n in _var_refs(first)} \
                and _shape(negated.get("rhs"), strip_pre=True) == _shape(first, strip_pre=False):
            return {"BuiltinCall": {"function": "Edge", "args": [first], WHEN_GUARD: when_guard,
                                    "span": body.get("span")}}
    return {k: with_edges(v, array, when_guard) for k, v in node.items()}


def _shape(node: Any, strip_pre: bool) -> Any:
    """An expression tree without its source positions (pre() dropped from names if asked)."""
    if isinstance(node, list):
        return tuple(_shape(v, strip_pre) for v in node)
    if not isinstance(node, dict):
        return node
    ref = node.get("VarRef")
    if isinstance(ref, dict):
        name = ref.get("name")
        name = str(name.get("name")) if isinstance(name, dict) else str(name)
        if strip_pre and name.startswith(PRE_PREFIX):
            name = name[len(PRE_PREFIX):]
        return ("VarRef", name, _shape(ref.get("subscripts") or [], strip_pre))
    return tuple(sorted((k, _shape(v, strip_pre)) for k, v in node.items()
                        if k not in ("span", "source_span", "component_ref", "def_id")))


def _span(node: Any):
    from .expressions import _find_span

    return _find_span(node)


def classify(conditions: list[Condition], cont_values: ca.SX, cont_solution: ca.SX, t: ca.SX,
             continuous: ca.SX, discrete: ca.SX, pre: ca.SX) -> None:
    """Kind, indicator and event instant of every relation, from its continuous-time form
    (``cont_values``: the unknowns of the continuous system; ``cont_solution``: their solution)."""
    for cond in conditions:
        if cond.kind == SAMPLE:
            cond.event_time = ca.SX(cond.start)
            continue
        if cond.op is None:  # a when-condition slot: changes at events only
            continue
        g = ca.SX(cond.lhs) - ca.SX(cond.rhs)
        if cont_values.numel():
            g = ca.substitute(g, cont_values, cont_solution)
        if pre.numel():
            g = ca.substitute(g, pre, discrete)
        if continuous.numel() and ca.depends_on(g, continuous):
            cond.kind, cond.indicator = STATE_EVENT, g
            continue
        if not ca.depends_on(g, t):
            cond.kind = DISCRETE_CHANGE
            continue
        slope = ca.jacobian(g, t)
        others = ca.vertcat(discrete, *[c.held for c in conditions]) if discrete.numel() or conditions else None
        if ca.depends_on(slope, t) or (others is not None and ca.depends_on(g, others)) or cond.op in ("Eq", "Neq"):
            cond.kind, cond.indicator = STATE_EVENT, g  # e.g. sin(time) > 0: located like a state event
            continue
        cond.kind = TIME_EVENT
        cond.event_time = ca.substitute(t - g / slope, t, ca.SX(0))
        cond.indicator = g


def live_values(conditions: list[Condition], flags: ca.SX, t: ca.SX) -> list[ca.SX]:
    """The value of every condition at an event, in the symbols of the event system (inner
    conditions live too). ``flags[1 + k]``: time event k is due now / sample k fires now /
    state event k reached its crossing exactly (1: true, 2: false past it). When-condition
    slots come last: their values read the relations live (but other slots held: their pre())."""
    out: dict[int, ca.SX] = {}  # condition index -> its value
    held = [c.held for c in conditions]
    relations = [c for c in conditions if c.op is not None or c.kind == SAMPLE]
    for cond in relations:
        due = flags[1 + cond.index]
        if cond.kind == SAMPLE:
            out[cond.index] = due
            continue
        lhs, rhs = ca.SX(cond.lhs), ca.SX(cond.rhs)
        done = [c.index for c in relations if c.index in out]
        if done:
            prior = ca.vertcat(*[held[k] for k in done])
            now = ca.vertcat(*[out[k] for k in done])
            lhs, rhs = ca.substitute(lhs, prior, now), ca.substitute(rhs, prior, now)
        assert cond.op is not None  # a relation: samples, the others without op, are handled above
        value = COMPARE[cond.op](lhs, rhs)
        if cond.kind == STATE_EVENT:
            # flag 1/2: the indicator is exactly zero and the relation takes its value just past
            # it, true/false (a master's root finder stopped on the zero, or the indicator's
            # direction there; see ev_exact_zeros in c/fmu_events.c)
            value = ca.if_else(due == 1, 1, ca.if_else(due == 2, 0, value))
        if cond.kind == TIME_EVENT:
            # at its instant a time relation takes the value it has just after it
            value = ca.if_else(due, _right_limit(cond, t), value)
        out[cond.index] = ca.SX(value)
    if relations:
        placeholders = ca.vertcat(*[c.live for c in relations])
        now = ca.vertcat(*[out[c.index] for c in relations])
    for cond in conditions:
        if cond.index not in out:
            value = ca.SX(cond.value if cond.value is not None else cond.held)
            out[cond.index] = ca.substitute(value, placeholders, now) if relations else value
    return [out[k] for k in range(len(conditions))]


def _right_limit(cond: Condition, t: ca.SX) -> ca.SX:
    slope = ca.jacobian(cond.indicator_expr(), t)
    if cond.op in ("Gt", "Ge"):
        return ca.SX(slope > 0)
    if cond.op in ("Lt", "Le"):
        return ca.SX(slope < 0)
    return ca.SX(1.0 if cond.op == "Neq" else 0.0)


# -- the event system of a translated model ------------------------------------------------
REINIT_ORIGIN = "guarded reinit("
WHEN_ORIGIN = "guarded when"


@dataclass
class EventInputs:
    """What the event system of a model is built from (the translator gives it, after the
    continuous system and the initialisation are solved)."""

    dae: dict  # rumoca's DAE
    types: dict[str, str]  # base type of every variable (Real, Integer, Boolean, String)
    context: EventContext
    evaluator: Evaluator  # of the model equations, with the hooks of ``context``
    t: ca.SX
    x: list[ca.SX]  # states
    xd: list[ca.SX]  # their derivatives
    z: list[ca.SX]  # algebraic variables and outputs
    u: list[ca.SX]  # inputs
    internal: list[ca.SX]  # unknowns of index reduction that are no FMU variables
    discrete: list[ca.SX]  # discrete variables
    pre: list[ca.SX]  # their pre() symbols
    variables: list[ScalarVariable]
    derived_equations: list[blt.Equation]  # the equations index reduction added (differentiated)
    discrete_init: dict[str, ca.SX]  # discrete variable -> its value from the initial equations
    # the scalar equations of a DAE equation list (and its structured for-equations), of one
    # equation, and an equation's left-hand side (``x``, ``x[2]``), all through ``evaluator``
    equations: Callable[[list, list], list[blt.Equation]]
    scalar_equations: Callable[[dict], list[blt.Equation]]
    target: Callable[[str, dict], Array]
    # discrete variables no equation assigns (parameters computed at initialisation, fixed = false)
    held: frozenset[str] = frozenset()


def check_discrete_equations(model: EventInputs, entries: list) -> None:
    """A discrete variable given by an equation (not a when-clause) must only change at events:
    its right-hand side in continuous time may not read states, inputs or time directly
    (``b = noEvent(x > 0.5)`` would change between events)."""
    continuous = ca.vertcat(model.t, *model.x, *model.u, *model.xd, *model.z)
    for eq in entries:
        if str(eq.get("origin", "")).startswith((WHEN_ORIGIN, REINIT_ORIGIN)) or not eq.get("lhs"):
            continue
        target = eq["lhs"].get("name") if isinstance(eq["lhs"], dict) else eq["lhs"]
        value = model.evaluator.eval(eq["rhs"])
        if any(isinstance(v, ca.SX) and ca.depends_on(v, continuous) for v in scalars(value)):
            base = str(target).split("[")[0]
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: {model.types.get(base, 'discrete')} variable {target} is given "
                "a value that changes between events (noEvent() or a function of continuous variables) "
                f"({model.evaluator.where(eq['rhs'])})")


def initial_discrete(discrete: list[ca.SX], equations: list) -> list[ca.SX]:
    """The discrete variables that initial equations fix (``initial equation heat = false``):
    unknowns of the initialisation problem (pre(v) = v there)."""
    if not discrete:
        return []
    names = {s.name() for e in equations for s in ca.symvar(e.residual)}
    return [d for d in discrete if d.name() in names]


def build_event_system(model: EventInputs, cont_unknowns: list, cont_solution: list) -> EventSystem | None:
    """Evaluate the model in event mode, solve it for the discrete variables, and collect
    conditions, indicators and time events. None for a model without events."""
    ctx = model.context
    dae = model.dae
    discrete = list(model.discrete)
    if not ctx.conditions and not discrete and not (dae.get("f_z") or dae.get("f_m")):
        return None
    check_discrete_equations(model, (dae.get("f_z") or []) + (dae.get("f_m") or []))
    ctx.mode = EVENT
    ctx.reset_mode_cache()
    try:
        equations = model.equations(dae.get("f_x") or [], dae.get("structured_equations") or [])
        reinits: list[tuple[int, Any]] = []
        assignments: list[Assignment] = []
        for eq in (dae.get("f_z") or []) + (dae.get("f_m") or []):
            if str(eq.get("origin", "")).startswith(REINIT_ORIGIN):
                reinits += _reinit(model, eq)
                continue
            eq = {**eq, "rhs": with_edges(eq["rhs"], ctx.condition_array,
                                          when_guard=str(eq.get("origin", "")).startswith(WHEN_ORIGIN))}
            found = _assignments(model, eq, discrete)
            if found is None:
                equations += model.scalar_equations(eq)
            else:
                assignments += found
        # parameters computed at initialisation (fixed = false) keep their value at events
        assignments += [Assignment(d, pre, "parameter computed at initialisation", d.name())
                        for d, pre in zip(discrete, model.pre) if d.name().split("[")[0] in model.held]
        ctx.complete_entries()  # every when-condition slot has its value at the event
    finally:
        ctx.mode = CONT
        ctx.reset_mode_cache()
    conditions = ctx.conditions
    held, placeholders = _vec([c.held for c in conditions]), _vec([c.live for c in conditions])
    # The equations index reduction added, in event mode: relations live (their held symbols,
    # constant in continuous time, are all the differentiation saw of them).
    equations += [blt.Equation(ca.substitute(e.residual, held, placeholders) if conditions else e.residual,
                               e.origin, e.where) for e in model.derived_equations]
    equations = [blt.Equation(ctx.unmark(e.residual), e.origin, e.where) for e in equations]
    assignments = [Assignment(a.target, ctx.unmark(a.value), a.origin, a.where) for a in assignments]
    reinits = [(k, ctx.unmark(value)) for k, value in reinits]
    cont_values = _vec(cont_unknowns)
    classify(conditions, cont_values, _vec(cont_solution), model.t, _vec(model.x + model.u),
             _vec(discrete), _vec(model.pre))
    flags = _vec([ctx.initial] + [ca.SX.sym(f"due[{c.index + 1}]") for c in conditions] + [ctx.pre_initial])
    live = _vec(live_values(conditions, flags, model.t))
    if conditions:
        equations = [blt.Equation(ca.substitute(e.residual, placeholders, live), e.origin, e.where)
                     for e in equations]
        assignments = [Assignment(a.target, ca.substitute(ca.SX(a.value), placeholders, live), a.origin, a.where)
                       for a in assignments]
    continuous = model.xd + model.z + model.internal
    names = [v.name for v in model.variables if v.role == "derivative"] + \
        [v.name for v in model.variables if v.role in ("algebraic", "output")] + \
        [s.name() for s in model.internal] + [v.name for v in model.variables if v.role == "discrete"]
    known, values, torn = _solve_event_equations(equations, assignments, continuous, discrete, names)

    def solved(expr: Any) -> ca.SX:
        expr = ca.SX(expr)
        if conditions:
            expr = ca.substitute(expr, placeholders, live)
        return ca.substitute(expr, known, values) if known.numel() else expr

    x_new = list(model.x)
    for k, value in reinits:
        x_new[k] = x_new[k] + (solved(value) - model.x[k])
    d_new = [torn[d.name()] if d.name() in torn else solved(d) for d in discrete]
    indicators = [c for c in conditions if c.kind == STATE_EVENT]
    indicator_values = _vec([ca.substitute(c.indicator_expr(), cont_values, _vec(cont_solution))
                             if cont_values.numel() else c.indicator_expr() for c in indicators])
    xdot = _vec(cont_solution[:len(model.xd)])
    x = _vec(model.x)
    rates = ca.jacobian(indicator_values, model.t) if indicator_values.numel() else ca.SX(0, 1)
    if x.numel() and indicator_values.numel():
        rates = rates + ca.jtimes(indicator_values, x, xdot)
    times = [c.event_time if c.kind in (TIME_EVENT, SAMPLE) else ca.SX(np.nan) for c in conditions]
    intervals = [ca.SX(c.interval) if c.kind == SAMPLE else ca.SX(0) for c in conditions]
    return EventSystem(
        conditions=conditions,
        discrete=_vec(discrete),
        pre=_vec(model.pre),
        held=held,
        flags=flags,
        x_new=_vec(x_new),
        d_new=_vec(d_new),
        r_new=_vec([solved(live[k]) for k in range(live.numel())]),
        indicators=indicator_values,
        indicator_rates=ca.densify(ca.SX(rates)),
        indicator_conditions=[c.index for c in indicators],
        event_times=_vec(times),
        sample_intervals=_vec(intervals),
        d_init=_vec([model.discrete_init.get(d.name(), d) for d in discrete]),
    )


@dataclass
class Assignment:
    """A discrete variable given explicitly (``d = expr``: when-equations, Boolean equations)."""

    target: ca.SX
    value: Any
    origin: str
    where: str


def _assignments(model: EventInputs, eq: dict, discrete: list[ca.SX]) -> list[Assignment] | None:
    """The scalar assignments ``d = value`` of an equation whose left-hand side names discrete
    variables; None for any other equation."""
    target = eq.get("lhs")
    if not target:
        return None
    name = target.get("name") if isinstance(target, dict) else target
    if not isinstance(name, str):
        return None
    names = {d.name() for d in discrete}
    lhs = scalars(model.target(name, eq))
    if not all(isinstance(v, ca.SX) and v.is_symbolic() and v.name() in names for v in lhs):
        return None
    rhs = arr(model.evaluator.eval(eq["rhs"]))
    if rhs.ndim == 0 and len(lhs) > 1:
        rhs = np.full(len(lhs), rhs[()], dtype=object)
    values = scalars(rhs)
    origin, where = eq.get("origin", "equation"), model.evaluator.where(eq.get("rhs"))
    if len(values) != len(lhs):
        raise ExportError(f"{origin} ({where}): {len(values)} values for {len(lhs)} variables")
    return [Assignment(d, v, origin, where) for d, v in zip(lhs, values)]


def _solve_event_equations(equations: list, assignments: list[Assignment], continuous: list[ca.SX],
                           discrete: list[ca.SX], names: list[str]) -> tuple[ca.SX, ca.SX, dict[str, ca.SX]]:
    """Solve one event iteration: the continuous unknowns and the discrete variables.

    A discrete variable in an algebraic loop (a when-condition reading the variable it assigns,
    ``off = s < 0`` with ``s`` depending on ``off``, Boolean state machines) is torn: inside the
    loop it takes its value of the previous iteration (its symbol, the ``d`` input of cr_event),
    and the event iteration repeats until it no longer changes, which is the fixed point the
    loop's equations define. Returns the other unknowns, their solutions (in the previous
    iterates of the torn variables) and the new values of the torn variables."""
    assigned = {a.target.name(): a for a in assignments}
    residuals = equations + [blt.Equation(a.target - ca.SX(a.value), a.origin, a.where) for a in assignments]
    unknowns = continuous + discrete
    rows = blt.incidence(residuals, unknowns)
    assignment = blt.match(rows, len(unknowns))
    torn: set[str] = set()
    if not np.any(assignment < 0):
        for block in blt.sort_blocks(rows, assignment):
            members = [unknowns[j] for j in block.unknowns]
            for d in members:
                a = assigned.get(d.name())
                if a is not None and (len(members) > 1 or ca.depends_on(ca.SX(a.value), d)):
                    torn.add(d.name())
    kept = list(equations) + [blt.Equation(a.target - ca.SX(a.value), a.origin, a.where)
                                      for a in assignments if a.target.name() not in torn]
    free = continuous + [d for d in discrete if d.name() not in torn]
    free_names = names[:len(continuous)] + [n for n, d in zip(names[len(continuous):], discrete)
                                            if d.name() not in torn]
    solution = blt.solve(kept, free, free_names, "the event equations")
    known, values = _vec(free), _vec(solution)
    torn_values = {}
    for d in discrete:
        if d.name() in torn:
            value = ca.SX(assigned[d.name()].value)
            torn_values[d.name()] = ca.substitute(value, known, values) if known.numel() else value
    return known, values, torn_values


def _reinit(model: EventInputs, eq: dict) -> list[tuple[int, Any]]:
    """``reinit(x, e)`` as rumoca lowers it: ``x = if guard then e else x``; (state index, value)."""
    target = eq["lhs"].get("name") if isinstance(eq["lhs"], dict) else eq["lhs"]
    if not isinstance(target, str):
        raise ExportError(f"reinit() of {target!r}, which names no state")
    state = model.target(target, eq)
    value = model.evaluator.eval(eq["rhs"])
    index = {s.name(): i for i, s in enumerate(model.x)}
    out = []
    for s, v in zip(scalars(state), scalars(value)):
        if not (isinstance(s, ca.SX) and s.is_symbolic() and s.name() in index):
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: reinit() of {target}, which is not a state "
                f"({model.evaluator.where(eq['rhs'])})")
        out.append((index[s.name()], v))
    return out


def _vec(items: list) -> ca.SX:
    if not items:
        return ca.SX(0, 1)
    return ca.SX(ca.vertcat(*items))
