"""Translate rumoca's flat DAE into an explicit ODE in CasADi SX.

The result, :class:`OdeModel`, holds the scalar variables of the FMU with their FMI roles
and the symbolic functions the C code is generated from:

- ``calc(p) -> cp``: calculated parameters from the independent ones;
- ``start(p, cp) -> xs``: start values of the states;
- ``init(t, u, p, cp, xs) -> x0``: the initialisation problem (initial equations, fixed
  starts), sorted and solved like the model equations;
- ``ode(t, x, u, p, cp) -> (xdot, z)``: derivatives and every algebraic variable;
- ``checks(t, x, u, p, cp) -> ok``: the model's ``assert`` conditions.
"""

from __future__ import annotations

import itertools
import re
from typing import Any

import casadi as ca
import numpy as np

from ..errors import ExportError, UnsupportedConstructError
from . import blt, events, index_reduction, state_sets
from .expressions import (
    EVENT_BUILTINS,
    UNSUPPORTED_BUILTINS,
    Array,
    Evaluator,
    TupleValue,
    Value,
    arr,
    record_of,
    scalars,
    to_number,
)
from .frontend import FrontEndResult
from .model import (
    ALGEBRAIC,
    CALCULATED,
    CONSTANT,
    DERIVATIVE,
    DISCRETE,
    INPUT,
    OUTPUT,
    PARAMETER,
    STATE,
    Assertion,
    OdeModel,
    ScalarVariable,
)
from .units import derivative_unit

# Operators of clocked (synchronous) Modelica (chapter 16) as rumoca 0.9.13 leaves them: calls
# of unknown functions, or builtins.
CLOCK_OPERATORS = {name: f"{name}()" for name in (
    "Clock", "hold", "previous", "subSample", "superSample", "shiftSample", "backSample", "noClock",
    "firstTick", "interval")} | {name: f"{name[0].lower()}{name[1:]}()" for name in (
    "Hold", "Previous", "SubSample", "SuperSample", "ShiftSample", "BackSample", "NoClock", "FirstTick",
    "Interval")}

def _scalar_names(base: str, dims: list[int]) -> list[str]:
    if not dims:
        return [base]
    return [f"{base}[{','.join(str(i + 1) for i in idx)}]" for idx in np.ndindex(*dims)]


def _computed_parameters_as_discrete(dae: dict, types: dict[str, str]) -> set[str]:
    """Real parameters with ``fixed = false`` (MSL's filter coefficients, TwoMasses'
    ``T_final_K``) are computed by the initial equations: they become discrete variables that
    no when-clause assigns, unknowns of the initialisation problem held constant after it.
    (Their start value is the guess of that problem; a parameter binding that reads one is
    refused by the lookup, as an unknown parameter.)"""
    parameters = dae.get("p") or {}
    computed = [name for name, entry in parameters.items()
                if entry.get("fixed") is False and entry.get("origin") != "generated"
                and types.get(name, "Real") == "Real"]
    if computed:
        discrete = dae.setdefault("z", {})
        for name in computed:
            discrete[name] = parameters.pop(name)
    return set(computed)


def _dims(entry: dict) -> list[int]:
    return [int(d) for d in entry.get("dims") or []]


class Translator:
    # set by _declare_unknowns (build reassigns them after state selection)
    xs_syms: list[ca.SX]
    start_exprs: list[Any]
    z_starts: list[Any]  # start values of the algebraic variables
    """Builds an :class:`OdeModel` from a :class:`FrontEndResult`."""

    def __init__(self, front: FrontEndResult):
        self.front = front
        self.dae = front.dae
        self.sources = front.sources
        self.types = _base_types(front.flat)
        # the declared type of each variable where it is a predefined one (String() needs it)
        self.declared_types = {name: declared if declared in ("Real", "Integer", "Boolean", "String") else "other"
                               for name, declared in (front.flat.get("variable_type_names") or {}).items()}
        for name in front.flat.get("variables") or {}:
            self.declared_types.setdefault(name, "Real")
        self.variables: list[ScalarVariable] = []
        self.t = ca.SX.sym("time")
        # base name -> array of SX symbols / numbers, as the model equations see them
        self.env: dict[str, Array] = {"time": arr(self.t)}
        # parameters as bindings see them: expressions in the independent parameters
        self.param_value: dict[str, Array] = {}
        self.x_syms: list[ca.SX] = []
        self.xd_syms: list[ca.SX] = []
        self.z_syms: list[ca.SX] = []
        self.u_syms: list[ca.SX] = []
        self.p_syms: list[ca.SX] = []
        self.cp_syms: list[ca.SX] = []
        self.cp_exprs: list[Any] = []
        self.x_base: dict[str, tuple[int, list[int]]] = {}  # state base -> (first index, dims)
        self.xd_env: dict[str, Array] = {}
        self.state_start_nodes: list[tuple[dict, str]] = []
        self._der_vectors: tuple | None = None  # (x, der(x), z and u, state name -> der symbol)
        self.dz_syms: dict[str, ca.SX] = {}  # algebraic variable -> its derivative, where der() takes one
        self.internal_syms: list[ca.SX] = []  # unknowns of index reduction that are no FMU variables
        self.demoted_starts: dict[str, Any] = {}  # states index reduction made algebraic -> start value
        self.z_entries: list[dict] = []  # DAE entry of every algebraic scalar
        self._cp_vectors: tuple | None = None  # (calculated parameter symbols, their expressions)
        self.events: events.EventContext | None = None
        self.d_syms: list[ca.SX] = []  # discrete variables
        self.pre_syms: list[ca.SX] = []  # their pre() values
        self.discrete_init: dict[str, ca.SX] = {}  # discrete variable -> its value from initial equations
        self.state_switching: state_sets.Plan | None = None  # dynamic state selection (state_sets.py)
        self.init_values: dict[str, ca.SX] = {}  # every unknown after the initial equations
        self.init_converged: ca.SX = ca.SX(1)  # whether their Newton iterations converged
        self.derived_equations: list[blt.Equation] = []  # added by index reduction (differentiated)

    # -- errors ----------------------------------------------------------------------------
    def where(self, entry: dict) -> str:
        return self.sources.locate(entry.get("source_span") or entry.get("span"), entry.get("name"))

    # -- main ------------------------------------------------------------------------------
    def translate(self) -> OdeModel:
        self._refuse_events()
        self.computed_parameters = _computed_parameters_as_discrete(self.dae, self.types)
        self._declare_parameters()
        self._declare_unknowns()
        self._declare_events()
        model_equations = self._model_equations()
        equations = self._reduce_index(model_equations)
        # the equations index reduction added (differentiated constraints): the event system needs them too
        self.derived_equations = equations[len(model_equations):]
        if not self.variables:  # an FMU needs one (Strings are constants of the translation)
            short = re.escape(self.front.model.split(".")[-1])
            where = next((f"{path.name}:{text.count(chr(10), 0, m.start()) + 1}" for path, text in
                          self.sources.files.items()
                          if (m := re.search(rf"\b(?:model|block|class)\s+{short}\b", text))), "?")
            raise ExportError(f"{self.front.model} has no variable an FMU could carry (no Real, Integer or Boolean "
                              f"variable, parameter or constant) ({where})")
        event_system: events.EventSystem | None
        if self.state_switching is not None:
            switched = state_sets.build(self._switch_inputs(equations), equations, self.state_switching)
            xdot, z, init, solved, loops = switched.xdot, switched.z, switched.init, switched.solved, switched.loops
            event_system = switched.events
            self.x_syms, self.xd_syms, self.xs_syms, self.start_exprs = switched.x, switched.xd, switched.xs, \
                switched.start_exprs
            self.z_syms, self.z_starts, self.z_entries = switched.z_syms, switched.z_starts, switched.z_entries
            self.d_syms, self.pre_syms = switched.discrete, switched.pre
        else:
            names = self._names(DERIVATIVE) + self._names(ALGEBRAIC, OUTPUT) + [s.name() for s in self.internal_syms]
            unknowns = self.xd_syms + self.z_syms + self.internal_syms
            loops = []
            solution = blt.solve(equations, unknowns, names, "the model equations",
                                 on_unmatched=lambda e, v: self._explain_singular(equations, e, v, unknowns),
                                 guesses=[0.0] * len(self.xd_syms) + self.z_starts + [0.0] * len(self.internal_syms),
                                 loops=loops)
            nx, nz = len(self.x_syms), len(self.z_syms)
            xdot = ca.vertcat(*solution[:nx]) if nx else ca.SX(0, 1)
            z = ca.vertcat(*solution[nx:nx + nz]) if nz else ca.SX(0, 1)
            init = self._initialisation(equations)
            solved = dict(zip([s.name() for s in unknowns], solution))
            event_system = events.build_event_system(self._event_inputs(), unknowns, solution)
        assertions = self._assertions(solved) + [self._convergence_assertion(loop) for loop in loops]
        cp = self.cp_syms
        if event_system is not None:
            placeholders = [ca.SX.sym(f"constant[{k}]") for k in range(len(self.role_of(CONSTANT)))]
            cp = cp + placeholders + self.d_syms + [c.held for c in event_system.conditions]
        return OdeModel(
            name=self.front.model,
            description=self.front.description,
            variables=self.variables,
            t=self.t,
            x=_vec(self.x_syms),
            u=_vec(self.u_syms),
            p=_vec(self.p_syms),
            cp=_vec(cp),
            xs=_vec(self.xs_syms),
            calc=_vec(self.cp_exprs),
            start=_vec(self.start_exprs),
            init=init,
            xdot=xdot,
            z=z,
            assertions=assertions,
            events=event_system,
        )

    def _switch_inputs(self, equations: list[blt.Equation]) -> state_sets.SwitchInputs:
        def initialise() -> tuple[dict[str, ca.SX], ca.SX]:
            self._initialisation(equations)
            return self.init_values, self.init_converged

        return state_sets.SwitchInputs(
            t=self.t, context=self.event_context, x=self.x_syms, z=self.z_syms, xs=self.xs_syms,
            start_exprs=self.start_exprs, z_starts=self.z_starts, z_entries=self.z_entries, discrete=self.d_syms,
            has_discrete_equations=bool(self.dae.get("f_z") or self.dae.get("f_m")), variables=self.variables,
            initialise=initialise)

    def role_of(self, role: str) -> list[ScalarVariable]:
        return [v for v in self.variables if v.role == role]

    # -- events (events.py) ------------------------------------------------------------------
    def _declare_events(self) -> None:
        """The event context of the evaluators, and the discrete variables."""
        fc = self.dae.get("f_c") or []
        varying = [self.t] + self.x_syms + self.xd_syms + self.z_syms + self.u_syms
        self.events = events.EventContext(self.sources, lambda node: self._where_node(node), varying, self.env.get)
        if fc:
            target = fc[0].get("lhs")
            name = str(target.get("name")) if isinstance(target, dict) else str(target)
            self.events.condition_array = name.split("[")[0]
            self.events.condition_nodes = [events.with_edges(self._when_condition(eq) or eq["rhs"],
                                                             self.events.condition_array) for eq in fc]
        entries = {**(self.dae.get("z") or {}), **(self.dae.get("m") or {})}
        entries.pop(self.events.condition_array, None)
        for name in [n for n in entries if self.types.get(n) == "String"]:
            value = self._constant_string(name)
            if value is not None:  # a String that only carries a name: no FMU variable
                self.env[name] = value
                del entries[name]
        self.d_syms, self.pre_syms = self._declare_discrete(entries)
        self.events._varying += self.d_syms + self.pre_syms

    def _event_inputs(self) -> events.EventInputs:
        evaluator = self._eval
        return events.EventInputs(
            dae=self.dae, types=self.types, context=self.event_context, evaluator=evaluator, t=self.t, x=self.x_syms,
            xd=self.xd_syms, z=self.z_syms, u=self.u_syms, internal=self.internal_syms, discrete=self.d_syms,
            pre=self.pre_syms, variables=self.variables, derived_equations=self.derived_equations,
            discrete_init=self.discrete_init,
            equations=lambda entries, structured: self._equations(entries, structured, evaluator),
            scalar_equations=lambda eq: self._scalar_equations(eq, evaluator),
            target=lambda name, eq: self._lookup_scalarised(name, evaluator, eq),
            held=frozenset(self.computed_parameters))

    def _declare_discrete(self, entries: dict[str, dict]) -> tuple[list, list]:
        """Discrete variables of rumoca's ``z`` and ``m`` (but its condition array): their FMI
        variables, symbols and pre() symbols. Returns (symbols, pre symbols)."""
        syms: list[ca.SX] = []
        pres: list[ca.SX] = []
        connectors = set(self.front.flat.get("top_level_connectors") or [])
        for name, entry in entries.items():
            dims = _dims(entry)
            vtype = self.types.get(name, "Real")
            if vtype == "String":
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: String variable {name} ({self.where(entry)})")
            start_node = entry.get("start")
            if start_node is None:  # rumoca 0.9.13 drops enumeration-valued starts from the DAE
                start_node = ((self.front.flat.get("variables") or {}).get(name) or {}).get("start")
            start = self._start_eval.eval(start_node) if start_node is not None else arr(0.0)
            start = _broadcast(start, dims, name, self.where(entry))
            top_level = "." not in name or name.split(".")[0].split("[")[0] in connectors
            here, before = [], []
            for n, s in zip(_scalar_names(name, dims), scalars(start)):
                value = to_number(s)
                if value is None:
                    value = self._default_value(s, f"start value of {n} ({self.where(entry)})")
                self.variables.append(ScalarVariable(
                    n, DISCRETE, type=vtype if vtype in ("Integer", "Boolean") else "Real", unit=entry.get("unit"),
                    description=entry.get("description"), start=value, index=len(syms),
                    min=_num(entry.get("min")), max=_num(entry.get("max")),
                    is_output=entry.get("causality") == "output" and top_level))
                here.append(ca.SX.sym(n))
                before.append(ca.SX.sym(f"pre({n})"))
            syms += here
            pres += before
            self.env[name] = np.array(here, dtype=object).reshape(dims) if dims else arr(here[0])
            self.event_context.pre_env[name] = np.array(before, dtype=object).reshape(dims) if dims else arr(before[0])
        return syms, pres

    def _when_condition(self, condition: dict) -> dict | None:
        """The when-clause condition (as written, from the flat model) that an entry of rumoca's
        condition array stands for: rumoca 0.9.13 lowers ``edge(b)`` of a Boolean defined by an
        equation to ``expr and not expr``, losing the pre(). Matched by source position."""
        if not hasattr(self, "_when_conditions"):
            from .expressions import _find_span

            self._when_conditions = {}
            for clause in self.front.flat.get("when_clauses") or []:
                cond = clause.get("condition") or {}
                for item in cond["Array"]["elements"] if "Array" in cond else [cond]:
                    span = _find_span(item)
                    if span:
                        self._when_conditions[(span.get("source"), span["start"])] = item
        target = condition.get("lhs") or {}
        span = (target.get("component_ref") or {}).get("span") if isinstance(target, dict) else None
        return self._when_conditions.get((span.get("source"), span["start"])) if span else None

    def _where_node(self, node: Any) -> str:
        from .expressions import _find_name, _find_span

        return self.sources.locate(_find_span(node), _find_name(node))

    # -- event constructs without support --------------------------------------------------
    def _refuse_events(self) -> None:
        """Event constructs the builtin backend does not handle (the others: events.py)."""
        flat = self.front.flat
        for node in _walk(flat.get("equations") or [], flat.get("initial_equations") or []):
            call = node.get("BuiltinCall")
            name = call.get("function") if isinstance(call, dict) else None
            if name in UNSUPPORTED_BUILTINS and name not in EVENT_BUILTINS and name != "Reinit":
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: {UNSUPPORTED_BUILTINS[name]} "
                    f"({self.sources.locate(_span_of(node))})")
        dae = self.dae
        # (rumoca's synthetic_root_conditions come from abs(), which generates no events)
        self._refuse_clocks()
        for action in dae.get("event_actions") or []:
            kind = action.get("kind") or {}
            if isinstance(kind, dict) and "Assert" in kind:
                continue  # asserts are taken from the flat model, where they are intact
            what = next(iter(kind), "?") if isinstance(kind, dict) else kind
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: event action {what} ({action.get('origin', '?')})")
        for node in _walk(flat.get("algorithms") or [], flat.get("initial_algorithms") or []):
            if isinstance(node.get("When"), dict):
                raise UnsupportedConstructError(
                    "unsupported Modelica construct: when-statement in an algorithm section (write it as a "
                    f"when-equation) ({self.sources.locate(_span_of(node))})")

    def _refuse_clocks(self) -> None:
        """Clocked (synchronous) Modelica is refused, naming its first construct. rumoca 0.9.13
        also fills its clock tables (intervals, timings) for variables given the value of the
        event operator ``sample(start, interval)``, which is no clock: that is refused as what it is."""
        flat, dae = self.front.flat, self.dae
        functions = dae.get("functions") or {}
        equations = [dae.get("f_x") or [], dae.get("f_z") or [], dae.get("f_m") or []]
        for node in _walk(flat.get("equations") or [], flat.get("initial_equations") or [],
                          flat.get("algorithms") or [], *equations):
            call = node.get("BuiltinCall") or node.get("FunctionCall")
            if not isinstance(call, dict):
                continue
            name = call.get("function") or call.get("name")
            name = str(name.get("name") if isinstance(name, dict) else name)
            if name in CLOCK_OPERATORS and name not in functions:
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: clocked (synchronous) operator {CLOCK_OPERATORS[name]} "
                    f"({self.sources.locate(_span_of(node))})")
        if dae.get("triggered_conditions"):
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: clocked (synchronous) conditions ({self.front.model})")
        # sample() outside a when-condition (`Boolean tick = sample(0, 0.1)`): rumoca makes it a
        # sampled partition, which the event system does not reproduce (tick would stay true)
        for eq in (eq for group in equations for eq in group):
            for node in _walk(eq.get("rhs")):
                call = node.get("FunctionCall")
                name = call.get("name") if isinstance(call, dict) else None
                if (name.get("name") if isinstance(name, dict) else name) == "__rumoca_sample":
                    target = eq.get("lhs")
                    target = target.get("name") if isinstance(target, dict) else target
                    where = self.sources.locate(_span_of(node) or eq.get("span"))
                    raise UnsupportedConstructError(
                        "unsupported Modelica construct: sample() as a value outside a when-condition"
                        f"{f' (of {target})' if target else ''} ({where}); "
                        "the builtin backend supports when sample(start, interval) then ...")
        for key in ("intervals", "timings"):
            if dae.get(key):
                names = list(dae[key])
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: a sampled partition rumoca found for {', '.join(names[:3])} "
                    f"({self.front.model})")

    # -- parameters ------------------------------------------------------------------------
    def _declare_parameters(self) -> None:
        entries = {**(self.dae.get("constants") or {}), **(self.dae.get("p") or {})}
        # rumoca's pre() values (__pre__.v) are no parameters: events.py gives them their meaning
        entries = {k: v for k, v in entries.items() if not k.startswith(events.PRE_PREFIX)}
        self._param_entries = entries
        self._resolving: set[str] = set()
        evaluator = Evaluator(self._binding_lookup, self.dae.get("functions") or {}, self.sources,
                              types=self.declared_types)
        self._binding_eval = evaluator
        for name in entries:
            self._resolve_parameter(name)

    def _binding_lookup(self, name: str) -> Value | None:
        if name in self.param_value:
            return self.param_value[name]
        if name in self._param_entries:
            return self._resolve_parameter(name)
        found = self._enum_literal(name)
        return found if found is not None else record_of(name, list(self._param_entries), self._binding_lookup)

    def _enum_literal(self, name: str) -> Array | None:
        """An enumeration literal (``Species.A``, also of a type declared inside the model) as
        its ordinal, which is how it indexes arrays and compares."""
        ordinal = (self.dae.get("enum_literal_ordinals") or {}).get(name)
        return None if ordinal is None else arr(int(ordinal))

    def _resolve_parameter(self, name: str) -> Array:
        if name in self.param_value:
            return self.param_value[name]
        entry = self._param_entries[name]
        if name in self._resolving:
            raise ExportError(f"parameter {name} depends on itself ({self.where(entry)})")
        if entry.get("fixed") is False and entry.get("origin") != "generated":
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: {self.types.get(name, 'Real')} parameter {name} with "
                f"fixed=false ({self.where(entry)})")
        self._resolving.add(name)
        try:
            dims = _dims(entry)
            binding = entry.get("start")
            if binding is None:  # rumoca 0.9.13 drops enumeration-valued bindings from the DAE
                binding = ((self.front.flat.get("variables") or {}).get(name) or {}).get("start")
            value = self._binding_eval.eval(binding) if binding is not None else arr(0.0)
            if not dims and to_number(value[()]) is not None:
                value = self._unfolded_binding(name, value)
            value = _broadcast(value, dims, name, self.where(entry))
        finally:
            self._resolving.discard(name)
        vtype = self.types.get(name, "Real")
        if vtype == "String":  # a name or a message: a constant of the translation, no FMU variable
            if not all(isinstance(v, str) for v in scalars(value)):
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: String parameter {name} whose value is not a String "
                    f"({self.where(entry)})")
            self.param_value[name] = self.env[name] = value
            return value
        numeric = [to_number(v) for v in scalars(value)]
        constant_binding = all(n is not None for n in numeric)
        tunable = bool(entry.get("is_tunable")) and entry.get("causality") != "calculatedParameter"
        names = _scalar_names(name, dims)
        common = dict(type=vtype if vtype in ("Real", "Integer", "Boolean") else "Real",
                      unit=entry.get("unit"), description=entry.get("description"),
                      min=_num(entry.get("min")), max=_num(entry.get("max")),
                      nominal=_num(entry.get("nominal")))
        if constant_binding and not tunable:
            out = arr(numeric).reshape(dims) if dims else arr(numeric[0])
            for n, v in zip(names, numeric):
                self.variables.append(ScalarVariable(n, CONSTANT, start=v, **common))
            self.param_value[name] = out
            self.env[name] = out
        elif constant_binding:
            syms = []
            for n, v in zip(names, numeric):
                sym = ca.SX.sym(n)
                self.variables.append(ScalarVariable(n, PARAMETER, start=v, index=len(self.p_syms), **common))
                self.p_syms.append(sym)
                syms.append(sym)
            out = np.array(syms, dtype=object).reshape(dims) if dims else arr(syms[0])
            self.param_value[name] = out
            self.env[name] = out
        else:
            exprs = scalars(value)
            syms = []
            for n, e in zip(names, exprs):
                sym = ca.SX.sym(n)
                self.variables.append(ScalarVariable(n, CALCULATED, index=len(self.cp_syms), **common))
                self.cp_syms.append(sym)
                self.cp_exprs.append(e)
                syms.append(sym)
            self.param_value[name] = value
            self.env[name] = np.array(syms, dtype=object).reshape(dims) if dims else arr(syms[0])
        return self.param_value[name]

    def _unfolded_binding(self, name: str, folded: Array) -> Array:
        """The binding of a top-level Real parameter as written, where rumoca folded it.

        rumoca 0.9.13 evaluates ``parameter Real b = 3*a + 1`` to ``7`` when ``a`` has a
        literal value, so ``b`` would not follow a new ``a``. The declaration in the model's
        own class is re-read; simple arithmetic of names, numbers and elementary functions
        is evaluated symbolically, anything else keeps rumoca's value."""
        if "." in name or self.types.get(name, "Real") != "Real" or not self.front.class_text:
            return folded
        m = re.search(rf"\bparameter\s+Real\b[^;]*?\b{re.escape(name)}\s*"
                      r"(?:\((?:[^()]|\([^()]*\))*\))?\s*=\s*([^;\"]+?)\s*(?:\"[^\"]*\"\s*)?;",
                      self.front.class_text)
        if not m:
            return folded
        try:
            value = _eval_source_expression(m.group(1), self._binding_lookup)
        except (SyntaxError, ValueError, KeyError, TypeError):
            return folded
        number = to_number(value[()]) if value.ndim == 0 else None
        if value.ndim != 0 or (number is not None and number != to_number(folded[()])):
            return folded  # not what rumoca computed: trust rumoca
        if number is None:
            rumoca_number = to_number(folded[()])
            if rumoca_number is None:
                return folded  # no number to check the expression against: trust rumoca
            check = ca.Function("check", [_vec(self.p_syms)], [ca.SX(value[()])])
            if not np.isclose(float(check(self._parameter_starts())), rumoca_number, rtol=1e-12, atol=0):
                return folded
        return value

    def _parameter_starts(self) -> list[float]:
        """The default values of the parameters p, in their order."""
        starts = []
        for v in self.variables:
            if v.role == PARAMETER:
                if v.start is None:
                    raise ExportError(f"parameter {v.name} has no numeric default value")
                starts.append(v.start)
        return starts

    # -- states, algebraics, inputs --------------------------------------------------------
    @property
    def event_context(self) -> events.EventContext:
        """``events``, which _declare_events made."""
        if self.events is None:
            raise AssertionError("the translator's event context is used before _declare_events")
        return self.events

    def _declare_unknowns(self) -> None:
        dae = self.dae
        self.xs_syms = []
        self.start_exprs = []
        self.z_starts = []
        start_eval = Evaluator(self._env_lookup, dae.get("functions") or {}, self.sources)
        self._start_eval = start_eval
        states = []
        for name, entry in (dae.get("x") or {}).items():
            dims = _dims(entry)
            first = len(self.x_syms)
            self.x_base[name] = (first, dims)
            syms, dsyms = [], []
            for n in _scalar_names(name, dims):
                syms.append(ca.SX.sym(n))
                dsyms.append(ca.SX.sym(f"der({n})"))
            self.x_syms += syms
            self.xd_syms += dsyms
            self.env[name] = np.array(syms, dtype=object).reshape(dims) if dims else arr(syms[0])
            self.xd_env[name] = np.array(dsyms, dtype=object).reshape(dims) if dims else arr(dsyms[0])
            states.append((name, entry, dims))
        self._check_state_types(states)
        for name, entry, dims in states:
            start = start_eval.eval(entry["start"]) if entry.get("start") is not None else arr(0.0)
            start = _broadcast(start, dims, name, self.where(entry))
            for n, s in zip(_scalar_names(name, dims), scalars(start)):
                number = _numeric_start(s)
                self.variables.append(ScalarVariable(
                    n, STATE, unit=entry.get("unit"), description=entry.get("description"),
                    start=number, exact_start=number is not None, index=len(self.xs_syms),
                    min=_num(entry.get("min")), max=_num(entry.get("max")),
                    nominal=_num(entry.get("nominal"))))
                self.xs_syms.append(ca.SX.sym(f"start({n})"))
                self.start_exprs.append(s)
        for k, state in enumerate([v for v in self.variables if v.role == STATE]):
            self.variables.append(ScalarVariable(
                f"der({state.name})", DERIVATIVE, unit=derivative_unit(state.unit),
                description=f"der({state.description})" if state.description else None,
                state_index=k, index=k))
        # Only the model's own outputs are FMU outputs; outputs of sub-components (a block's
        # output connector inside the model) are local variables.
        connectors = set(self.front.flat.get("top_level_connectors") or [])
        for key in ("y", "w"):
            for name, entry in (dae.get(key) or {}).items():
                top_level = "." not in name or name.split(".")[0].split("[")[0] in connectors
                self._declare_algebraic(name, entry, OUTPUT if entry.get("causality") == "output" and top_level
                                        else ALGEBRAIC)
        for name, entry in (dae.get("u") or {}).items():
            dims = _dims(entry)
            start = start_eval.eval(entry["start"]) if entry.get("start") is not None else arr(0.0)
            start = _broadcast(start, dims, name, self.where(entry))
            syms = []
            for n, s in zip(_scalar_names(name, dims), scalars(start)):
                value = to_number(s)
                if value is None:
                    # An FMU input needs a literal start: take the value at the default parameters.
                    value = self._default_value(s, f"start value of input {n} ({self.where(entry)})")
                sym = ca.SX.sym(n)
                syms.append(sym)
                self.variables.append(ScalarVariable(
                    n, INPUT, type=self.types.get(name, "Real"), unit=entry.get("unit"),
                    description=entry.get("description"), start=value, index=len(self.u_syms),
                    min=_num(entry.get("min")), max=_num(entry.get("max"))))
                self.u_syms.append(sym)
            self.env[name] = np.array(syms, dtype=object).reshape(dims) if dims else arr(syms[0])

    def _default_value(self, expr: Any, what: str) -> float:
        """A parameter expression evaluated at the parameters' default values."""
        if self._cp_vectors is None:
            self._cp_vectors = (_vec(self.cp_syms), _vec(self.cp_exprs))
        cp, cp_exprs = self._cp_vectors
        e = ca.SX(expr)
        if cp.numel():
            e = ca.substitute(e, cp, cp_exprs)  # calculated parameters are expressions in p
        p = _vec(self.p_syms)
        inputs = [p] if p.numel() else []
        if ca.depends_on(e, ca.vertcat(self.t, _vec(self.x_syms), _vec(self.z_syms), _vec(self.u_syms))):
            raise UnsupportedConstructError(f"unsupported Modelica construct: a time-varying {what}")
        if not inputs:  # no parameters: a constant (a Function of no inputs called with () returns a dict)
            return float(ca.evalf(e))
        return float(ca.Function("default_value", inputs, [e])(self._parameter_starts()))

    def _check_state_types(self, states) -> None:
        for name, entry, _ in states:
            if self.types.get(name, "Real") != "Real":
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: der() of {self.types[name]} variable {name} "
                    f"({self.where(entry)})")

    def _constant_string(self, name: str) -> Array | None:
        """The value of a String variable whose equation gives it a String of parameters only
        (a name, a label), or None."""
        for key in ("f_x", "f_z", "f_m"):
            for eq in self.dae.get(key) or []:
                target, value_node = eq.get("lhs"), None
                if target:
                    if (target.get("name") if isinstance(target, dict) else target) == name:
                        value_node = eq.get("rhs")
                else:
                    body = (eq.get("rhs") or {}).get("Binary") or {}
                    lhs = (body.get("lhs") or {}).get("VarRef") or {}
                    lhs_name = lhs.get("name", {}).get("name") if isinstance(lhs.get("name"), dict) else lhs.get("name")
                    if body.get("op") == "Sub" and lhs_name == name and not lhs.get("subscripts"):
                        value_node = body.get("rhs")
                if value_node is None:
                    continue
                try:
                    value = self._binding_eval.eval(value_node)
                except (ExportError, KeyError, TypeError, ValueError):
                    return None
                return value if all(isinstance(v, str) for v in scalars(value)) else None
        return None

    def _declare_algebraic(self, name: str, entry: dict, role: str) -> None:
        dims = _dims(entry)
        vtype = self.types.get(name, "Real")
        if vtype == "String" and (value := self._constant_string(name)) is not None:
            self.env[name] = value  # a String that only carries a name: no FMU variable
            return
        if vtype != "Real":
            raise UnsupportedConstructError(
                f"unsupported Modelica construct: time-varying {vtype} variable {name} "
                f"({self.where(entry)}); the builtin backend supports Real variables only")
        syms = []
        for n, start in zip(_scalar_names(name, dims), self._algebraic_starts(name, entry, dims)):
            sym = ca.SX.sym(n)
            syms.append(sym)
            self.z_starts.append(start)
            self.z_entries.append(entry)
            self.variables.append(ScalarVariable(
                n, role, unit=entry.get("unit"), description=entry.get("description"),
                index=len(self.z_syms), min=_num(entry.get("min")), max=_num(entry.get("max")),
                nominal=_num(entry.get("nominal"))))
            self.z_syms.append(sym)
        self.env[name] = np.array(syms, dtype=object).reshape(dims) if dims else arr(syms[0])

    def _algebraic_starts(self, name: str, entry: dict, dims: list[int]) -> list:
        """Start values of an algebraic variable (Newton's first guess in a nonlinear loop):
        numbers or expressions in the parameters; 0 where none is given or it is not one."""
        count = int(np.prod(dims)) if dims else 1
        if entry.get("start") is None:
            return [0.0] * count
        try:
            value = _broadcast(Evaluator(self._binding_lookup, self.dae.get("functions") or {},
                                         self.sources).eval(entry["start"]), dims, name, self.where(entry))
        except (ExportError, KeyError, IndexError, TypeError, ValueError):
            return [0.0] * count
        return [v if to_number(v) is not None or isinstance(v, ca.SX) else 0.0 for v in scalars(value)]

    def _env_lookup(self, name: str) -> Value | None:
        if self.events is not None:
            value = self.events.lookup(name)
            if value is not None:
                return value
        found = self.env.get(name)
        if found is None:
            found = self._enum_literal(name)
        return found if found is not None else record_of(name, list(self.env), self.env.get)

    # -- equations -------------------------------------------------------------------------
    def _der(self, value: Array, node: Any) -> Array:
        """der() of an expression of states, parameters and time (chain rule)."""
        if self._der_vectors is None:
            self._der_vectors = (_vec(self.x_syms), _vec(self.xd_syms), _vec(self.z_syms + self.u_syms),
                                 {x.name(): xd for x, xd in zip(self.x_syms, self.xd_syms)})
        x, xd, z, derivative_of = self._der_vectors
        out = np.empty(value.shape, dtype=object)
        for idx in np.ndindex(value.shape):
            e = value[idx]
            if to_number(e) is not None:
                out[idx] = 0.0
                continue
            if isinstance(e, ca.SX) and e.is_symbolic() and e.name() in derivative_of:
                out[idx] = derivative_of[e.name()]  # der(state): the common case
                continue
            u = [s for s in self.u_syms if ca.depends_on(e, s)]
            if u:
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: der() of an expression of input {u[0].name()} "
                    f"`{self.sources.text(_span_of(node)) or e}` ({self._eval.where(node)}); "
                    "the builtin backend has no input derivatives")
            dt = ca.jacobian(e, self.t)
            out[idx] = (ca.jtimes(e, x, xd) if x.numel() else 0.0) + dt
            if z.numel() and ca.depends_on(e, z):
                # der() of algebraic variables: their derivatives are new unknowns, and index
                # reduction (_reduce_index) finds the equations that determine them.
                algebraic = [s for s in self.z_syms if ca.depends_on(e, s)]
                ders = [self.dz_syms.setdefault(s.name(), ca.SX.sym(f"der({s.name()})")) for s in algebraic]
                out[idx] = out[idx] + ca.jtimes(e, ca.vertcat(*algebraic), ca.vertcat(*ders))
        return out

    def _model_equations(self) -> list[blt.Equation]:
        continuous = {s.name() for s in [self.t] + self.x_syms + self.xd_syms + self.z_syms + self.u_syms}
        self._eval = Evaluator(self._env_lookup, self.dae.get("functions") or {}, self.sources, der=self._der,
                               events=self.events, types=self.declared_types, continuous=continuous)
        self.event_context.evaluator = self._eval
        return self._equations(self.dae.get("f_x") or [], self.dae.get("structured_equations") or [],
                               self._eval)

    def _equations(self, entries: list, structured: list, evaluator: Evaluator,
                   skip: frozenset[int] = frozenset()) -> list[blt.Equation]:
        """Scalar equations of a DAE equation list, but for the indices in ``skip``. rumoca
        leaves the interior iterations of some for-equations unmaterialised (their entries read
        `der(x[i]) - 0.0`) and keeps the loop body as a template: those are rebuilt from it."""
        templated = _unrolled_templates(structured)
        base = evaluator.scope
        out: list[blt.Equation] = []
        try:
            for index, eq in enumerate(entries):
                if index in skip:
                    continue
                evaluator.scope = base
                if index in templated:
                    body, binders = templated[index]
                    evaluator.scope = base.with_locals({k: arr(v) for k, v in binders.items()})
                    eq = {"rhs": body, "origin": eq.get("origin", "for-equation")}
                out += self._scalar_equations(eq, evaluator)
        finally:
            evaluator.scope = base
        return out

    def _scalar_equations(self, eq: dict, evaluator: Evaluator) -> list[blt.Equation]:
        origin = eq.get("origin", "equation")
        where = evaluator.where(eq.get("rhs"))
        if eq.get("lhs"):
            target = eq["lhs"]
            name = str(target.get("name")) if isinstance(target, dict) else str(target)
            lhs = self._lookup_scalarised(name, evaluator, eq)
            rhs = evaluator.eval(eq["rhs"])
            residuals = _residuals(lhs, rhs, origin, where)
        else:
            residuals = self._residual(eq["rhs"], evaluator, origin, where)
        count = eq.get("scalar_count")
        if count is not None and count != len(residuals):
            raise ExportError(f"{origin} ({where}): {len(residuals)} scalar equations, rumoca expects {count}")
        out = []
        for k, r in enumerate(residuals):
            if isinstance(r, str):
                raise ExportError(f"{origin} ({where}): a String in an equation")
            number = to_number(r)
            if number is not None:
                if abs(number) > 1e-12:
                    raise ExportError(f"{origin} ({where}) is inconsistent: residual {number:g} without unknowns")
                continue  # an identity between constants
            label = origin if len(residuals) == 1 else f"{origin} [{k + 1}]"
            out.append(blt.Equation(ca.SX(r), label, where))
        return out

    def _residual(self, node: dict, evaluator: Evaluator, origin: str, where: str) -> list:
        body = node.get("Binary") if isinstance(node, dict) else None
        if body and body.get("op") == "Sub" and "FunctionCall" in body["rhs"]:
            lhs = body["lhs"]
            evaluator.check_tuple_targets(lhs["Tuple"]["elements"] if "Tuple" in lhs else [lhs], node)
        if body and body.get("op") == "Sub" and "Tuple" in body["lhs"]:
            lhs = evaluator.eval_multi(body["lhs"])
            rhs = evaluator.eval_multi(body["rhs"])
            if not isinstance(lhs, TupleValue):
                lhs = TupleValue([lhs])
            if not isinstance(rhs, TupleValue):
                rhs = TupleValue([rhs])
            out = []
            for a, b in zip(lhs.items, rhs.items):
                if a is not None:
                    out += _residuals(a, b, origin, where)
            return out
        return scalars(evaluator.eval(node))

    def _lookup_scalarised(self, name: str, evaluator: Evaluator, eq: dict) -> Array:
        """A target like ``x`` or ``x[2]`` of rumoca's initial equations."""
        if name in self.env:
            return self.env[name]
        base, _, rest = name.partition("[")
        if base in self.env and rest.endswith("]"):
            index = tuple(int(i) - 1 for i in rest[:-1].split(","))
            return arr(self.env[base][index])
        raise ExportError(f"unknown equation target {name} ({evaluator.where(eq.get('rhs'))})")

    def _explain_singular(self, equations, bad_eqs, bad_vars, unknowns) -> None:
        """Turn a structurally singular system into the likely modelling mistake."""
        x = _vec(self.x_syms)
        for e in bad_eqs:
            residual = equations[e].residual
            if not any(ca.depends_on(residual, u) for u in unknowns) and x.numel() and ca.depends_on(residual, x):
                states = [s.name() for s in ca.symvar(residual) if s.name() in {v.name() for v in self.x_syms}]
                raise ExportError(
                    f"the model equations are structurally singular: {equations[e].origin} ({equations[e].where}) "
                    f"constrains only states ({', '.join(states)}) and index reduction found no equations to "
                    "differentiate for it (a redundant or conflicting equation?)")

    def _convergence_assertion(self, loop: blt.NonlinearLoop) -> Assertion:
        """A nonlinear loop's convergence, checked by the FMU like an error-level assert."""
        runtime = _vec(self.x_syms + self.u_syms + [self.t] + self.d_syms)
        condition = ca.SX(loop.converged)
        return Assertion(condition, f"Newton iteration did not converge: {loop.description}", "error", "",
                         parameters_only=not ca.depends_on(condition, runtime))

    # -- index reduction -------------------------------------------------------------------
    def _reduce_index(self, equations: list[blt.Equation]) -> list[blt.Equation]:
        """Pantelides + dummy derivatives (:mod:`.index_reduction`) where the model
        differentiates algebraic variables or constrains its states; the states, algebraic
        variables and FMU roles are updated to the selection. Returns the equations to solve."""
        if not index_reduction.needed(equations, self.xd_syms + self.z_syms, self.dz_syms):
            return equations
        nx = len(self.x_syms)
        fixed, _ = self._fixed_starts()
        state_entries = self._state_entries()
        chains = [index_reduction.Chain(x.name(), [x, xd], index_reduction.state_priority(
                      state_entries.get(x.name()), 2.0) + (1.0 if x.name() in fixed else 0.0),
                      state_select=index_reduction.state_select_of(state_entries.get(x.name())))
                  for x, xd in zip(self.x_syms, self.xd_syms)]
        chains += [index_reduction.Chain(z.name(), [z] + ([self.dz_syms[z.name()]] if z.name() in self.dz_syms else []),
                                         index_reduction.state_priority(entry, 1.0),
                                         state_select=index_reduction.state_select_of(entry))
                   for z, entry in zip(self.z_syms, self.z_entries)]
        sample = {v.name: v.start for v in self.variables
                  if v.role in (STATE, PARAMETER) and v.start is not None}
        sample[self.t.name()] = 0.0
        try:
            reduction = index_reduction.reduce_index(equations, chains, self.t, self.u_syms, sample)
        except index_reduction.Singular as err:
            if self.dz_syms:
                eq = equations[err.equation] if err.equation < len(equations) else None
                raise ExportError(
                    "the model equations are structurally singular: index reduction found no equations to "
                    f"differentiate for der({', '.join(self.dz_syms)})"
                    + (f" ({eq.origin}, {eq.where})" if eq else "")) from None
            return equations  # reported by the solver, which names the equations
        self._apply_state_selection(chains, reduction, nx)
        if reduction.switching:
            self.state_switching = state_sets.Plan(chains, reduction)
        return reduction.equations

    def _apply_state_selection(self, chains, reduction, nx: int) -> None:
        by_name = {v.name: v for v in self.variables}
        states = set(reduction.states)
        for c, k in states:
            if k > 0:
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: index reduction would make {chains[c].syms[k].name()} a state "
                    "(a variable differentiated twice, index 3); the builtin backend keeps only variables as states")
        new_x: list[ca.SX] = []
        new_xd: list[ca.SX] = []
        new_xs: list[ca.SX] = []
        new_start: list[Any] = []
        new_z: list[ca.SX] = []
        new_z_starts: list[Any] = []
        new_z_entries: list[dict] = []
        for c in range(nx):
            x, xd = chains[c].syms[:2]
            if (c, 0) in states:
                new_x.append(x)
                new_xd.append(xd)
                new_xs.append(self.xs_syms[c])
                new_start.append(self.start_exprs[c])
                continue
            var = by_name[x.name()]
            var.role, var.exact_start, var.index = ALGEBRAIC, False, -1
            self.variables.remove(by_name[f"der({x.name()})"])
            self.demoted_starts[x.name()] = self.start_exprs[c]
            new_z.append(x)
            new_z_starts.append(self.start_exprs[c])
            new_z_entries.append({})
        for j, (z, start, entry) in enumerate(zip(self.z_syms, self.z_starts, self.z_entries)):
            c = nx + j
            if (c, 0) in states:
                var = by_name[z.name()]
                var.role, var.exact_start = STATE, False
                self.variables.append(ScalarVariable(f"der({z.name()})", DERIVATIVE, unit=derivative_unit(var.unit)))
                new_x.append(z)
                new_xd.append(chains[c].syms[1])
                new_xs.append(ca.SX.sym(f"start({z.name()})"))
                new_start.append(start)
            else:
                new_z.append(z)
                new_z_starts.append(start)
                new_z_entries.append(entry)
        self.x_syms, self.xd_syms, self.xs_syms, self.start_exprs = new_x, new_xd, new_xs, new_start
        self.z_syms, self.z_starts, self.z_entries = new_z, new_z_starts, new_z_entries
        placed = {s.name() for s in new_x + new_xd + new_z}
        self.internal_syms = [chains[c].syms[k] for c, k in reduction.unknowns
                              if chains[c].syms[k].name() not in placed]
        position = {x.name(): i for i, x in enumerate(new_x)}
        z_position = {z.name(): i for i, z in enumerate(new_z)}
        for var in self.variables:
            if var.role == STATE:
                var.index = position[var.name]
            elif var.role == DERIVATIVE:
                var.index = var.state_index = position[var.name[4:-1]]
            elif var.role in (ALGEBRAIC, OUTPUT):
                var.index = z_position[var.name]

    def _state_entries(self) -> dict[str, dict]:
        """The DAE entry of every state scalar (for its stateSelect)."""
        out = {}
        for name, entry in (self.dae.get("x") or {}).items():
            for n in _scalar_names(name, _dims(entry)):
                out[n] = entry
        return out

    def _fixed_starts(self) -> tuple[set[str], set[int]]:
        """Scalar names of the states with fixed start values, and the indices of rumoca's
        initial equations that stand for them (our start equations replace those)."""
        names, replaced = set(), set()
        prefix = "fixed start initialization for "
        for index, eq in enumerate(self.dae.get("initial_equations") or []):
            origin = eq.get("origin", "")
            base = origin[len(prefix):] if origin.startswith(prefix) else None
            entry = (self.dae.get("x") or {}).get(base) if base else None
            if base and entry is not None:
                names.update(_scalar_names(base, _dims(entry)))
                replaced.add(index)
        return names, replaced

    def env_scalar(self, name: str) -> ca.SX:
        """The symbol of a scalar variable by its FMU name (``x`` or ``x[2]``)."""
        base, _, rest = name.partition("[")
        value = self.env[base]
        if rest:
            value = value[tuple(int(i) - 1 for i in rest[:-1].split(","))]
        # the element of a 0-d object array (an SX); numpy's stubs type every [()] as an array
        return arr(value)[()]  # type: ignore[return-value]

    def _names(self, *roles: str) -> list[str]:
        """FMU names of the variables of these roles, in the order of their vector."""
        return [v.name for v in sorted((v for v in self.variables if v.role in roles), key=lambda v: v.index)]

    # -- initialisation --------------------------------------------------------------------
    def _initialisation(self, model_equations: list[blt.Equation]) -> ca.SX:
        """x0 from the initial equations, the fixed starts, and start values where needed."""
        nx = len(self.x_syms)
        initial = (self.dae.get("initial_equations") or []) + self._dropped_initial_equations()
        if nx == 0 and not (self.d_syms and initial):
            return ca.SX(0, 1)
        evaluator = Evaluator(self._env_lookup, self.dae.get("functions") or {}, self.sources, der=self._init_der,
                              events=self.events)
        state_names = self._names(STATE)
        fixed_names, replaced = self._fixed_starts()
        position = {name: i for i, name in enumerate(state_names)}
        fixed = {position[n] for n in fixed_names if n in position}
        user_equations = self._equations(initial, self.dae.get("initial_structured_equations") or [],
                                         evaluator, frozenset(replaced))
        # States that index reduction made algebraic keep their fixed start values.
        user_equations += [blt.Equation(self.env_scalar(n) - self.demoted_starts[n], f"start value of {n}", "start")
                           for n in fixed_names if n in self.demoted_starts]
        # Unknowns of the initial system: states, derivatives, algebraics, and the discrete
        # variables that initial equations fix (events.py).
        fixed_discrete = events.initial_discrete(self.d_syms, user_equations)
        unknowns = self.x_syms + self.xd_syms + self.z_syms + self.internal_syms + fixed_discrete
        start_eq = [blt.Equation(self.x_syms[i] - self.xs_syms[i], f"start value of {state_names[i]}", "start")
                    for i in range(nx)]
        chosen = sorted(fixed)
        base = model_equations + user_equations
        # Add start equations for as many remaining states as the system lacks equations.
        missing = len(unknowns) - len(base) - len(chosen)
        if missing > 0:
            rows = blt.incidence(base + [start_eq[i] for i in chosen], unknowns)
            size = int(np.sum(blt.match(rows, len(unknowns)) >= 0))
            for i in range(nx):
                if missing == 0:
                    break
                if i in fixed:
                    continue
                trial = rows + [blt.incidence([start_eq[i]], unknowns)[0]]
                new_size = int(np.sum(blt.match(trial, len(unknowns)) >= 0))
                if new_size > size:
                    rows, size = trial, new_size
                    chosen.append(i)
                    missing -= 1
        equations = base + [start_eq[i] for i in sorted(chosen)]
        for i, var in enumerate(v for v in self.variables if v.role == STATE):
            var.exact_start = var.exact_start and i in chosen
        names = state_names + [f"der({n})" for n in state_names] + self._names(ALGEBRAIC, OUTPUT) + \
            [s.name() for s in self.internal_syms] + [s.name() for s in fixed_discrete]
        loops: list[blt.NonlinearLoop] = []
        solution = blt.solve(equations, unknowns, names, "the initialisation problem",
                             guesses=self.xs_syms + [0.0] * nx + self.z_starts + [0.0] * len(self.internal_syms)
                             + [0.0] * len(fixed_discrete),
                             loops=loops)
        first = len(solution) - len(fixed_discrete)
        self.discrete_init = dict(zip([s.name() for s in fixed_discrete], solution[first:]))
        self.init_values = dict(zip([s.name() for s in unknowns], solution))
        x0 = ca.vertcat(*solution[:nx]) if nx else ca.SX(0, 1)
        for loop in loops:  # a failed Newton iteration leaves no initial state: fmi2Error
            x0 = ca.if_else(loop.converged, x0, ca.SX.nan(nx, 1))
            self.init_converged = self.init_converged * loop.converged
        return x0

    def _dropped_initial_equations(self) -> list[dict]:
        """Initial equations on pre() of a discrete variable (``pre(y) = 1``) that rumoca 0.9.13
        leaves out of the DAE (for discrete Reals), taken from the flat model, matched by position."""
        from .expressions import _find_span

        kept = {(span.get("source"), span.get("start")) for span in
                (_find_span(eq.get("rhs")) for eq in self.dae.get("initial_equations") or []) if span}
        out = []
        for eq in self.front.flat.get("initial_equations") or []:
            residual = eq.get("residual")
            span = _find_span(residual)
            if not span or (span.get("source"), span.get("start")) in kept:
                continue
            if any((node.get("BuiltinCall") or {}).get("function") == "Pre" for node in _walk(residual)):
                out.append({"lhs": None, "rhs": residual, "origin": "initial equation on pre()"})
        return out

    def _init_der(self, value: Array, node: Any) -> Array:
        """In initial equations der(x) is an unknown like any other."""
        return self._der(value, node)

    # -- assertions ------------------------------------------------------------------------
    def _assertions(self, solved: dict[str, ca.SX]) -> list[Assertion]:
        out: list[Assertion] = []
        asserts = list(self.front.flat.get("assert_equations") or [])
        if not asserts:
            return out
        evaluator = Evaluator(self._env_lookup, self.dae.get("functions") or {}, self.sources,
                              types=self.declared_types)
        z_syms = self.z_syms + self.xd_syms
        z_vec = _vec(z_syms)
        values = _vec([solved[s.name()] for s in z_syms])
        # discrete variables and held conditions get their values at the initial event: an
        # assert on them is no check of parameters alone
        conditions = [c.held for c in self.events.conditions] if self.events is not None else []
        runtime = _vec(self.x_syms + self.u_syms + [self.t] + self.d_syms + self.pre_syms + conditions)
        for item in asserts:
            where = evaluator.where(item.get("condition"))
            cond = evaluator.scalar(item["condition"])
            message_node = item.get("message")
            try:
                message = str(evaluator.scalar(message_node)) if message_node else "assertion failed"
            except ExportError:
                message = self.sources.text(_span_of(message_node)) or "assertion failed"
            number = to_number(cond)
            if number is not None:
                if not number and (item.get("level") or "error") != "warning":
                    raise ExportError(f"assertion fails for the default parameters: {message} ({where})")
                continue
            cond = ca.SX(cond)
            if z_vec.numel():
                cond = ca.substitute(cond, z_vec, values)
            level = str(item.get("level") or "error").lower()
            out.append(Assertion(cond, message, "warning" if "warning" in level else "error", where,
                                 not (runtime.numel() and ca.depends_on(cond, runtime))))
        return out


def translate(front: FrontEndResult) -> OdeModel:
    """Translate a flattened model into an explicit ODE (see module docstring)."""
    return Translator(front).translate()


# -- helpers -------------------------------------------------------------------------------
def _unrolled_templates(structured: list) -> dict[int, tuple[dict, dict[str, int]]]:
    """For the for-equations rumoca did not materialise: equation index -> (template body,
    binder values). Every iteration is rebuilt from the template, materialised or not."""
    out: dict[int, tuple[dict, dict[str, int]]] = {}
    for item in structured:
        if item.get("interiors_materialized", True):
            continue
        binders = item["domain"]["binders"]
        names = [b.get("display_name") for b in binders]
        ranges = [range(int(b["lower"]), int(b["upper"]) + (1 if int(b.get("step", 1)) > 0 else -1),
                        int(b.get("step", 1))) for b in binders]
        body = item["template"]["body"]
        counts = item["equation_counts"]
        index = int(item["first_equation_index"])
        for k, values in enumerate(itertools.product(*ranges)):
            if k >= len(counts) or counts[k] != len(body):
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: a for-equation rumoca 0.9.13 left partly unrolled "
                    f"({item.get('origin', '?')}): iteration {k + 1} has {counts[k] if k < len(counts) else 0} "
                    f"equations, its template {len(body)}")
            for j, node in enumerate(body):
                out[index + j] = (node, _binder_values(node, names, values))
            index += counts[k]
    return out


def _binder_values(node: Any, names: list[str], values: tuple[int, ...]) -> dict[str, int]:
    """The loop indices of a template body: by their names, and by the names the body reads
    them under (in a component's for-equation rumoca writes the index ``f.i``: the loop
    index shadows any ``i`` of the component there)."""
    out = dict(zip(names, values))
    for item in _walk(node):
        ref = item.get("VarRef")
        if isinstance(ref, dict):
            name = ref.get("name")
            name = name.get("name") if isinstance(name, dict) else name
            for binder, value in zip(names, values):
                if isinstance(name, str) and name.endswith("." + binder):
                    out[name] = value
    return out


def _base_types(flat: dict) -> dict[str, str]:
    """Real, Integer or Boolean for every flat variable (type aliases resolved)."""
    names = flat.get("variable_type_names", {})
    out = {}
    for name, var in (flat.get("variables") or {}).items():
        declared = names.get(name, "Real")
        if declared in ("Real", "Integer", "Boolean", "String"):
            out[name] = declared
        else:
            out[name] = "Integer" if var.get("is_discrete_type") else "Real"
    return out


def _vec(items: list) -> ca.SX:
    if not items:
        return ca.SX(0, 1)
    return ca.SX(ca.vertcat(*items))


def _num(node: Any) -> float | None:
    if node is None:
        return None
    if isinstance(node, (int, float)):
        return float(node)
    if isinstance(node, dict) and "Literal" in node:
        (kind, value), = node["Literal"]["value"].items()
        return float(value) if kind in ("Real", "Integer") else None
    return None


def _numeric_start(value: Any) -> float | None:
    return to_number(value)


def _broadcast(value: Array, dims: list[int], name: str, where: str) -> Array:
    value = arr(value)
    if list(value.shape) == list(dims):
        return value
    value = _component_element(value, dims, name)
    if list(value.shape) == list(dims):
        return value
    if value.ndim == 0 and dims:
        out = np.empty(dims, dtype=object)
        out[...] = value[()]
        return out
    raise ExportError(f"{name}: value of shape {value.shape} for a variable of shape {tuple(dims)} ({where})")


def _component_element(value: Array, dims: list[int], name: str) -> Array:
    """The element of an array modifier that belongs to this scalar of a component array.

    rumoca hands ``Capacitor c[3](v(start = {1, 2, 3}))`` to every ``c[k].v`` whole; the
    leading axes of the value are the component array's, indexed by the last subscripts
    of the enclosing components in ``name`` (``c[2].v`` -> element 2)."""
    extra = value.ndim - len(dims)
    if extra <= 0 or list(value.shape[extra:]) != list(dims):
        return value
    path = name.rsplit(".", 1)[0] if "." in name else ""
    subscripts = [int(i) for group in re.findall(r"\[([\d,]+)\]", path) for i in group.split(",")]
    if len(subscripts) < extra:
        return value
    index = tuple(i - 1 for i in subscripts[-extra:])
    if any(not 0 <= i < n for i, n in zip(index, value.shape)):
        return value
    return arr(value[index])


def _residuals(lhs: Any, rhs: Any, origin: str, where: str) -> list:
    lhs, rhs = arr(lhs), arr(rhs)
    if lhs.shape != rhs.shape:
        if rhs.ndim == 0:
            rhs = _broadcast(rhs, list(lhs.shape), origin, where)
        else:
            raise ExportError(f"{origin} ({where}): sides of shape {lhs.shape} and {rhs.shape}")
    return [a - b for a, b in zip(scalars(lhs), scalars(rhs))]


_SOURCE_FUNCTIONS = {"sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
                     "exp", "log", "log10", "abs", "atan2"}


def _eval_source_expression(text: str, lookup) -> Array:
    """Evaluate a Modelica arithmetic expression given as source text (names, numbers,
    + - * / ^, elementary functions); raises ValueError for anything else."""
    import ast

    from .expressions import SCALAR_FUNCTIONS, _div, _elementwise, _modelica_mul, _pow

    tree = ast.parse(text.replace("^", "**").strip(), mode="eval")

    def ev(node) -> Array:
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
                and not isinstance(node.value, bool):
            return arr(float(node.value))
        if isinstance(node, ast.Name):
            value = lookup(node.id)
            if value is None:
                raise ValueError(node.id)
            return arr(value)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            value = ev(node.operand)
            return _elementwise(lambda a: -a, value) if isinstance(node.op, ast.USub) else value
        if isinstance(node, ast.BinOp):
            a, b = ev(node.left), ev(node.right)
            ops = {ast.Add: lambda x, y: x + y, ast.Sub: lambda x, y: x - y, ast.Div: _div, ast.Pow: _pow}
            if isinstance(node.op, ast.Mult):
                return _modelica_mul(a, b)
            if type(node.op) in ops:
                return _elementwise(ops[type(node.op)], a, b)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _SOURCE_FUNCTIONS \
                and not node.keywords:
            fn = SCALAR_FUNCTIONS[node.func.id.capitalize() if node.func.id != "log10" else "Log10"]
            return _elementwise(fn, *[ev(a) for a in node.args])
        raise ValueError(ast.dump(node))

    return ev(tree.body)


def _walk(*roots: Any):
    """Every dict node of nested lists/dicts, depth first."""
    stack = list(roots)
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            yield item
            stack.extend(v for v in item.values() if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend(item)


def _span_of(node: Any) -> dict | None:
    from .expressions import _find_span

    return _find_span(node)
