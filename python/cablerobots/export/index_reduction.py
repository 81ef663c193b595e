"""Index reduction: Pantelides' algorithm and the dummy derivative method.

A model like a damper between a mass and the housing, ``s_rel = flange_b.s - flange_a.s`` with
``v_rel = der(s_rel)`` while the mass's ``s`` is a state too, is a DAE of index 2: the
relative position is fixed by an algebraic equation *and* differentiated, so the equations
cannot be solved for the derivatives as they stand.

- **Pantelides** (1988) finds the equations to differentiate: every equation is matched to
  the highest derivative of one variable; where no augmenting path exists, the equations
  and variables of the failed search are differentiated (symbolically, CasADi: d/dt r =
  dr/dt + sum dr/dv * der(v)) and the matching is tried again.
- **Dummy derivatives** (Mattsson & Soederlind 1993) then pick which derivatives become
  ordinary algebraic unknowns: level by level, from the highest derivatives of the
  differentiated equations, a set of columns of their Jacobian that is nonsingular
  (checked numerically at the start values), preferring to keep as states the variables
  the model marks (stateSelect, fixed start values) and the model's own states.

The result is an index-1 system with fewer (or other) states: the original equations are
kept as constraints, so the solution stays on them exactly (no drift).
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..errors import UnsupportedConstructError
from .blt import Equation

MAX_DIFFERENTIATIONS = 3


@dataclass
class Chain:
    """A variable and its derivatives: ``syms[k]`` is the k-th derivative."""

    name: str
    syms: list[ca.SX]
    priority: float  # higher: rather kept as a state
    created: int = 0  # how many of the highest derivatives index reduction created


@dataclass
class Reduction:
    """The index-1 system: states with their derivatives, the other unknowns, the equations."""

    equations: list[Equation]
    states: list[tuple[int, int]]  # (chain, order) of every state; its derivative is order + 1
    unknowns: list[tuple[int, int]]  # every other chain symbol
    dummies: set[tuple[int, int]] = field(default_factory=set)
    differentiated: list[str] = field(default_factory=list)  # origins of the differentiated equations


def reduce_index(equations: list[Equation], chains: list[Chain], t: ca.SX, inputs: list[ca.SX],
                 sample: dict[str, float]) -> Reduction:
    """Pantelides + dummy derivatives on ``equations`` in the chains' symbols."""
    system = _Pantelides(equations, chains, t, inputs)
    system.run()
    dummies = system.dummy_derivatives(sample)
    states, unknowns = [], []
    for c, chain in enumerate(chains):
        for k in range(len(chain.syms)):
            is_state = k + 1 < len(chain.syms) and (c, k + 1) not in dummies
            (states if is_state else unknowns).append((c, k))
    differentiated = [system.eqs[e].origin for e in range(len(system.eqs)) if system.child[e] is not None]
    return Reduction(system.eqs, states, unknowns, dummies, differentiated)


class _Pantelides:
    def __init__(self, equations: list[Equation], chains: list[Chain], t: ca.SX, inputs: list[ca.SX]):
        self.eqs = list(equations)
        self.chains = chains
        self.t = t
        self.inputs = {u.name() for u in inputs}
        self.parent: list[int | None] = [None] * len(self.eqs)
        self.child: list[int | None] = [None] * len(self.eqs)
        self.level = [0] * len(self.eqs)
        self._index()

    def _index(self) -> None:
        self.where = {s.name(): (c, k) for c, chain in enumerate(self.chains) for k, s in enumerate(chain.syms)}

    def highest(self, e: int) -> list[int]:
        """The chains whose highest derivative equation ``e`` contains."""
        out = set()
        for s in ca.symvar(self.eqs[e].residual):
            found = self.where.get(s.name())
            if found and found[1] == len(self.chains[found[0]].syms) - 1:
                out.add(found[0])
        return sorted(out)

    def _has_unknowns(self, e: int) -> bool:
        return any(s.name() in self.where for s in ca.symvar(self.eqs[e].residual))

    def run(self) -> None:
        self.assign: dict[int, int] = {}  # chain -> equation solving its highest derivative
        for e0 in range(len(self.eqs)):
            e = e0
            while True:
                self.seen_e: set[int] = set()
                self.seen_v: set[int] = set()
                if self._augment(e):
                    break
                # An equation of lower derivatives only is differentiated too; one without any
                # unknown (or differentiated too often) cannot be matched at all.
                if not self._has_unknowns(e) or self.level[e] >= MAX_DIFFERENTIATIONS:
                    raise Singular(e)
                for c in sorted(self.seen_v):
                    self._extend(c)
                for ve in sorted(self.seen_e):
                    self._differentiate(ve)
                for c in self.seen_v:
                    self.assign[c] = self.child[self.assign[c]]
                e = self.child[e]

    def _augment(self, e: int) -> bool:
        self.seen_e.add(e)
        cols = self.highest(e)
        for c in cols:
            if c not in self.assign:
                self.assign[c] = e
                return True
        for c in cols:
            if c not in self.seen_v:
                self.seen_v.add(c)
                if self._augment(self.assign[c]):
                    self.assign[c] = e
                    return True
        return False

    def _extend(self, c: int) -> None:
        chain = self.chains[c]
        name = chain.name
        for _ in range(len(chain.syms)):
            name = f"der({name})"
        chain.syms.append(ca.SX.sym(name))
        chain.created += 1
        self.where[chain.syms[-1].name()] = (c, len(chain.syms) - 1)

    def _differentiate(self, e: int) -> None:
        eq = self.eqs[e]
        r = eq.residual
        syms, ders = [], []
        for s in ca.symvar(r):
            if s.name() in self.inputs:
                raise UnsupportedConstructError(
                    f"unsupported Modelica construct: index reduction needs the derivative of input {s.name()} "
                    f"(to differentiate {eq.origin}, {eq.where}); the builtin backend has no input derivatives")
            found = self.where.get(s.name())
            if found:
                c, k = found
                if k + 1 >= len(self.chains[c].syms):
                    self._extend(c)
                syms.append(s)
                ders.append(self.chains[c].syms[k + 1])
        d = ca.jacobian(r, self.t) if ca.depends_on(r, self.t) else ca.SX(0)
        if syms:
            d = d + ca.jtimes(r, ca.vertcat(*syms), ca.vertcat(*ders))
        self.eqs.append(Equation(ca.simplify(d), f"der of {eq.origin}", eq.where))
        self.parent.append(e)
        self.child.append(None)
        self.level.append(self.level[e] + 1)
        self.child[e] = len(self.eqs) - 1

    def dummy_derivatives(self, sample: dict[str, float]) -> set[tuple[int, int]]:
        """Mattsson-Soederlind selection, level by level from the highest derivatives."""
        dummies: set[tuple[int, int]] = set()
        g = [e for e in range(len(self.eqs)) if self.child[e] is None and self.parent[e] is not None]
        candidates = [(c, len(chain.syms) - 1) for c, chain in enumerate(self.chains) if len(chain.syms) > 1]
        while g:
            chosen = self._select(g, candidates, sample)
            dummies.update(chosen)
            g = [self.parent[e] for e in g if self.parent[self.parent[e]] is not None]
            candidates = [(c, k - 1) for c, k in chosen if k - 1 >= 1]
        return dummies

    def _keep_as_state(self, c: int, k: int) -> float:
        """How much the variable whose derivative ``(c, k)`` is should stay a state: derivatives
        index reduction created rank below those the model wrote."""
        chain = self.chains[c]
        created = k >= len(chain.syms) - chain.created
        return chain.priority - (10.0 if created else 0.0)

    def _select(self, g: list[int], candidates: list[tuple[int, int]], sample: dict[str, float]):
        """|g| candidate derivatives whose Jacobian columns are independent, least wanted as
        states first."""
        residual = ca.vertcat(*[self.eqs[e].residual for e in g])
        order = sorted(candidates, key=lambda ck: (self._keep_as_state(*ck), -ck[1], ck))
        columns = [self.chains[c].syms[k] for c, k in order]
        jac = ca.jacobian(residual, ca.vertcat(*columns))
        values = _evaluate(jac, sample)
        chosen: list[tuple[int, int]] = []
        picked: list[int] = []
        rank = 0
        for j, ck in enumerate(order):
            trial = values[:, picked + [j]]
            if np.linalg.matrix_rank(trial, tol=1e-10 * max(1.0, np.abs(values).max())) > rank:
                picked.append(j)
                chosen.append(ck)
                rank += 1
                if rank == len(g):
                    return chosen
        names = ", ".join(self.eqs[e].origin + f" ({self.eqs[e].where})" for e in g[:4])
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: index reduction found no state selection for the "
            f"differentiated constraints {names} (their Jacobian is singular at the start values)")


class Singular(Exception):
    """Pantelides could not match an equation: the system is structurally singular."""

    def __init__(self, equation: int):
        super().__init__(equation)
        self.equation = equation


def _evaluate(expr: ca.SX, sample: dict[str, float]) -> np.ndarray:
    """``expr`` at the sample point; symbols without a sample value take fixed values in
    [0.5, 1.5] so that structural nonzeros do not cancel by accident."""
    syms = ca.symvar(expr)
    values = [sample.get(s.name(), 0.5 + zlib.crc32(s.name().encode()) % 1000 / 1000.0) for s in syms]
    f = ca.Function("sample", [ca.vertcat(*syms)] if syms else [], [expr])
    out = f.call([ca.DM(values)] if syms else [])[0]
    return np.array(out, dtype=float)


# -- the translator's side: which variables are chains, and the FMU roles afterwards -------------
_STATE_SELECT = {"never": 0.0, "avoid": 1.0, "default": 2.0, "prefer": 4.0, "always": 5.0}


def needed(equations: list[Equation], unknowns: list[ca.SX], differentiated_algebraics: dict) -> bool:
    """Index reduction is needed where algebraic variables are differentiated or the equations
    cannot be matched to the derivatives and algebraic variables (a constraint on states)."""
    from .blt import incidence, match

    if differentiated_algebraics:
        return True
    if len(equations) != len(unknowns):
        return False  # an unbalanced model: reported as such by the solver
    return bool(np.any(match(incidence(equations, unknowns), len(unknowns)) < 0))


def state_priority(entry: dict | None, base: float) -> float:
    """stateSelect of a variable's declaration (rumoca's ``state_select``) on top of ``base``."""
    select = str((entry or {}).get("state_select") or "Default").lower()
    return _STATE_SELECT.get(select, 2.0) + base - 2.0
