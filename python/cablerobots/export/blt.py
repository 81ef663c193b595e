"""Sort and solve a square system of scalar equations: matching, BLT, block solution.

Given residuals r_i(v) = 0 in unknowns v (CasADi SX scalars), find an assignment of one
unknown per equation (maximum bipartite matching), order the equations into strongly
connected blocks (Tarjan; block lower triangular form) and solve each block for its
unknowns in terms of everything computed before it. Blocks that are linear in their
unknowns are solved symbolically; nonlinear ones by an unrolled Newton iteration
(:mod:`.nonlinear`, with tearing).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_bipartite_matching

from ..errors import ExportError, UnsupportedConstructError
from . import nonlinear

# Linear blocks up to this size are solved symbolically; larger ones would bloat the C code.
MAX_SYMBOLIC_BLOCK = 24
# Larger linear blocks: solved symbolically when sparse and the solution stays this small.
MAX_LINEAR_BLOCK = 400
SPARSE_ENTRIES_PER_ROW = 6
MAX_LINEAR_OPERATIONS = 200_000


@dataclass
class Equation:
    """One scalar residual equation and where it came from (for error messages)."""

    residual: ca.SX
    origin: str
    where: str


@dataclass
class Block:
    equations: list[int]
    unknowns: list[int]


def incidence(equations: list[Equation], unknowns: list[ca.SX]) -> list[list[int]]:
    """For every equation, the indices of the unknowns it contains."""
    index = {u.name(): i for i, u in enumerate(unknowns)}
    rows = []
    for eq in equations:
        names = {s.name() for s in ca.symvar(eq.residual)}
        rows.append(sorted(index[n] for n in names if n in index))
    return rows


def match(rows: list[list[int]], n_unknowns: int) -> np.ndarray:
    """Maximum matching: for each equation the unknown it solves for, or -1."""
    data, indices, indptr = [], [], [0]
    for row in rows:
        indices.extend(row)
        data.extend([1] * len(row))
        indptr.append(len(indices))
    graph = csr_matrix((data, indices, indptr), shape=(len(rows), n_unknowns))
    return maximum_bipartite_matching(graph, perm_type="column")


def sort_blocks(rows: list[list[int]], assignment: np.ndarray) -> list[Block]:
    """Tarjan's strongly connected components of the equation dependency graph, in the
    order they must be solved (a block only uses unknowns solved in earlier blocks)."""
    solver_of = {int(v): e for e, v in enumerate(assignment)}
    n = len(rows)
    edges = [[solver_of[v] for v in row if solver_of.get(v, e) != e] for e, row in enumerate(rows)]
    order: list[Block] = []
    index_of = [-1] * n
    low = [0] * n
    on_stack = [False] * n
    stack: list[int] = []
    counter = 0
    for root in range(n):
        if index_of[root] >= 0:
            continue
        work = [(root, 0)]
        while work:
            node, child = work.pop()
            if child == 0:
                index_of[node] = low[node] = counter
                counter += 1
                stack.append(node)
                on_stack[node] = True
            recurse = False
            for k in range(child, len(edges[node])):
                nxt = edges[node][k]
                if index_of[nxt] < 0:
                    work.append((node, k + 1))
                    work.append((nxt, 0))
                    recurse = True
                    break
                if on_stack[nxt]:
                    low[node] = min(low[node], index_of[nxt])
            if recurse:
                continue
            if low[node] == index_of[node]:
                members = []
                while True:
                    top = stack.pop()
                    on_stack[top] = False
                    members.append(top)
                    if top == node:
                        break
                members.sort()
                order.append(Block(members, [int(assignment[e]) for e in members]))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
    return order


@dataclass
class NonlinearLoop:
    """A nonlinear block solved by Newton: its convergence condition and a description."""

    converged: ca.SX
    description: str


def _nonlinear_block(residuals, block: Block, unknowns, names, equations, system, guesses, loops) -> list:
    if len(block.unknowns) > MAX_SYMBOLIC_BLOCK:
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: a nonlinear algebraic loop of {len(block.unknowns)} unknowns "
            f"in {system} (at most {MAX_SYMBOLIC_BLOCK}): {describe(equations, block.equations)}")
    start = [guesses[j] if guesses is not None and guesses[j] is not None else 0.0 for j in block.unknowns]
    solved = nonlinear.solve_block(residuals, [unknowns[j] for j in block.unknowns], start)
    if loops is not None:
        loops.append(NonlinearLoop(solved.converged, (
            f"nonlinear algebraic loop in {system} for {', '.join(names[j] for j in block.unknowns[:6])} "
            f"({describe(equations, block.equations)})")))
    return solved.values


def _large_linear_block(jac: ca.SX, offset: ca.SX, block: Block, equations: list[Equation], system: str) -> list:
    """A linear loop of more than MAX_SYMBOLIC_BLOCK unknowns (MSL's CauerLowPassAnalog: 25),
    solved symbolically where its Jacobian is sparse (a circuit's: a few entries a row), so
    CasADi's sparse QR keeps the solution small; refused where it would not be."""
    n = jac.shape[0]
    where = f"in {system}: {describe(equations, block.equations)}"
    if n > MAX_LINEAR_BLOCK or jac.nnz() > SPARSE_ENTRIES_PER_ROW * n:
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: a linear algebraic loop of {n} unknowns with {jac.nnz()} Jacobian "
            f"entries (at most {MAX_SYMBOLIC_BLOCK} unknowns, or {MAX_LINEAR_BLOCK} with at most "
            f"{SPARSE_ENTRIES_PER_ROW} entries a row) {where}")
    x = ca.solve(jac, -offset)
    values = [x[i] for i in range(x.shape[0])]
    operations = ca.Function("linear_block", [ca.vertcat(*ca.symvar(x))], [x]).n_instructions() \
        if ca.symvar(x) else 0
    if operations > MAX_LINEAR_OPERATIONS:
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: a linear algebraic loop of {n} unknowns whose solution takes "
            f"{operations} operations (at most {MAX_LINEAR_OPERATIONS}) {where}")
    return values


def describe(equations: list[Equation], ids: list[int], limit: int = 4) -> str:
    parts = [f"{equations[i].origin} ({equations[i].where})" for i in ids[:limit]]
    more = f" and {len(ids) - limit} more" if len(ids) > limit else ""
    return "; ".join(parts) + more


def solve(
    equations: list[Equation],
    unknowns: list[ca.SX],
    names: list[str],
    system: str,
    on_unmatched: Callable[[list[int], list[int]], None] | None = None,
    guesses: list | None = None,
    loops: list[NonlinearLoop] | None = None,
) -> list[ca.SX]:
    """Solve ``equations`` for ``unknowns``; returns one expression per unknown in terms of
    the remaining (known) symbols. ``names`` name the unknowns in error messages.

    Nonlinear blocks are solved by unrolled Newton iterations (:mod:`.nonlinear`) from
    ``guesses`` (one start value per unknown; 0 where not given); each is appended to
    ``loops`` with its convergence condition."""
    if len(equations) != len(unknowns):
        raise ExportError(
            f"{system} is not balanced: {len(equations)} equations for {len(unknowns)} unknowns"
        )
    rows = incidence(equations, unknowns)
    assignment = match(rows, len(unknowns))
    unmatched_eqs = [i for i, v in enumerate(assignment) if v < 0]
    if unmatched_eqs:
        matched = {int(v) for v in assignment if v >= 0}
        unmatched_vars = [j for j in range(len(unknowns)) if j not in matched]
        if on_unmatched is not None:
            on_unmatched(unmatched_eqs, unmatched_vars)
        raise ExportError(
            f"{system} is structurally singular: no unknown left for "
            f"{describe(equations, unmatched_eqs)}; undetermined: "
            f"{', '.join(names[j] for j in unmatched_vars[:6])}"
        )
    solution: list[ca.SX | None] = [None] * len(unknowns)
    known: dict[str, ca.SX] = {}
    for block in sort_blocks(rows, assignment):
        residuals = [equations[e].residual for e in block.equations]
        block_vars = [unknowns[v] for v in block.unknowns]
        # every CasADi call from Python costs tens of microseconds and most blocks are one
        # equation: a single scalar is not stacked (vertcat of one is the same expression)
        residual = residuals[0] if len(residuals) == 1 else ca.vertcat(*residuals)
        used = [s for s in ca.symvar(residual) if s.name() in known]
        if len(used) == 1:
            residual = ca.substitute(residual, used[0], known[used[0].name()])
        elif used:
            residual = ca.substitute(residual, ca.vertcat(*used), ca.vertcat(*[known[s.name()] for s in used]))
        v = block_vars[0] if len(block_vars) == 1 else ca.vertcat(*block_vars)
        jac = ca.jacobian(residual, v)
        if ca.depends_on(jac, v):
            values = _nonlinear_block([residual[i] for i in range(residual.numel())],
                                      block, unknowns, names, equations, system, guesses, loops)
            for var_index, value in zip(block.unknowns, values):
                solution[var_index] = value
                known[unknowns[var_index].name()] = value
            continue
        offset = ca.substitute(residual, v, ca.SX.zeros(v.shape))
        if len(block_vars) > MAX_SYMBOLIC_BLOCK:
            values = _large_linear_block(jac, offset, block, equations, system)
        elif len(block_vars) == 1:
            if jac.is_zero():
                raise ExportError(
                    f"{system}: {names[block.unknowns[0]]} cancels out of "
                    f"{describe(equations, block.equations)}"
                )
            values = [-offset / jac]
        else:
            x = ca.solve(jac, -offset)
            values = [x[i] for i in range(x.shape[0])]
        for var_index, value in zip(block.unknowns, values):
            solution[var_index] = value
            known[unknowns[var_index].name()] = value
    solved = [s for s in solution if s is not None]
    if len(solved) != len(solution):
        raise AssertionError("the block decomposition left an unknown unsolved")
    return solved
