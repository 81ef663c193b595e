"""Nonlinear algebraic loops: a damped Newton iteration unrolled in CasADi SX.

A block ``r(v) = 0`` that is nonlinear in its unknowns ``v`` is solved by a fixed number of
Newton steps from the unknowns' start values, written out as SX expressions, so the solution
is an ordinary expression the code generator compiles to straight-line C (no solver in the
FMU, exact derivatives by CasADi AD: at convergence the derivative of the last iterate is
the implicit-function derivative).

- **Tearing** first: unknowns that some equation of the block gives explicitly (it is linear in
  them with a constant coefficient) are computed from the others, so Newton iterates only on
  the remaining "tearing" variables (often one).
- **Steps**: Newton's, or where the Jacobian is singular the Levenberg-Marquardt step with a
  tiny regularisation (the least-squares step).
- **Damping**: the first ``DAMPED_STEPS`` steps take the largest of 1, 1/2, ..., 1/16 of the
  Newton step that lowers the squared residual, or else a Levenberg-Marquardt step (all
  candidates are evaluated; SX ``if_else`` picks one), then ``FULL_STEPS`` undamped steps
  converge quadratically.
- **Convergence**: the block reports ``converged``, an SX condition that the last Newton step
  is below ``STEP_TOL`` relative to the unknowns; the translator turns it into an error
  assertion (checked by the FMU after every step: fmi2Error with the block's equations named)
  and the initialisation into non-finite initial states.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

DAMPED_STEPS = 10
FULL_STEPS = 8
STEP_FACTORS = (1.0, 0.5, 0.25, 0.125, 0.0625)
STEP_TOL = 1e-9


@dataclass
class NonlinearSolution:
    values: list[ca.SX]  # one expression per unknown of the block
    converged: ca.SX  # 1 where the iteration converged
    torn: int  # number of Newton (tearing) variables


def solve_block(residuals: list[ca.SX], unknowns: list[ca.SX], guesses: list) -> NonlinearSolution:
    """Solve ``residuals = 0`` for ``unknowns`` (SX symbols) from ``guesses`` (numbers or SX in
    the block's knowns)."""
    order, explicit, torn = _tear(residuals, unknowns)
    tear_vars = [unknowns[j] for j in torn]
    # Inner unknowns as expressions of the tearing variables, in the order they are computed.
    inner: dict[int, ca.SX] = {}
    for e, j in order:
        expr = explicit[(e, j)]
        known = [unknowns[k] for k in inner]
        if known:
            expr = ca.substitute(expr, ca.vertcat(*known), ca.vertcat(*inner.values()))
        inner[j] = expr
    used = {e for e, _ in order}
    remaining = [r for e, r in enumerate(residuals) if e not in used]
    g = ca.vertcat(*remaining)
    if inner:
        g = ca.substitute(g, ca.vertcat(*[unknowns[k] for k in inner]), ca.vertcat(*inner.values()))
    v = ca.vertcat(*tear_vars)
    jac = ca.jacobian(g, v)
    guess = ca.vertcat(*[ca.SX(guesses[j]) for j in torn])
    value, step = _newton(g, jac, v, guess)
    scale = 1 + ca.mmax(ca.fabs(value))
    converged = ca.mmax(ca.fabs(step)) <= STEP_TOL * scale
    solution: list[ca.SX | None] = [None] * len(unknowns)
    for k, j in enumerate(torn):
        solution[j] = value[k]
    for j, expr in inner.items():
        solution[j] = ca.substitute(expr, v, value)
    solved = [s for s in solution if s is not None]
    if len(solved) != len(unknowns):
        raise AssertionError("a nonlinear loop left an unknown unsolved (torn and inner do not cover it)")
    return NonlinearSolution(solved, converged, len(torn))


def _newton(g: ca.SX, jac: ca.SX, v: ca.SX, guess: ca.SX) -> tuple[ca.SX, ca.SX]:
    """The unrolled iteration: (last iterate, last step)."""
    n = v.numel()
    x = guess
    step = ca.SX.zeros(n, 1)

    def at(expr, point):
        return ca.substitute(expr, v, point)

    for k in range(DAMPED_STEPS + FULL_STEPS):
        r = at(g, x)
        j = at(jac, x)
        step = _step(r, j, n)
        if k < DAMPED_STEPS:
            # The first of the damped Newton steps that lowers the residual; where none does
            # (a nearly singular Jacobian gives a huge step), a Levenberg-Marquardt step.
            norm = ca.sumsqr(r)
            chosen = _levenberg_marquardt(r, j, n, 1e-3)
            for c in reversed(STEP_FACTORS):
                chosen = ca.if_else(ca.sumsqr(at(g, x + c * step)) < norm, c * step, chosen)
            step = chosen
        x = x + step
    return x, step


def _step(r: ca.SX, j: ca.SX, n: int) -> ca.SX:
    """The Newton step; where the Jacobian is singular (the step is not finite) the
    Levenberg-Marquardt step with a tiny regularisation, which tends to the least-squares
    (pseudo-inverse) step."""
    newton = -r / j if n == 1 else ca.solve(j, -r)
    finite = ca.sum1(ca.fabs(newton)) < 1e300
    return ca.if_else(finite, newton, _levenberg_marquardt(r, j, n, 1e-12))


def _levenberg_marquardt(r: ca.SX, j: ca.SX, n: int, weight: float) -> ca.SX:
    """-(J'J + mu I)^-1 J' r with mu = weight * trace(J'J)."""
    if n == 1:
        return -j * r / (j * j * (1 + weight) + 1e-300)
    jtj = ca.mtimes(j.T, j)
    mu = weight * ca.trace(jtj) + 1e-300
    return ca.solve(jtj + mu * ca.SX.eye(n), -ca.mtimes(j.T, r))


def _tear(residuals: list[ca.SX], unknowns: list[ca.SX]):
    """Greedy tearing: returns ([(equation, unknown) solved explicitly, in order],
    {(equation, unknown): explicit expression}, [torn unknown indices]).

    An equation gives an unknown explicitly when it is linear in it with a constant nonzero
    coefficient (no division by a value that could vanish). While some equation has exactly
    one such unknown left, it is solved; otherwise the unknown occurring in most remaining
    equations is torn (left to Newton)."""
    n = len(unknowns)
    occurs = [[j for j in range(n) if ca.depends_on(r, unknowns[j])] for r in residuals]
    explicit: dict[tuple[int, int], ca.SX] = {}
    for e, r in enumerate(residuals):
        for j in occurs[e]:
            coeff = ca.jacobian(r, unknowns[j])
            if coeff.is_constant() and float(ca.DM(coeff)) != 0.0:
                rest = ca.substitute(r, unknowns[j], ca.SX(0))
                explicit[(e, j)] = -rest / float(ca.DM(coeff))
    known: set[int] = set()
    torn: list[int] = []
    order: list[tuple[int, int]] = []
    free_eqs = set(range(len(residuals)))
    while len(known) < n:
        progress = False
        for e in sorted(free_eqs):
            left = [j for j in occurs[e] if j not in known]
            if len(left) == 1 and (e, left[0]) in explicit:
                order.append((e, left[0]))
                known.add(left[0])
                free_eqs.discard(e)
                progress = True
                break
        if progress:
            continue
        counts = {j: sum(1 for e in free_eqs if j in occurs[e]) for j in range(n) if j not in known}
        pick = max(counts, key=lambda j: (counts[j], -j))
        torn.append(pick)
        known.add(pick)
    if len(free_eqs) != len(torn):  # tearing ran out of equations: iterate on everything
        return [], {}, list(range(n))
    return order, explicit, torn
