"""The exporter's data model: what the pipeline stages hand each other.

- the FMU's scalar variables and their roles (:class:`ScalarVariable`);
- the explicit ODE the translator builds and the code generator reads (:class:`OdeModel`), with
  its assertions and its event system (:class:`EventSystem` of held :class:`Condition` s);
- what an export did (:class:`ExportReport`).

Only data lives here: the stages (frontend, translate, events, state_sets, codegen, build) import
it, it imports none of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # annotations only: importing the package (the CLI, ExportReport) stays free of CasADi
    import casadi as ca

# FMI roles of scalar variables.
STATE, DERIVATIVE, ALGEBRAIC, OUTPUT, INPUT = "state", "derivative", "algebraic", "output", "input"
PARAMETER, CALCULATED, CONSTANT = "parameter", "calculatedParameter", "constant"
DISCRETE = "discrete"  # discrete-time Real, Integer and Boolean variables (events.py)

# Kinds of held conditions (REL_KIND in model_data.h).
STATE_EVENT, TIME_EVENT, DISCRETE_CHANGE, SAMPLE = 0, 1, 2, 3
# Relational operators of event indicators (IND_OP in model_data.h): live = op(indicator, 0).
OPS = ("Gt", "Ge", "Lt", "Le", "Eq", "Neq")


@dataclass
class ScalarVariable:
    """One scalar of the FMU interface."""

    name: str
    role: str
    type: str = "Real"  # Real, Integer, Boolean
    unit: str | None = None
    description: str | None = None
    start: float | None = None  # numeric start/value where it is a literal
    exact_start: bool = False  # a state whose start the user may set before initialisation
    state_index: int | None = None  # for derivatives: which state
    index: int = -1  # position inside its role's vector (x, z, u, p, cp, constants)
    min: float | None = None
    max: float | None = None
    nominal: float | None = None
    is_output: bool = False  # a discrete variable that is an output of the model

    def state(self) -> int:
        """``state_index``, which derivatives have."""
        if self.state_index is None:
            raise AssertionError(f"{self.name} is not a derivative: it has no state")
        return self.state_index


@dataclass
class Assertion:
    condition: ca.SX
    message: str
    level: str  # "error" or "warning"
    where: str
    parameters_only: bool


@dataclass
class Condition:
    """One held condition: a relation ``lhs op rhs`` or a ``sample(start, interval)``."""

    index: int
    held: ca.SX  # its value between events (an input of the model functions)
    live: ca.SX  # placeholder for its value at an event (substituted before solving)
    where: str
    text: str
    op: str | None = None
    lhs: Any = None  # held form: inner conditions as held symbols
    rhs: Any = None
    start: Any = None  # sample
    interval: Any = None
    kind: int = STATE_EVENT
    indicator: ca.SX | None = None  # lhs - rhs in continuous time (states, inputs, time)
    event_time: ca.SX | None = None  # time events: the instant, in parameters
    value: Any = None  # a when-condition of rumoca's condition array kept as such, at the event

    def indicator_expr(self) -> ca.SX:
        """``indicator``, which state and time events have."""
        if self.indicator is None:
            raise AssertionError(f"condition {self.text} ({self.where}) has no indicator")
        return self.indicator


@dataclass
class EventSystem:
    """What the code generator needs for the events of a model (see events.py)."""

    conditions: list[Condition]
    discrete: ca.SX  # d: discrete variables (Integer, Boolean, discrete Real)
    pre: ca.SX  # their pre() values
    held: ca.SX  # r: held conditions
    flags: ca.SX  # [initial(), due/firing flag of every condition, pre(initial())]
    x_new: ca.SX  # after one event iteration, in (t, x, u, p, cpx, flags, pre)
    d_new: ca.SX
    r_new: ca.SX
    indicators: ca.SX  # of the state-event conditions, in (t, x, u, p, cpx)
    indicator_rates: ca.SX  # their time derivatives in continuous time, in (t, x, u, p, cpx)
    event_times: ca.SX  # per condition: time event instant / sample start (p, cpx)
    sample_intervals: ca.SX
    indicator_conditions: list[int] = field(default_factory=list)
    d_init: ca.SX | None = None  # d after the initial equations, in (t, u, p, cpx, xs) like x0

    def initial_discrete(self) -> ca.SX:
        """``d_init``, which the translator sets once the initial equations are solved."""
        if self.d_init is None:
            raise AssertionError("the event system's d_init is used before the initial equations set it")
        return self.d_init

    @property
    def n_indicators(self) -> int:
        return len(self.indicator_conditions)


@dataclass
class OdeModel:
    """An explicit ODE with everything the code generator needs."""

    name: str
    description: str
    variables: list[ScalarVariable]
    t: ca.SX
    x: ca.SX
    u: ca.SX
    p: ca.SX
    cp: ca.SX
    xs: ca.SX
    calc: ca.SX  # cp expressions in p
    start: ca.SX  # xs expressions in p, cp
    init: ca.SX  # x0 in t, u, p, cp, xs
    xdot: ca.SX  # in t, x, u, p, cp
    z: ca.SX  # in t, x, u, p, cp
    assertions: list[Assertion] = field(default_factory=list)
    # Events (events.py); where there are, cp is [calculated parameters | one placeholder per
    # constant | discrete variables | held conditions], the layout of the wrapper's array.
    events: EventSystem | None = None

    def role(self, role: str) -> list[ScalarVariable]:
        return [v for v in self.variables if v.role == role]


@dataclass
class ExportReport:
    """What an export did and how long each stage took (seconds)."""

    fmu: Path
    backend: str
    rebuilt: bool
    timings: dict[str, float] = field(default_factory=dict)
    n_states: int | None = None
    n_variables: int | None = None
    c_bytes: int | None = None
