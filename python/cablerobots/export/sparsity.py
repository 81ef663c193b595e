"""Ordering and symbolic LU factorisation of the Rosenbrock iteration matrix W = I/(h*gamma) - J.

Given the sparsity pattern of the Jacobian J = d(xdot)/dx (compressed sparse columns), this
module chooses a fill-reducing symmetric permutation P and computes the pattern of the LU
factors of P W P^T without pivoting (static, diagonal pivots), so that ``c/sparse_lu.c`` can
factor W numerically with no allocation and no search. Everything returned is plain integer
lists, written to ``model_data.h`` by :mod:`.codegen`.

The ordering is a minimum-degree ordering on the symmetrised pattern, with one twist for
mechanical systems: a state whose derivative depends on exactly one other state (``der(q) =
v``: a position) is glued to that state (its velocity) and both are eliminated together,
position first. The position's row of W is then ``[1/(h*gamma) on the diagonal, -1 at v]``
and no earlier elimination touches it, so its pivot is exactly 1/(h*gamma); the velocity's
pivot becomes ``1/(h*gamma) - d_vv - k_vq*h*gamma`` (plus the updates of its neighbours),
which a restoring stiffness k_vq < 0 makes larger, not smaller.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

MIN_STATES = 40  # below this the dense LU is as fast and the tables are not worth it
MAX_FLOP_RATIO = 0.25  # use the sparse LU only if it needs less than this share of the dense flops


@dataclass(frozen=True)
class SparseLU:
    """A static-pivot LU of P W P^T, F = L + U (unit L below the diagonal, U on and above).

    ``perm[k]`` is the original index of the k-th pivot; F is stored by compressed columns
    (``colptr``, ``rowind``, rows sorted in each column, permuted indices); ``diag[k]`` is the
    position of F[k, k]; ``jac_map[e]`` is the position in F of the e-th Jacobian non-zero in
    the order of the input pattern (column by column)."""

    n: int
    perm: list[int]
    colptr: list[int]
    rowind: list[int]
    diag: list[int]
    jac_map: list[int]
    flops: int  # multiply-adds count 2, divisions 1, of one numeric factorisation

    @property
    def nnz(self) -> int:
        return self.colptr[-1]

    @property
    def w_nnz(self) -> int:
        """Non-zeros of W itself (Jacobian pattern plus the diagonal)."""
        return len(set(self.jac_map) | set(self.diag))

    @property
    def dense_flops(self) -> int:
        return dense_flops(self.n)

    @property
    def solve_flops(self) -> int:
        """One forward and back substitution."""
        return 2 * (self.nnz - self.n) + self.n


def dense_flops(n: int) -> int:
    """Flops of the dense LU (same counting as :attr:`SparseLU.flops`): ~2n^3/3."""
    return sum(m + 2 * m * m for m in range(n))


def symmetric_adjacency(n: int, colind: Sequence[int], row: Sequence[int]) -> list[set[int]]:
    """Neighbours of every node in the pattern of J + J^T (no self loops)."""
    adj: list[set[int]] = [set() for _ in range(n)]
    for j in range(n):
        for i in row[colind[j]:colind[j + 1]]:
            if i != j:
                adj[i].add(j)
                adj[j].add(i)
    return adj


def kinematic_groups(n: int, colind: Sequence[int], row: Sequence[int]) -> list[list[int]]:
    """The elimination units: [q, v] where row q of J has the single non-zero J[q, v] (q != v),
    and [i] for every other state; in order of the first index."""
    rows_of: list[list[int]] = [[] for _ in range(n)]
    for j in range(n):
        for i in row[colind[j]:colind[j + 1]]:
            rows_of[i].append(j)
    kinematic = {i: cols[0] for i, cols in enumerate(rows_of) if len(cols) == 1 and cols[0] != i}
    partner: dict[int, int] = {}
    for q, v in kinematic.items():
        if v not in kinematic and v not in partner and q not in partner:
            partner[q] = v
            partner[v] = q
    groups, seen = [], set()
    for i in range(n):
        if i in seen:
            continue
        if i in partner:
            q = i if i in kinematic and kinematic[i] == partner[i] else partner[i]
            group = [q, partner[q]]
        else:
            group = [i]
        seen.update(group)
        groups.append(group)
    return groups


def minimum_degree(n: int, colind: Sequence[int], row: Sequence[int],
                   groups: list[list[int]] | None = None) -> list[int]:
    """A minimum-degree elimination order of the symmetrised pattern, over groups of states
    eliminated together (weight = size); ties go to the lowest index. Returns the permutation
    (original index of each pivot)."""
    if groups is None:
        groups = [[i] for i in range(n)]
    group_of = [0] * n
    for g, members in enumerate(groups):
        for i in members:
            group_of[i] = g
    weight = [len(members) for members in groups]
    adj: list[set[int]] = [set() for _ in groups]
    for i, neighbours in enumerate(symmetric_adjacency(n, colind, row)):
        gi = group_of[i]
        for j in neighbours:
            gj = group_of[j]
            if gi != gj:
                adj[gi].add(gj)
    degree = [sum(weight[h] for h in adj[g]) for g in range(len(groups))]
    alive = set(range(len(groups)))
    order: list[int] = []
    while alive:
        g = min(alive, key=lambda h: (degree[h], h))
        alive.remove(g)
        order.extend(groups[g])
        neighbours = adj[g]
        for h in neighbours:
            adj[h].discard(g)
        # the neighbours become a clique (the fill of eliminating g)
        for h in neighbours:
            new = neighbours - adj[h] - {h}
            if new:
                adj[h] |= new
            degree[h] = sum(weight[k] for k in adj[h])
        adj[g] = set()
    return order


def symbolic_lu(n: int, colind: Sequence[int], row: Sequence[int], perm: Sequence[int],
                flop_limit: int | None = None) -> SparseLU | None:
    """Pattern of the LU factors of P W P^T with diagonal pivots (W = pattern of J plus the
    diagonal). Returns None when the flop count exceeds ``flop_limit``."""
    iperm = [0] * n
    for k, i in enumerate(perm):
        iperm[i] = k
    # rows[i] / cols[j]: bit masks of the non-zeros of row i / column j of the permuted matrix
    rows = [1 << i for i in range(n)]
    cols = [1 << j for j in range(n)]
    for j in range(n):
        pj = iperm[j]
        for i in row[colind[j]:colind[j + 1]]:
            pi = iperm[i]
            rows[pi] |= 1 << pj
            cols[pj] |= 1 << pi
    flops = 0
    for k in range(n):
        lower = cols[k] >> (k + 1) << (k + 1)
        upper = rows[k] >> (k + 1) << (k + 1)
        nl, nu = lower.bit_count(), upper.bit_count()
        flops += nl + 2 * nl * nu
        if flop_limit is not None and flops > flop_limit:
            return None
        if nl and nu:
            for i in _bits(lower):
                rows[i] |= upper
            for j in _bits(upper):
                cols[j] |= lower
    colptr: list[int] = [0]
    rowind: list[int] = []
    diag: list[int] = []
    for j in range(n):
        members = list(_bits(cols[j]))
        diag.append(len(rowind) + members.index(j))
        rowind.extend(members)
        colptr.append(len(rowind))
    position = {}
    for j in range(n):
        for p in range(colptr[j], colptr[j + 1]):
            position[(rowind[p], j)] = p
    jac_map = [position[(iperm[i], iperm[j])] for j in range(n) for i in row[colind[j]:colind[j + 1]]]
    return SparseLU(n, list(perm), colptr, rowind, diag, jac_map, flops)


def _bits(mask: int):
    """Indices of the set bits of ``mask``, increasing."""
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


def order(n: int, colind: Sequence[int], row: Sequence[int]) -> list[int]:
    """The fill-reducing ordering used for the iteration matrix (see the module docstring)."""
    return minimum_degree(n, colind, row, kinematic_groups(n, colind, row))


def plan(n: int, colind: Sequence[int], row: Sequence[int], mode: str = "auto") -> SparseLU | None:
    """The sparse LU to generate, or None for the dense LU.

    ``mode`` "auto": sparse when n >= MIN_STATES and the sparse factorisation needs less than
    MAX_FLOP_RATIO of the dense flops; "sparse": always (n >= 1); "dense": never."""
    if mode not in ("auto", "sparse", "dense"):
        raise ValueError(f"unknown linear solver mode {mode!r} (auto, sparse or dense)")
    if mode == "dense" or n == 0 or (mode == "auto" and n < MIN_STATES):
        return None
    limit = int(MAX_FLOP_RATIO * dense_flops(n)) if mode == "auto" else None
    return symbolic_lu(n, colind, row, order(n, colind, row), limit)
