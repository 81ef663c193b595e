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

- **Alternatives.** Where the Jacobian that decided the selection depends on the motion (a
  pendulum in Cartesian coordinates: y is a good state while the rod is near horizontal, x near
  the bottom), no selection made once stays valid. :attr:`Reduction.switching` then lists every
  selection the structure allows (each level's dummies structurally nonsingular, no derivative
  as a state, stateSelect always/never and the model's ``der(x) = v`` pairs respected) with its
  pivot, the product over the levels of |det| of the Jacobian w.r.t. its dummies;
  :mod:`.state_sets` switches between them while the FMU runs.
"""

from __future__ import annotations

import itertools
import zlib
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..errors import UnsupportedConstructError
from .blt import Equation, match, sort_blocks

MAX_DIFFERENTIATIONS = 3
# Dynamic state selection: dummy choices examined, and selections an FMU switches between.
MAX_COMBINATIONS = 20000
MAX_SELECTIONS = 8
MAX_PIVOT_BLOCK = 8  # coupled equations whose Jacobian determinant is expanded symbolically


@dataclass
class Chain:
    """A variable and its derivatives: ``syms[k]`` is the k-th derivative."""

    name: str
    syms: list[ca.SX]
    priority: float  # higher: rather kept as a state
    created: int = 0  # how many of the highest derivatives index reduction created
    state_select: str = "default"  # the declaration's stateSelect (always, never: binding)


@dataclass
class Selection:
    """One choice of dummy derivatives: per level the differentiated equations and the
    derivatives made algebraic for them; the states and the other unknowns it leaves."""

    levels: list[tuple[list[int], list[tuple[int, int]]]]
    states: list[tuple[int, int]]
    unknowns: list[tuple[int, int]]

    @property
    def dummies(self) -> set[tuple[int, int]]:
        return {ck for _, chosen in self.levels for ck in chosen}


@dataclass
class Reduction:
    """The index-1 system: states with their derivatives, the other unknowns, the equations."""

    equations: list[Equation]
    states: list[tuple[int, int]]  # (chain, order) of every state; its derivative is order + 1
    unknowns: list[tuple[int, int]]  # every other chain symbol
    dummies: set[tuple[int, int]] = field(default_factory=set)
    differentiated: list[str] = field(default_factory=list)  # origins of the differentiated equations
    constraints: list[int] = field(default_factory=list)  # the model's differentiated equations but der(x) = v
    # Dynamic state selection (empty where the selection above stays valid): the selections to
    # switch between, the first the one above where it is among them, and their pivots.
    switching: list[Selection] = field(default_factory=list)
    pivots: list[ca.SX] = field(default_factory=list)


def reduce_index(equations: list[Equation], chains: list[Chain], t: ca.SX, inputs: list[ca.SX],
                 sample: dict[str, float]) -> Reduction:
    """Pantelides + dummy derivatives on ``equations`` in the chains' symbols."""
    system = _Pantelides(equations, chains, t, inputs)
    system.run()
    levels = system.dummy_derivatives(sample)
    chosen = Selection(levels, *_partition(chains, {ck for _, d in levels for ck in d}))
    differentiated = [system.eqs[e].origin for e in range(len(system.eqs)) if system.child[e] is not None]
    constraints = system.constraints()
    reduction = Reduction(system.eqs, chosen.states, chosen.unknowns, chosen.dummies, differentiated, constraints)
    try:
        pivot = system.pivot(levels)
    except _LargePivot:
        return reduction  # too large a block to tell whether it stays nonsingular: kept as chosen
    if _varies(pivot, chains, t):
        try:
            reduction.switching = _alternatives(system, chosen)
            reduction.pivots = [system.pivot(s.levels) for s in reduction.switching]
        except _LargePivot as err:
            raise UnsupportedConstructError(str(err)) from None
    return reduction


def _partition(chains: list[Chain], dummies: set[tuple[int, int]]):
    """States (a symbol whose derivative is no dummy) and the other unknowns of a selection."""
    states: list[tuple[int, int]] = []
    unknowns: list[tuple[int, int]] = []
    for c, chain in enumerate(chains):
        for k in range(len(chain.syms)):
            is_state = k + 1 < len(chain.syms) and (c, k + 1) not in dummies
            (states if is_state else unknowns).append((c, k))
    return states, unknowns


def _varies(expr: ca.SX, chains: list[Chain], t: ca.SX) -> bool:
    """Whether ``expr`` depends on time or on any unknown (not on parameters alone)."""
    varying = [t] + [s for chain in chains for s in chain.syms]
    return bool(ca.depends_on(expr, ca.vertcat(*varying)))


def _alternatives(system: _Pantelides, chosen: Selection) -> list[Selection]:
    """Every selection the structure allows, narrowed to those that respect stateSelect
    always/never and the model's ``der(x) = v`` pairs (x a state exactly where v is) where any
    does; ``chosen`` first. A single one means nothing to switch to: []."""
    chains = system.chains
    valid = []
    for levels in system.selections():
        states, unknowns = _partition(chains, {ck for _, d in levels for ck in d})
        if all(k == 0 for _, k in states):  # the builtin backend keeps only variables as states
            valid.append(Selection(levels, states, unknowns))
    aliases = system.aliases()
    for keep in (lambda s: _respects_state_select(chains, s), lambda s: _consistent(aliases, s)):
        narrowed = [s for s in valid if keep(s)]
        valid = narrowed or valid
    valid.sort(key=lambda s: s.states != chosen.states)
    valid = _distinct_pivots(system, valid)
    if len(valid) < 2:
        return []
    if len(valid) > MAX_SELECTIONS:
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: dynamic state selection among {len(valid)} state selections "
            f"(at most {MAX_SELECTIONS}) for the constraints {system.describe_constraints()}")
    return valid


def _distinct_pivots(system: _Pantelides, selections: list[Selection]) -> list[Selection]:
    """The first of selections whose pivots are the same function (x1 or x2 as the dummy of
    ``(x1 - x2)^2 = L^2``): where one is singular so is the other, so one of them is enough.
    Compared at a few points where every symbol takes a pseudo-random value."""
    kept: list[tuple[Selection, np.ndarray]] = []
    for selection in selections:
        values = np.array([_evaluate(system.pivot(selection.levels), {}, seed).item() for seed in range(3)])
        if not any(np.allclose(values, other, rtol=1e-12, atol=0) for _, other in kept):
            kept.append((selection, values))
    return [selection for selection, _ in kept]


def _respects_state_select(chains: list[Chain], selection: Selection) -> bool:
    dummies = selection.dummies
    for c, chain in enumerate(chains):
        if len(chain.syms) < 2:
            continue
        if chain.state_select == "always" and (c, 1) in dummies:
            return False
        if chain.state_select == "never" and (c, 1) not in dummies:
            return False
    return True


def _consistent(aliases: list[tuple[tuple[int, int], tuple[int, int]]], selection: Selection) -> bool:
    """For every ``der(x) = v``: x is a state exactly where v is (both sides integrated or neither)."""
    states = set(selection.states)

    def integrated(ck: tuple[int, int]) -> bool:
        c, k = ck
        return ck in states or (k >= 1 and (c, k - 1) in states)

    return all(integrated(a) == integrated(b) for a, b in aliases)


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
                    self.assign[c] = self._child_of(self.assign[c])
                e = self._child_of(e)

    def _child_of(self, e: int) -> int:
        """The derivative of equation ``e``, which the caller has differentiated."""
        child = self.child[e]
        if child is None:
            raise AssertionError(f"equation {e} has not been differentiated")
        return child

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

    def _top_level(self) -> tuple[list[int], list[tuple[int, int]]]:
        """The most differentiated equations, and the highest derivatives (the first candidates)."""
        g = [e for e in range(len(self.eqs)) if self.child[e] is None and self.parent[e] is not None]
        candidates = [(c, len(chain.syms) - 1) for c, chain in enumerate(self.chains) if len(chain.syms) > 1]
        return g, candidates

    def _next_level(self, g: list[int], chosen: list[tuple[int, int]]) -> tuple[list[int], list[tuple[int, int]]]:
        """The equations one differentiation lower (not the model's own), and the candidates
        there: the chosen dummies integrated once."""
        return ([p for e in g if (p := self.parent[e]) is not None and self.parent[p] is not None],
                [(c, k - 1) for c, k in chosen if k - 1 >= 1])

    def dummy_derivatives(self, sample: dict[str, float]) -> list[tuple[list[int], list[tuple[int, int]]]]:
        """Mattsson-Soederlind selection, level by level from the highest derivatives: per level
        the equations and their dummy derivatives."""
        levels = []
        g, candidates = self._top_level()
        while g:
            chosen = self._select(g, candidates, sample)
            levels.append((g, chosen))
            g, candidates = self._next_level(g, chosen)
        return levels

    def selections(self) -> list[list[tuple[list[int], list[tuple[int, int]]]]]:
        """Every choice of dummies whose Jacobian is structurally nonsingular at every level."""
        out: list = []
        examined = 0

        def walk(g: list[int], candidates: list[tuple[int, int]], levels: list) -> None:
            nonlocal examined
            if not g:
                out.append(levels)
                return
            rows = [[j for j, (c, k) in enumerate(candidates) if ca.depends_on(self.eqs[e].residual,
                                                                                 self.chains[c].syms[k])]
                    for e in g]
            for combo in itertools.combinations(range(len(candidates)), len(g)):
                examined += 1
                if examined > MAX_COMBINATIONS:
                    raise UnsupportedConstructError(
                        "unsupported Modelica construct: dynamic state selection with more than "
                        f"{MAX_COMBINATIONS} choices of dummy derivatives for the constraints "
                        f"{self.describe_constraints()}")
                column = {j: i for i, j in enumerate(combo)}
                sub = [[column[j] for j in row if j in column] for row in rows]
                if np.any(match(sub, len(g)) < 0):
                    continue
                chosen = [candidates[j] for j in combo]
                walk(*self._next_level(g, chosen), levels + [(g, chosen)])

        walk(*self._top_level(), [])
        return out

    def pivot(self, levels: list[tuple[list[int], list[tuple[int, int]]]]) -> ca.SX:
        """How far a selection is from singular: the product over its levels of |det| of the
        Jacobian of the level's equations w.r.t. its dummy derivatives."""
        out = ca.SX(1)
        for g, chosen in levels:
            residual = ca.vertcat(*[self.eqs[e].residual for e in g])
            columns = ca.vertcat(*[self.chains[c].syms[k] for c, k in chosen])
            out = out * self._abs_det(ca.jacobian(residual, columns), g)
        return out

    def _abs_det(self, jac: ca.SX, g: list[int]) -> ca.SX:
        """|det| of a level's square Jacobian as the product over its diagonal blocks (BLT: the
        rows of ``der(x) = v`` are blocks of one constant entry), each expanded symbolically,
        which grows exponentially with the block: a block of more than MAX_PIVOT_BLOCK rows
        that changes along the motion is refused; one constant in time counts as 1."""
        n = jac.size1()
        sparsity = jac.sparsity()
        rows: list[list[int]] = [[] for _ in range(n)]
        for col in range(n):
            for k in range(sparsity.colind()[col], sparsity.colind()[col + 1]):
                rows[sparsity.row()[k]].append(col)
        varying = ca.vertcat(self.t, *[v for chain in self.chains for v in chain.syms])
        out = ca.SX(1)
        for block in sort_blocks(rows, match(rows, n)):
            sub = jac[block.equations, block.unknowns]
            if len(block.equations) <= MAX_PIVOT_BLOCK:
                out = out * ca.fabs(ca.det(sub))
            elif ca.depends_on(sub, varying):
                names = "; ".join(f"{self.eqs[g[i]].origin} ({self.eqs[g[i]].where})" for i in block.equations[:4])
                raise _LargePivot(
                    f"unsupported Modelica construct: dynamic state selection for {len(block.equations)} coupled "
                    f"constraints (at most {MAX_PIVOT_BLOCK}): {names}")
        return out

    def aliases(self) -> list[tuple[tuple[int, int], tuple[int, int]]]:
        """The model's equations ``a = b`` between two unknowns (``der(x) = v``), as chain symbols."""
        out = []
        for e in range(len(self.eqs)):
            pair = self._alias(e)
            if pair is not None:
                out.append((self.where[pair[0].name()], self.where[pair[1].name()]))
        return out

    def _alias(self, e: int) -> tuple[ca.SX, ca.SX] | None:
        """The two unknowns of a model equation ``a = b`` (``der(x) = v``), else None."""
        if self.parent[e] is not None:
            return None
        syms = ca.symvar(self.eqs[e].residual)
        if len(syms) != 2 or any(s.name() not in self.where for s in syms):
            return None
        pair = ca.vertcat(*syms)
        jac = ca.jacobian(self.eqs[e].residual, pair)
        offset = ca.substitute(self.eqs[e].residual, pair, ca.SX.zeros(2))
        if not (jac.is_constant() and offset.is_constant()):
            return None
        a, b = (float(v) for v in np.array(ca.DM(jac)).ravel())
        return (syms[0], syms[1]) if a != 0 and a == -b and float(ca.DM(offset)) == 0 else None

    def constraints(self) -> list[int]:
        """The model's equations that were differentiated, but ``der(x) = v``."""
        return [e for e in range(len(self.eqs))
                if self.child[e] is not None and self.parent[e] is None and self._alias(e) is None]

    def describe_constraints(self) -> str:
        return "; ".join(f"{self.eqs[e].origin} ({self.eqs[e].where})" for e in self.constraints()[:4])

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


class _LargePivot(Exception):
    """A selection's pivot would need the determinant of too large a block (the message says which)."""


class Singular(Exception):
    """Pantelides could not match an equation: the system is structurally singular."""

    def __init__(self, equation: int):
        super().__init__(equation)
        self.equation = equation


def _evaluate(expr: ca.SX, sample: dict[str, float], seed: int = 0) -> np.ndarray:
    """``expr`` at the sample point; symbols without a sample value take fixed values in
    [0.5, 1.5] (another set for every ``seed``) so that structural nonzeros do not cancel by
    accident."""
    syms = ca.symvar(expr)
    salt = f"{seed}:" if seed else ""
    values = [sample.get(s.name(), 0.5 + zlib.crc32((salt + s.name()).encode()) % 1000 / 1000.0) for s in syms]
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
    return _STATE_SELECT.get(state_select_of(entry), 2.0) + base - 2.0


def state_select_of(entry: dict | None) -> str:
    """The stateSelect of a declaration, lower case (``default`` where none is given)."""
    return str((entry or {}).get("state_select") or "Default").lower()
