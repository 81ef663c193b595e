"""C code and modelDescription.xml for an :class:`~cablerobots.export.model.OdeModel`.

CasADi generates the model functions (``model_*.c``, see GENERATED_FILES); this module writes the tables the
FMI wrapper (``c/fmu_*.c``) reads (``model_data.h``) and the model description.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import casadi as ca
import numpy as np

from .. import __version__
from . import description, sparsity
from .frontend import RUMOCA_VERSION, Experiment
from .model import (
    ALGEBRAIC,
    CALCULATED,
    CONSTANT,
    DERIVATIVE,
    DISCRETE,
    INPUT,
    OPS,
    OUTPUT,
    PARAMETER,
    STATE,
    OdeModel,
    ScalarVariable,
)

# Value references index one array: [ x | der(x) | z | u | p | cp | constants | d ], followed
# by the held conditions of events (no value references).
LAYOUT = (STATE, DERIVATIVE, "z", INPUT, PARAMETER, CALCULATED, CONSTANT, DISCRETE)
SET_NONE, SET_PARAMETER, SET_INPUT, SET_START = 0, 1, 2, 3

# The C sources of an FMU's binary, shipped in its sources/ folder and listed in <SourceFiles>:
# the wrapper and the integrator (c/ of this package), the model's functions (generated here),
# and the headers they include (the FMI 2.0 headers come from fmpy, see build.fmi_headers).
# The wrapper by concern (c/fmu_wrapper.h says which file holds what), as the Reference-FMUs are.
WRAPPER_PARTS = ("fmu_common.c", "fmu_lifecycle.c", "fmu_getset.c", "fmu_state.c", "fmu_derivatives.c",
                 "fmu_me.c", "fmu_cs.c", "fmu_events.c", "fmu_statistics.c")
WRAPPER_SOURCES = (*WRAPPER_PARTS, "rosenbrock.c", "sparse_lu.c")
WRAPPER_HEADERS = ("fmu_wrapper.h", "rosenbrock.h", "sparse_lu.h")
# The generated functions go to four files that gcc compiles side by side: the three largest
# (the Jacobian, the ODE with every output, the directional derivatives) each to its own,
# the rest together; model_funcs.h includes the other headers.
GENERATED_FILES = {"model_jac": ("cr_jac",), "model_ode": ("cr_ode",), "model_dir": ("cr_dir",)}
GENERATED_REST = "model_funcs"
GENERATED_SOURCES = tuple(f"{name}.c" for name in (GENERATED_REST, *GENERATED_FILES))
GENERATED_HEADERS = (*(f"{name}.h" for name in (GENERATED_REST, *GENERATED_FILES)), "model_data.h")
SOURCE_FILES = WRAPPER_SOURCES + GENERATED_SOURCES


@dataclass
class GeneratedSources:
    directory: Path
    model_identifier: str
    guid: str
    c_files: list[Path]
    model_description: Path
    c_bytes: int


def ordered_variables(model: OdeModel) -> list[ScalarVariable]:
    """Variables in value-reference order (the layout of the wrapper's array)."""
    def group(v: ScalarVariable) -> int:
        role = "z" if v.role in (ALGEBRAIC, OUTPUT) else v.role
        return LAYOUT.index(role)

    return sorted(model.variables, key=lambda v: (group(v), v.index))


@dataclass
class JacobianColoring:
    """How d(xdot)/dx is evaluated: column groups that share no row get one forward sweep each;
    rows with many nonzeros (a body every cable pulls on) are taken from a symbolic Jacobian
    instead, so they do not force their columns into colours of their own.

    ``source[k]`` says where nonzero ``k`` (column-major, ``colind``/``row``) is found in the
    vector [compressed sweeps (nx x (n_colors + 1), the last column d(xdot)/dt) | the
    ``n_symbolic`` nonzeros of the symbolic rows]."""

    colind: list[int]
    row: list[int]
    color: list[int]
    n_colors: int
    source: list[int] = field(default_factory=list)
    dense_rows: list[int] = field(default_factory=list)
    n_symbolic: int = 0


def color_columns(sparsity: ca.Sparsity, skip_rows: frozenset[int] = frozenset()) -> JacobianColoring:
    """Greedy distance-2 column colouring (columns with a common row get different colours);
    rows in ``skip_rows`` do not count."""
    ncol = sparsity.size2()
    colind = [int(i) for i in sparsity.colind()]
    row = [int(i) for i in sparsity.row()]
    rows_of = [[i for i in row[colind[j]:colind[j + 1]] if i not in skip_rows] for j in range(ncol)]
    cols_of_row: dict[int, list[int]] = {}
    for j, rows in enumerate(rows_of):
        for i in rows:
            cols_of_row.setdefault(i, []).append(j)
    color = [-1] * ncol
    for j in sorted(range(ncol), key=lambda c: -len(rows_of[c])):
        taken = {color[k] for i in rows_of[j] for k in cols_of_row[i] if color[k] >= 0}
        c = 0
        while c in taken:
            c += 1
        color[j] = c
    n_colors = max(color, default=-1) + 1
    source = [row[k] + color[j] * sparsity.size1() for j in range(ncol) for k in range(colind[j], colind[j + 1])]
    return JacobianColoring(colind, row, color, n_colors, source)


def plan_jacobian(xdot: ca.SX, x: ca.SX, inputs: list[ca.SX], forward_cost: int
                  ) -> tuple[JacobianColoring, ca.SX | None]:
    """Colouring, and where it pays, the symbolic Jacobian of the densest rows.

    Rows with more than twice the median number of nonzeros are differentiated symbolically when
    that makes the whole Jacobian cheaper (in CasADi instructions) by a fifth or more and its
    code stays within five forward sweeps."""
    nx = x.shape[0]
    sparsity = ca.jacobian_sparsity(xdot, x) if nx else ca.Sparsity(0, 0)
    plain = color_columns(sparsity)
    counts = np.bincount(np.array(sparsity.row(), dtype=int), minlength=nx) if nx else np.zeros(0)
    if not nx or not counts.any():
        return plain, None
    threshold = max(8.0, 2 * float(np.median(counts[counts > 0])))
    dense_rows = [int(i) for i in np.flatnonzero(counts > threshold)]
    if not dense_rows:
        return plain, None
    hybrid = color_columns(sparsity, frozenset(dense_rows))
    symbolic = ca.jacobian(xdot[dense_rows], x)
    cost = ca.Function("dense_rows", inputs, [symbolic]).n_instructions()
    if (forward_cost * (hybrid.n_colors + 1) + cost > 0.8 * forward_cost * (plain.n_colors + 1)
            or cost > 5 * forward_cost):
        return plain, None
    # Nonzeros of the symbolic rows, in the column-major order CasADi stores them.
    position = {}
    sym = symbolic.sparsity()
    for j in range(sym.size2()):
        for k in range(sym.colind()[j], sym.colind()[j + 1]):
            position[(dense_rows[sym.row()[k]], j)] = k
    offset = nx * (hybrid.n_colors + 1)
    dense = set(dense_rows)
    hybrid.source = [offset + position[(i, j)] if i in dense else i + hybrid.color[j] * nx
                     for j in range(nx) for i in hybrid.row[hybrid.colind[j]:hybrid.colind[j + 1]]]
    hybrid.dense_rows = dense_rows
    hybrid.n_symbolic = sym.nnz()
    return hybrid, symbolic


def symbolic_jacobian(xdot: ca.SX, x: ca.SX, t: ca.SX) -> tuple[JacobianColoring, ca.SX, ca.SX]:
    """The whole of d(xdot)/dx as one sparse SX Jacobian, in the layout of the coloured plan
    with no colours: the compressed part is d(xdot)/dt alone, every nonzero is symbolic."""
    sparsity = ca.jacobian_sparsity(xdot, x)
    plan = color_columns(sparsity)
    jacobian = ca.jacobian(xdot, x)
    sym = jacobian.sparsity()
    nx = x.shape[0]
    position = {(sym.row()[k], j): k for j in range(sym.size2()) for k in range(sym.colind()[j], sym.colind()[j + 1])}
    plan.color = [0] * nx
    plan.n_colors = 0
    plan.source = [nx + position[(i, j)] for j in range(nx) for i in plan.row[plan.colind[j]:plan.colind[j + 1]]]
    plan.dense_rows = list(range(nx))
    plan.n_symbolic = sym.nnz()
    return plan, ca.densify(ca.jacobian(xdot, t)), jacobian.nz[:]


def model_functions(model: OdeModel, jacobian: str = "colored") -> tuple[list[ca.Function], JacobianColoring]:
    """The CasADi functions the wrapper calls (see c/fmu_*.c).

    ``jacobian`` = "colored": the Jacobian and the directional derivatives are built in MX on
    top of the SX right-hand side: one forward sweep of the SX function per colour of the
    Jacobian, in a loop, and the densest rows symbolically (:func:`plan_jacobian`);
    "symbolic": one sparse SX Jacobian (:func:`symbolic_jacobian`); "auto": the one with fewer
    CasADi instructions."""
    if jacobian not in ("colored", "symbolic", "auto"):
        raise ValueError(f"unknown Jacobian option {jacobian!r}")
    t, x, u, p, cp, xs = model.t, model.x, model.u, model.p, model.cp, model.xs
    nx, nu = x.shape[0], u.shape[0]
    dense = ca.densify
    outputs = sorted(v.index for v in model.variables if v.role == OUTPUT)
    y = ca.vertcat(*[model.z[i] for i in outputs]) if outputs else ca.SX(0, 1)
    rhs = ca.Function("cr_rhs", [t, x, u, p, cp], [dense(model.xdot)])
    rhs_y = ca.Function("cr_rhs_outputs", [t, x, u, p, cp], [dense(model.xdot), dense(y)])
    mt, mx, mu, mp, mcp = (ca.MX.sym(n, s.shape[0]) for n, s in
                           (("t", t), ("x", x), ("u", u), ("p", p), ("cp", cp)))
    args = [mt, mx, mu, mp, mcp]
    # Jacobian columns by colour, plus one column for d(xdot)/dt; the densest rows symbolically.
    forward = rhs.forward(1)
    coloring, symbolic = plan_jacobian(model.xdot, x, [t, x, u, p, cp], forward.n_instructions())
    jac = None
    if jacobian != "colored" and nx:
        whole, dfdt, nonzeros = symbolic_jacobian(model.xdot, x, t)
        candidate = ca.Function("cr_jac", [t, x, u, p, cp], [dfdt, nonzeros])
        colored_cost = forward.n_instructions() * (coloring.n_colors + 1) + (
            0 if symbolic is None else ca.Function("rows", [t, x, u, p, cp], [symbolic]).n_instructions())
        if jacobian == "symbolic" or candidate.n_instructions() < colored_cost:
            coloring, jac = whole, candidate
    if jac is None:
        ncol = coloring.n_colors + 1
        seed_x = np.zeros((nx, ncol))
        for j, c in enumerate(coloring.color):
            seed_x[j, c] = 1.0
        seed_t = np.zeros((1, ncol))
        seed_t[0, -1] = 1.0
        sweep = forward.map(ncol, "serial")
        xdot = rhs(*args)
        compressed = sweep(*args, xdot, ca.DM(seed_t), ca.DM(seed_x), ca.DM.zeros(nu, ncol),
                           ca.DM.zeros(p.shape[0], ncol), ca.DM.zeros(cp.shape[0], ncol))
        rows = ca.MX(0, 1)
        if symbolic is not None:
            rows = ca.Function("cr_dense_rows", [t, x, u, p, cp], [symbolic.nz[:]])(*args)
        jac = ca.Function("cr_jac", args, [dense(compressed), dense(rows)])
    # Directional derivatives of (xdot, outputs) along (dx, du).
    mdx, mdu = ca.MX.sym("dx", nx), ca.MX.sym("du", nu)
    nominal = rhs_y(*args)
    seeds = rhs_y.forward(1)(*args, *nominal, ca.MX.zeros(1), mdx, mdu, ca.MX.zeros(p.shape[0]),
                             ca.MX.zeros(cp.shape[0]))
    direction = ca.Function("cr_dir", [*args, mdx, mdu], [dense(seeds[0]), dense(seeds[1])])
    checks = ca.vertcat(*[a.condition for a in model.assertions]) if model.assertions else ca.SX(0, 1)
    functions = [
        ca.Function("cr_calc", [p], [dense(model.calc)]),
        ca.Function("cr_start", [p, cp], [dense(model.start)]),
        ca.Function("cr_init", [t, u, p, cp, xs], [dense(model.init)]),
        rhs,
        ca.Function("cr_ode", [t, x, u, p, cp], [dense(model.xdot), dense(model.z)]),
        jac,
        direction,
        ca.Function("cr_check", [t, x, u, p, cp], [dense(checks)]),
        *_event_functions(model),
    ]
    return functions, coloring


def _event_functions(model: OdeModel) -> list[ca.Function]:
    """cr_event (one event iteration), cr_ind (event indicators), cr_rate (their time
    derivatives), cr_tev (time event instants and sample intervals), cr_dinit (discrete
    variables after the initial equations); see c/fmu_events.c. None for a model without events."""
    ev = model.events
    if ev is None:
        return []
    t, x, u, p, cp = model.t, model.x, model.u, model.p, model.cp
    dense = ca.densify
    return [
        ca.Function("cr_event", [t, x, u, p, cp, ev.flags, ev.pre],
                    [dense(ev.x_new), dense(ev.d_new), dense(ev.r_new)]),
        ca.Function("cr_ind", [t, x, u, p, cp], [dense(ev.indicators)]),
        ca.Function("cr_rate", [t, x, u, p, cp], [dense(ev.indicator_rates)]),
        ca.Function("cr_tev", [p, cp], [dense(ev.event_times), dense(ev.sample_intervals)]),
        ca.Function("cr_dinit", [t, u, p, cp, model.xs], [dense(ev.initial_discrete())]),
    ]


def generate(model: OdeModel, model_identifier: str, experiment: Experiment, directory: Path,
             guid: str, fmi_type: str = "me_cs", linear_solver: str = "auto",
             version: str | None = None) -> GeneratedSources:
    """Write the model functions (GENERATED_SOURCES and their headers), model_data.h and
    modelDescription.xml into ``directory``.

    ``linear_solver`` of the Co-Simulation integrator: "auto" (sparse LU when it pays, see
    :func:`.sparsity.plan`), "sparse" or "dense". ``version`` is the library's (the
    ``version`` annotation of its top-level package)."""
    directory.mkdir(parents=True, exist_ok=True)
    functions, coloring = model_functions(model, jacobian="auto")
    lu = sparsity.plan(len(coloring.color), coloring.colind, coloring.row, linear_solver)
    c_files = []
    placed = {name: file for file, names in GENERATED_FILES.items() for name in names}
    for file in (GENERATED_REST, *GENERATED_FILES):
        # a file is written even when none of its functions exist (SOURCE_FILES is fixed)
        generator = ca.CodeGenerator(f"{file}.c", {"with_header": True, "casadi_real": "double"})
        for f in functions:
            if placed.get(f.name(), GENERATED_REST) == file:
                generator.add(f)
        generator.generate(str(directory) + "/")
        _make_portable(directory / f"{file}.c")
        c_files.append(directory / f"{file}.c")
    header = directory / f"{GENERATED_REST}.h"
    header.write_text(header.read_text() + "".join(f'#include "{file}.h"\n' for file in GENERATED_FILES))
    variables = ordered_variables(model)
    flops = {f.name(): arithmetic_operations(f) for f in functions if f.name() in ("cr_rhs", "cr_jac")}
    data, guard, rest = _model_data(model, variables, model_identifier, guid, coloring, lu).rpartition("#endif")
    data += f"#define CR_RHS_FLOPS {flops['cr_rhs']}\n#define CR_JAC_FLOPS {flops['cr_jac']}\n"
    data += f"#define DEFAULT_TOLERANCE {_default_tolerance(experiment)!r}\n"
    (directory / "model_data.h").write_text(data + guard + rest)
    description = directory / "modelDescription.xml"
    description.write_text(_model_description(model, variables, model_identifier, guid, experiment,
                                                fmi_type, version))
    return GeneratedSources(directory, model_identifier, guid, c_files, description,
                            sum(c.stat().st_size for c in c_files))


def _default_tolerance(experiment: Experiment) -> float:
    """The Co-Simulation tolerance when the importer sets none: the experiment's, else 1e-6."""
    tolerance = experiment.tolerance
    return float(tolerance) if tolerance is not None and 0 < tolerance < 1 else 1e-6


def arithmetic_operations(f: ca.Function) -> int:
    """Floating-point operations of one call of an SX function (inputs, outputs, constants
    and copies not counted); -1 for other functions."""
    if not f.is_a("SXFunction"):
        return -1
    skip = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_ASSIGN, ca.OP_PARAMETER}
    return sum(1 for k in range(f.n_instructions()) if f.instruction_id(k) not in skip)


def _make_portable(path: Path) -> None:
    """CasADi writes ``casadi_copy(0, 0, 0+ i*0)`` for an empty repmat (no calculated
    parameters): an integer passed as a pointer, which C99 forbids and GCC 14 refuses. It copies
    nothing; drop it so the sources build with any C99 compiler."""
    text = path.read_text()
    fixed = text.replace("casadi_copy(0, 0, 0+ i*0);", "/* empty copy */")
    if fixed != text:
        path.write_text(fixed)


def _c_double(value: float | None) -> str:
    if value is None:
        return "0.0"
    if math.isnan(value):
        return "NAN"
    if math.isinf(value):
        return "INFINITY" if value > 0 else "-INFINITY"
    return repr(float(value))


def _c_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _c_array(ctype: str, name: str, items: list[str]) -> str:
    body = ", ".join(items) if items else "0"
    return f"static const {ctype} {name}[{max(len(items), 1)}] = {{{body}}};\n"


def _model_data(model: OdeModel, variables: list[ScalarVariable], identifier: str, guid: str,
                coloring: JacobianColoring, lu: sparsity.SparseLU | None = None) -> str:
    counts = {role: 0 for role in LAYOUT}
    for v in variables:
        counts["z" if v.role in (ALGEBRAIC, OUTPUT) else v.role] += 1
    states = [v for v in variables if v.role == STATE]
    start = []
    settable = []
    for v in variables:
        start.append(_c_double(v.start if v.role in (STATE, INPUT, PARAMETER, CONSTANT, DISCRETE) else None))
        if v.role == PARAMETER:
            settable.append(str(SET_PARAMETER))
        elif v.role == INPUT:
            settable.append(str(SET_INPUT))
        elif v.role == STATE and v.exact_start:
            settable.append(str(SET_START))
        else:
            settable.append(str(SET_NONE))
    lines = [
        "/* Generated by cablerobots.export.codegen: tables of the FMI wrapper. */",
        "#ifndef MODEL_DATA_H",
        "#define MODEL_DATA_H",
        f"#define MODEL_IDENTIFIER {_c_string(identifier)}",
        f"#define MODEL_GUID {_c_string(guid)}",
        f"#define NX {counts[STATE]}",
        f"#define NZ {counts['z']}",
        f"#define NU {counts[INPUT]}",
        f"#define NP {counts[PARAMETER]}",
        f"#define NCP {counts[CALCULATED]}",
        f"#define NC {counts[CONSTANT]}",
        f"#define N_ASSERT {len(model.assertions)}",
        f"#define JAC_NNZ {len(coloring.row)}",
        f"#define JAC_NCOLORS {coloring.n_colors}",
        f"#define JAC_NSYMBOLIC {coloring.n_symbolic}",
        f"#define NY {sum(1 for v in variables if v.role == OUTPUT)}",
        f"#define SET_NONE {SET_NONE}",
        f"#define SET_PARAMETER {SET_PARAMETER}",
        f"#define SET_INPUT {SET_INPUT}",
        f"#define SET_START {SET_START}",
        "",
        _c_array("double", "R_START", start),
        _c_array("unsigned char", "SETTABLE", settable),
        _c_array("char", "STATE_START_EXACT", ["1" if v.exact_start else "0" for v in states]),
        _c_array("double", "STATE_NOMINAL", [_c_double(abs(v.nominal) if v.nominal else 1.0) for v in states]),
        _c_array("char* const", "VAR_NAME", [_c_string(v.name) for v in variables]),
        _c_array("char* const", "ASSERT_MESSAGE",
                 [_c_string(f"{a.message} ({a.where})") for a in model.assertions]),
        _c_array("int", "JAC_COLIND", [str(i) for i in coloring.colind]),
        _c_array("int", "JAC_ROW", [str(i) for i in coloring.row]),
        _c_array("int", "JAC_COLOR", [str(i) for i in coloring.color]),
        _c_array("int", "JAC_SOURCE", [str(i) for i in coloring.source]),
        _c_array("int", "Z_OUTPUT_INDEX", _output_positions(variables)),
        _c_array("char", "ASSERT_IS_ERROR", ["1" if a.level == "error" else "0" for a in model.assertions]),
        _c_array("char", "ASSERT_PARAMETERS_ONLY", ["1" if a.parameters_only else "0" for a in model.assertions]),
        *_sparse_lu_tables(lu),
        *_event_tables(model, counts[DISCRETE]),
        "#endif",
        "",
    ]
    return "\n".join(lines)


def _event_tables(model: OdeModel, n_discrete: int) -> list[str]:
    """Sizes and tables of events (events.py): ND discrete variables, NREL held conditions of
    kind REL_KIND, NIND event indicators (IND_REL: their condition, IND_OP: its operator)."""
    ev = model.events
    if ev is None:
        return ["#define HAS_EVENTS 0", "#define ND 0", "#define NREL 0", "#define NIND 0"]
    kinds = [str(c.kind) for c in ev.conditions]
    ops = [str(OPS.index(ev.conditions[k].op)) for k in ev.indicator_conditions]
    return [
        "#define HAS_EVENTS 1",
        f"#define ND {n_discrete}",
        f"#define NREL {len(ev.conditions)}",
        f"#define NIND {ev.n_indicators}",
        _c_array("unsigned char", "REL_KIND", kinds),
        _c_array("int", "IND_REL", [str(k) for k in ev.indicator_conditions]),
        _c_array("unsigned char", "IND_OP", ops),
        _c_array("char* const", "REL_TEXT", [_c_string(f"{c.text} ({c.where})") for c in ev.conditions]),
    ]


def _sparse_lu_tables(lu: sparsity.SparseLU | None) -> list[str]:
    """USE_SPARSE_LU and, when set, the static-pivot LU of W = I/(h*gamma) - J (c/sparse_lu.h):
    the pivot order, the factor pattern and where each Jacobian non-zero goes in it."""
    if lu is None:
        return ["#define USE_SPARSE_LU 0"]
    def ints(values: list[int]) -> list[str]:
        return [str(v) for v in values]

    return [
        (f"/* sparse LU: nnz(L+U) = {lu.nnz} of n^2 = {lu.n * lu.n}, {lu.flops} flops per "
         f"factorisation (dense {lu.dense_flops}) */"),
        "#define USE_SPARSE_LU 1",
        f"#define LU_NNZ {lu.nnz}",
        _c_array("int", "LU_PERM", ints(lu.perm)),
        _c_array("int", "LU_COLPTR", ints(lu.colptr)),
        _c_array("int", "LU_ROWIND", ints(lu.rowind)),
        _c_array("int", "LU_DIAG", ints(lu.diag)),
        _c_array("int", "LU_JAC_MAP", ints(lu.jac_map)),
    ]


def _output_positions(variables: list[ScalarVariable]) -> list[str]:
    """For every z: its position among the outputs (directional derivatives), or -1."""
    out, k = [], 0
    for v in variables:
        if v.role in (ALGEBRAIC, OUTPUT):
            out.append(str(k) if v.role == OUTPUT else "-1")
            k += v.role == OUTPUT
    return out


def _attr(name: str, value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        text = repr(value) if math.isfinite(value) else ("INF" if value > 0 else "-INF")
        return f" {name}=\"{text}\""
    return f" {name}={quoteattr(str(value))}"


def _fmi_value(v: ScalarVariable, value: float | None):
    if value is None:
        return None
    if v.type == "Integer":
        return str(int(value))
    if v.type == "Boolean":
        return "true" if value else "false"
    return float(value)


def _model_description(model: OdeModel, variables: list[ScalarVariable], identifier: str, guid: str,
                       experiment: Experiment, fmi_type: str, version: str | None = None) -> str:
    position = {id(v): k + 1 for k, v in enumerate(variables)}
    states = [v for v in variables if v.role == STATE]
    units = sorted({v.unit for v in variables if v.unit})
    out = ['<?xml version="1.0" encoding="UTF-8"?>']
    out.append(
        "<fmiModelDescription"
        + _attr("fmiVersion", "2.0")
        + _attr("modelName", model.name)
        + _attr("guid", guid)
        + _attr("description", model.description or None)
        + _attr("version", version)
        + _attr("generationTool",  # casadi has __version__; its stubs (casadi.pyi) lack it
                f"CableRobots {__version__} builtin exporter (rumoca {RUMOCA_VERSION}, CasADi {ca.__version__})")  # type: ignore[attr-defined]
        + _attr("variableNamingConvention", "structured")
        + _attr("numberOfEventIndicators", str(model.events.n_indicators if model.events else 0))
        + ">"
    )
    capabilities = ('providesDirectionalDerivative="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" '
                    'canNotUseMemoryManagementFunctions="false"')
    source_files = ["    <SourceFiles>", *[f'      <File name="{name}"/>' for name in SOURCE_FILES],
                    "    </SourceFiles>"]
    if fmi_type in ("me", "me_cs"):
        out.append(f'  <ModelExchange modelIdentifier="{identifier}" {capabilities}>')
        out += source_files + ["  </ModelExchange>"]
    if fmi_type in ("cs", "me_cs"):
        out.append(f'  <CoSimulation modelIdentifier="{identifier}" {capabilities} '
                   'canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" '
                   'maxOutputDerivativeOrder="0">')
        out += source_files + ["  </CoSimulation>"]
    out += description.unit_definitions(units, _attr)
    if any(x is not None for x in (experiment.start_time, experiment.stop_time, experiment.tolerance,
                                    experiment.interval)):
        out.append("  <DefaultExperiment" + _attr("startTime", experiment.start_time)
                   + _attr("stopTime", experiment.stop_time) + _attr("tolerance", experiment.tolerance)
                   + _attr("stepSize", experiment.interval) + "/>")
    out.append("  <ModelVariables>")
    for vr, v in enumerate(variables):
        causality, variability, initial = _fmi_kind(v)
        out.append(f"    <!-- {position[id(v)]} -->")
        out.append("    <ScalarVariable" + _attr("name", v.name) + _attr("valueReference", str(vr))
                   + _attr("description", v.description) + _attr("causality", causality)
                   + _attr("variability", variability) + _attr("initial", initial) + ">")
        has_start = (initial in ("exact", "approx") or causality in ("input", "parameter")
                     or variability == "constant")
        start = _fmi_value(v, v.start) if has_start else None
        if v.type == "Real":
            derivative = position[id(states[v.state()])] if v.role == DERIVATIVE else None
            out.append("      <Real" + _attr("unit", v.unit) + _attr("min", v.min) + _attr("max", v.max)
                       + _attr("nominal", v.nominal) + _attr("start", start)
                       + _attr("derivative", None if derivative is None else str(derivative)) + "/>")
        else:
            out.append(f"      <{v.type}" + _attr("start", start) + "/>")
        out.append("    </ScalarVariable>")
    out.append("  </ModelVariables>")
    out.append("  <ModelStructure>")
    dependencies = description.dependencies(model, position)
    outputs = [v for v in variables if v.role == OUTPUT or v.is_output]
    derivatives = sorted((v for v in variables if v.role == DERIVATIVE), key=lambda v: v.state())
    initial_unknowns = sorted((v for v in variables if v.role in (OUTPUT, DERIVATIVE, CALCULATED) or v.is_output
                               or (v.role == STATE and not v.exact_start)), key=lambda v: position[id(v)])
    for kind, unknowns in (("Outputs", outputs), ("Derivatives", derivatives), ("InitialUnknowns", initial_unknowns)):
        if unknowns:
            out.append(f"    <{kind}>")
            out += [f'      <Unknown index="{position[id(v)]}"'
                    f'{description.dependency_attribute(dependencies.get((kind, position[id(v)])))}/>'
                    for v in unknowns]
            out.append(f"    </{kind}>")
    out.append("  </ModelStructure>")
    out.append("</fmiModelDescription>")
    return "\n".join(out) + "\n"


def _fmi_kind(v: ScalarVariable) -> tuple[str, str, str | None]:
    """causality, variability, initial."""
    if v.role == PARAMETER:
        return "parameter", "fixed", None
    if v.role == CALCULATED:
        return "calculatedParameter", "fixed", "calculated"
    if v.role == CONSTANT:
        return "local", "constant", None
    if v.role == INPUT:
        return "input", "continuous", None
    if v.role == OUTPUT:
        return "output", "continuous", "calculated"
    if v.role == STATE:
        return "local", "continuous", "exact" if v.exact_start else "calculated"
    if v.role == DISCRETE:
        return "output" if v.is_output else "local", "discrete", "calculated"
    return "local", "continuous", "calculated"

