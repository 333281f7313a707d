r"""The cut-balance bound on equilibria: its model, certificate and exact checker.

At an equilibrium of eq. (8) the forces across every plane cut cancel. Projected on the
farthest robot's direction, and with every pair term bounded below by a function of the
projected distance alone, this leaves conditions on how many robots lie at each depth below
the farthest one; grouping the depths into windows of width :math:`w` turns them into
quadratic inequalities in the window counts. :class:`CellCertificate` is a proof that these
inequalities have no solution when the farthest radius lies in a *cell*
:math:`[R_a, R_b]`; :func:`check_cut_balance` re-derives every coefficient from the design's
exact pieces and checks every certificate in rational arithmetic. The theorem and its proof
are in ``docs/eventual.rst`` ("A bound over equilibria"); the search that finds the numbers is
:mod:`fuzzynsb.bounds.cutbalance_search`.

The model of one cell, with :math:`N` robots, window width :math:`w` and
:math:`K = \lceil 2R_b/w\rceil` windows: the variables are :math:`v = (1, \nu_1, \dots,
\nu_K)`, :math:`\nu_c = n_c/N` the fraction of robots (other than the farthest one) whose depth
:math:`R - u\cdot e_j` lies in window :math:`c` (depths :math:`[(c-1)w, cw)`, the last one
closed at :math:`2R_b`); window 0 is the farthest robot itself, at depth 0. Then

* cut :math:`a = 0, \dots, K-1`: :math:`v^\top M_a v \le 0` (:func:`cut_matrices`);
* count: :math:`h\cdot v = 0` with :math:`h = (-(N-1)/N, 1, \dots, 1)`;
* centroid: :math:`l\cdot v \ge 0` with :math:`l = (-R_a, \bar\delta_1, \dots, \bar\delta_K)`,
  :math:`\bar\delta_c = \min(cw, 2R_b)` the deepest depth of window :math:`c`;
* :math:`v \ge 0`.

A certificate gives rationals :math:`\lambda_a \ge 0`, :math:`\tau_b \ge 0`, :math:`\kappa_b`,
:math:`t > 0` and a rational matrix :math:`G` such that

.. math::

   W = \sum_a \lambda_a M_a - \operatorname{sym}(\tau l^\top) - \operatorname{sym}(\kappa
   h^\top) - t\,E_{00} - G G^\top

has :math:`W_{ii} \ge \sum_{j\ne i} \max(0, -W_{ij})` for every :math:`i` (then
:math:`v^\top W v \ge 0` for every :math:`v \ge 0`). For a feasible :math:`v` this gives
:math:`\sum_a \lambda_a v^\top M_a v \ge t > 0`, so some cut inequality fails.

For small swarms the counts :math:`n_c` are few whole numbers, and an :class:`EnumeratedCell`
proves a cell by exhaustion instead: :func:`enumerate_cell` searches every count vector, in
exact integer arithmetic, and finds none that satisfies the model.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal

from fuzzynsb.bounds.certificate import ExactForce, PieceLike, piece_value, usable_pieces
from fuzzynsb.bounds.eventual import EventualCertificate, Start, check_eventual

__all__ = [
    "THEOREM",
    "CellCertificate",
    "CutBalanceCertificate",
    "EnumeratedCell",
    "Enumeration",
    "cell_failures",
    "check_cut_balance",
    "combined_form",
    "cut_matrices",
    "cut_weights",
    "enumerate_cell",
    "explain_cut_balance",
    "model_rows",
    "pair_lower_bounds",
]

THEOREM = "cut-balance bound on equilibria (docs/eventual.rst, 'A bound over equilibria')"
"""Name of the theorem a proved :class:`CutBalanceCertificate` comes from."""

#: What the bound says, in words (reported with it).
STATEMENT = (
    "every equilibrium with pairwise distinct positions has max|e_i| < bound; so limsup max|e_i|"
    " <= bound for every solution that keeps its robots apart in the limit (Proposition C)"
)

#: What the bound says for robots on a line (dimension 1).
LINE_STATEMENT = (
    "every equilibrium of robots on a line with pairwise distinct positions has max|e_i| <"
    " bound; so limsup max|e_i| <= bound for every solution on a line that keeps its robots"
    " apart in the limit (Proposition C)"
)

#: What the limsup reading assumes of a solution, in words (reported with every bound).
ASSUMPTIONS: tuple[str, ...] = (
    "the solution exists for all t >= 0 with pairwise distinct positions",
    "its robots stay apart in the limit: some delta > 0 and t0 with s_ij(t) >= delta for t >= t0",
    "the eventual bound the cells start from is proved for the same design and N",
)

_Q = Fraction
Matrix = tuple[tuple[Fraction, ...], ...]


@dataclass(frozen=True)
class CellCertificate:
    """Proof that no equilibrium has its farthest radius in ``[r_lo, r_hi]``.

    Attributes
    ----------
    r_lo, r_hi:
        The cell :math:`[R_a, R_b]`, :math:`0 < R_a \\le R_b`.
    width:
        The window width :math:`w > 0`.
    lam:
        :math:`\\lambda_a \\ge 0`, one per cut (:math:`K` of them).
    tau:
        :math:`\\tau_b \\ge 0`, one per variable (:math:`K + 1`).
    kappa:
        :math:`\\kappa_b`, one per variable.
    margin:
        :math:`t > 0`.
    gram:
        :math:`G`, :math:`K + 1` rows of equal length (zero for a linear-programme cell).
    """

    r_lo: Fraction
    r_hi: Fraction
    width: Fraction
    lam: tuple[Fraction, ...]
    tau: tuple[Fraction, ...]
    kappa: tuple[Fraction, ...]
    margin: Fraction
    gram: Matrix

    @property
    def windows(self) -> int:
        """:math:`K = \\lceil 2R_b/w \\rceil`."""
        return math.ceil(2 * self.r_hi / self.width)


@dataclass(frozen=True)
class EnumeratedCell:
    """Proof by exhaustion that no equilibrium has its farthest radius in ``[r_lo, r_hi]``.

    No vector of whole robot counts per window satisfies the cell's model
    (:func:`enumerate_cell` searches them all, in exact integer arithmetic, and visits
    ``nodes`` nodes of its tree). Tighter than :class:`CellCertificate` (no relaxation of the
    counts), and affordable for small swarms.

    Attributes
    ----------
    r_lo, r_hi, width:
        The cell and its window width, as for :class:`CellCertificate`.
    nodes:
        The size of the search tree; the checker repeats the search with this budget.
    """

    r_lo: Fraction
    r_hi: Fraction
    width: Fraction
    nodes: int

    @property
    def windows(self) -> int:
        """:math:`K = \\lceil 2R_b/w \\rceil`."""
        return math.ceil(2 * self.r_hi / self.width)


Cell = CellCertificate | EnumeratedCell


@dataclass(frozen=True)
class CutBalanceCertificate:
    """The cut-balance bound over equilibria of one design and swarm size.

    Attributes
    ----------
    robots:
        :math:`N`.
    status:
        ``"proved"`` (cells found for every radius from ``bound`` to ``top``; re-checked by
        :func:`check_cut_balance`) or ``"not-proved"``.
    bound:
        :math:`\\hat R`: every equilibrium has farthest radius below it (``None`` if not proved).
    top:
        The radius the cells reach: the proved eventual bound of ``start``, which every
        equilibrium keeps to.
    cells:
        Contiguous cells from ``bound`` up to ``top``.
    reason:
        Why it is not proved (empty when proved).
    line:
        ``True``: the cells use the exact pair terms of robots on a line (dimension 1), and the
        bound holds for the equilibria of the swarm on a line only; ``False``: the projected
        bounds (Lemma T), valid in every dimension.
    """

    robots: int
    status: Literal["proved", "not-proved"]
    bound: Fraction | None
    top: Fraction
    cells: tuple[Cell, ...]
    reason: str = ""
    line: bool = False
    theorem: str = THEOREM
    assumptions: tuple[str, ...] = ASSUMPTIONS

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary (numbers as floats, exact values as strings)."""
        return {
            "bound": None if self.bound is None else float(self.bound),
            "status": self.status,
            "theorem": self.theorem,
            "statement": LINE_STATEMENT if self.line else STATEMENT,
            "line": self.line,
            "assumptions": list(self.assumptions),
            "reason": self.reason,
            "certificate": {
                "bound_exact": None if self.bound is None else str(self.bound),
                "top": float(self.top),
                "cells": [
                    {
                        "r_lo": float(c.r_lo),
                        "r_hi": float(c.r_hi),
                        "width": float(c.width),
                        "windows": c.windows,
                        "method": (
                            "enumeration" if isinstance(c, EnumeratedCell) else "multipliers"
                        ),
                    }
                    for c in self.cells
                ],
            },
        }


# --------------------------------------------------------------------------- exact F


def _force_at(pieces: Sequence[PieceLike], u: Fraction) -> Fraction:
    if u <= pieces[0].lo:
        return piece_value(pieces[0], pieces[0].lo)
    for pc in pieces:
        if u <= pc.hi:
            return piece_value(pc, u)
    return piece_value(pieces[-1], pieces[-1].hi)


def _force_min(pieces: Sequence[PieceLike], d: Fraction, s1: Fraction, s2: Fraction) -> Fraction:
    """Exact :math:`\\min F(s - d)` over :math:`s \\in [s_1, s_2]`.

    Each piece is linear-fractional with a positive denominator, hence monotone, and F is
    constant outside the universe: the minimum is at an end or at a breakpoint inside.
    """
    us = {s1 - d, s2 - d}
    for pc in pieces:
        for b in (pc.lo, pc.hi):
            if s1 - d < b < s2 - d:
                us.add(b)
    return min(_force_at(pieces, u) for u in us)


def pair_lower_bounds(
    force: ExactForce, r_hi: Fraction, width: Fraction, *, line: bool = False
) -> dict[tuple[int, int], Fraction]:
    r"""Exact lower bounds :math:`C_{bc}` of the cut term of a pair in windows :math:`b < c`.

    A pair whose projected distance is :math:`\Delta` and whose distance is
    :math:`s \in [\Delta, 2R_b]` contributes :math:`g(s)\Delta` (:math:`g(s) = F(s-d)/s`) to a
    cut balance. For :math:`\Delta \in [p, q]` two lower bounds hold:

    * :math:`g(s)\Delta \ge \min(0, F(s - d))` (if :math:`g(s) < 0`, :math:`\Delta \le s`);
    * for :math:`p > 0`, :math:`g(s)\Delta \ge \min(p m, q m)`, :math:`m` a lower bound of
      :math:`g` on :math:`[p, 2R_b]`, found exactly on sub-intervals of width :math:`w/2`
      (:math:`F(s-d)/s \ge \min F / s_2` where :math:`\min F \ge 0`, else :math:`\min F/s_1`).

    :math:`C_{bc}` is the larger. With ``line`` (robots on a line, dimension 1) the distance
    *is* the projected distance, :math:`s = \Delta`, and the term is :math:`F(\Delta - d)`:
    :math:`C_{bc}` is its exact minimum over :math:`[p, q]`. Window 0 is depth 0; window
    :math:`c \ge 1` is depths :math:`[(c-1)w, \min(cw, 2R_b)]`, so :math:`[p, q] =
    [\max(lo_c - hi_b, 0), \min(hi_c - lo_b, 2R_b)]`. Keys are ``(b, c)`` for ``0 <= b < c <= K``.

    Examples
    --------
    >>> from fuzzynsb.fuzzy.design import load_design
    >>> C = pair_lower_bounds(load_design("examples/paper.yaml"), Fraction(20), Fraction(5))
    >>> C[(0, 1)], C[(0, 8)] > 0
    (Fraction(-1, 1), True)
    """
    got = usable_pieces(force)
    if isinstance(got, str):
        raise ValueError(got)
    pieces, d = got
    top = 2 * r_hi
    k_max = math.ceil(top / width)
    lo = [_Q(0)] + [(c - 1) * width for c in range(1, k_max + 1)]
    hi = [_Q(0)] + [min(c * width, top) for c in range(1, k_max + 1)]
    spans = {
        (b, c): (max(lo[c] - hi[b], _Q(0)), min(hi[c] - lo[b], top))
        for b in range(k_max + 1)
        for c in range(b + 1, k_max + 1)
    }
    if line:
        return {key: _force_min(pieces, d, p, q) for key, (p, q) in spans.items()}
    # sub-intervals [s_k, s_{k+1}] of width w/2 (the last one clipped at 2 R_b)
    step = width / 2
    grid = [min(step * k, top) for k in range(2 * k_max + 1)]
    grid = sorted(set(grid))
    f_low = [_force_min(pieces, d, a, b) for a, b in itertools.pairwise(grid)]
    g_low: list[Fraction | None] = [
        None if a == 0 else (f / b if f >= 0 else f / a)
        for (a, b), f in zip(itertools.pairwise(grid), f_low, strict=True)
    ]
    n_sub = len(f_low)
    # suffix minima: over the sub-intervals from k to the end (g only from s > 0 on)
    suffix_f: list[Fraction] = list(f_low)
    suffix_g: list[Fraction | None] = list(g_low)
    for k in range(n_sub - 2, -1, -1):
        suffix_f[k] = min(suffix_f[k], suffix_f[k + 1])
        gk, gn = suffix_g[k], suffix_g[k + 1]
        suffix_g[k] = None if gk is None or gn is None else min(gk, gn)
    index = {s: k for k, s in enumerate(grid)}

    def lower(p: Fraction, q: Fraction) -> Fraction:
        k = index[p]
        bound_a = min(_Q(0), suffix_f[k])
        m = suffix_g[k]
        if p > 0 and m is not None:
            return max(bound_a, min(p * m, q * m))
        return bound_a

    return {key: lower(p, q) for key, (p, q) in spans.items()}


def cut_weights(
    force: ExactForce, robots: int, r_hi: Fraction, width: Fraction, *, line: bool = False
) -> Matrix:
    r"""The pair weights :math:`S_{bc}` of the cut forms, one per pair of windows :math:`b < c`.

    :math:`S_{bc} = C_{bc}/2`, and :math:`C_{0c}/(2N)` for the farthest robot's row
    (:func:`pair_lower_bounds`); zero on and below the diagonal. Cut :math:`a` counts the pairs
    with :math:`b \le a < c`, so a combination of cuts with weights :math:`\lambda_a` is

    .. math::

       \sum_a \lambda_a M_a = S \circ (\Lambda_c - \Lambda_b) + \text{transpose},
       \qquad \Lambda_k = \sum_{a < k} \lambda_a,

    which :func:`combined_form` evaluates without forming the :math:`K` matrices.
    """
    C = pair_lower_bounds(force, r_hi, width, line=line)
    n = math.ceil(2 * r_hi / width) + 1
    half = _Q(1, 2)
    rows = [[_Q(0)] * n for _ in range(n)]
    for (b, c), val in C.items():
        rows[b][c] = val * (half / robots if b == 0 else half)
    return tuple(tuple(r) for r in rows)


def combined_form(weights: Matrix, lam: Sequence[Fraction]) -> list[list[Fraction]]:
    r""":math:`\sum_a \lambda_a M_a`, exactly, from :func:`cut_weights` (see there)."""
    n = len(weights)
    prefix = [_Q(0)]
    for x in lam:
        prefix.append(prefix[-1] + x)
    out = [[_Q(0)] * n for _ in range(n)]
    for b in range(n):
        row = weights[b]
        for c in range(b + 1, n):
            if row[c]:
                out[b][c] = out[c][b] = row[c] * (prefix[c] - prefix[b])
    return out


def cut_matrices(
    force: ExactForce,
    robots: int,
    r_lo: Fraction,
    r_hi: Fraction,
    width: Fraction,
    *,
    line: bool = False,
) -> tuple[list[Matrix], tuple[Fraction, ...], tuple[Fraction, ...]]:
    """The cut forms :math:`M_a`, the centroid row :math:`l` and the count row :math:`h`.

    Variables :math:`v = (1, \\nu_1, \\dots, \\nu_K)`: :math:`v^\\top M_a v` is the lower
    bound of cut :math:`a`'s balance divided by :math:`N^2` (the farthest robot's pairs carry
    the weight :math:`1/N`).
    """
    S = cut_weights(force, robots, r_hi, width, line=line)
    n = len(S)
    mats: list[Matrix] = []
    for a in range(n - 1):
        rows = [[_Q(0)] * n for _ in range(n)]
        for b in range(a + 1):
            for c in range(a + 1, n):
                rows[b][c] = rows[c][b] = S[b][c]
        mats.append(tuple(tuple(r) for r in rows))
    l_row, h_row = model_rows(robots, r_lo, r_hi, width)
    return mats, l_row, h_row


def model_rows(
    robots: int, r_lo: Fraction, r_hi: Fraction, width: Fraction
) -> tuple[tuple[Fraction, ...], tuple[Fraction, ...]]:
    """The centroid row :math:`l` and the count row :math:`h` of a cell's model."""
    n = math.ceil(2 * r_hi / width) + 1
    top = 2 * r_hi
    l_row = (-r_lo, *(min(c * width, top) for c in range(1, n)))
    h_row = (_Q(-(robots - 1), robots), *([_Q(1)] * (n - 1)))
    return l_row, h_row


@dataclass(frozen=True)
class Enumeration:
    """What :func:`enumerate_cell` found.

    Attributes
    ----------
    status:
        ``"empty"`` (no count vector satisfies the model), ``"point"`` or ``"budget"``.
    nodes:
        Nodes of the search tree visited.
    point:
        With ``"point"``: the counts :math:`(n_0 = 1, n_1, \\dots, n_K)`.
    """

    status: Literal["empty", "point", "budget"]
    nodes: int
    point: tuple[int, ...] | None = None


def _integer_rows(values: Sequence[Fraction]) -> tuple[list[int], int]:
    """``values`` times their common denominator, as integers, and that denominator."""
    den = 1
    for x in values:
        den = den * x.denominator // math.gcd(den, x.denominator)
    return [int(x * den) for x in values], den


def enumerate_cell(
    force: ExactForce,
    robots: int,
    r_lo: Fraction,
    r_hi: Fraction,
    width: Fraction,
    *,
    line: bool = False,
    max_nodes: int,
) -> Enumeration:
    r"""Search every vector of whole counts :math:`n_c` for one that satisfies a cell's model.

    The model in counts (:math:`n_0 = 1`, the farthest robot): :math:`\sum_{c\ge1} n_c = N - 1`,
    :math:`\sum_c n_c\bar\delta_c \ge NR_a`, and for every cut :math:`a`,
    :math:`\sum_{b\le a<c} C_{bc}n_bn_c \le 0`. Depth-first over the windows, in exact integer
    arithmetic (every :math:`C_{bc}` and depth times a common denominator). A branch is cut
    when no completion can meet the centroid row, or when some cut cannot: the cuts between
    two consecutive occupied windows :math:`b < b'` all equal :math:`\sum_{b''\le b}
    \sum_{c\ge b'} C_{b''c}n_{b''}n_c`, which, with :math:`r` robots still to place beyond the
    current window :math:`a`, is at least its known part plus :math:`r\min_{c>a}
    \sum_{b''\le b} n_{b''}C_{b''c}`.

    Returns an :class:`Enumeration`: ``"empty"`` when no vector exists (the cell is proved),
    ``"point"`` with the vector found, ``"budget"`` when ``max_nodes`` ran out first.
    """
    C = pair_lower_bounds(force, r_hi, width, line=line)
    k_max = math.ceil(2 * r_hi / width)
    keys = sorted(C)
    ints, _ = _integer_rows([C[k] for k in keys])
    coef = [[0] * (k_max + 1) for _ in range(k_max + 1)]
    for (b, c), x in zip(keys, ints, strict=True):
        coef[b][c] = x
    top = 2 * r_hi
    depth_rows, _ = _integer_rows(
        [robots * r_lo, *(min(c * width, top) for c in range(1, k_max + 1))]
    )
    need, depth = depth_rows[0], [0, *depth_rows[1:]]
    nodes = 0
    big = max((abs(x) for x in ints), default=0) * robots + 1

    def suffix_min(phi: list[int]) -> list[int]:
        out = [big] * (k_max + 2)
        for c in range(k_max, -1, -1):
            out[c] = min(phi[c], out[c + 1])
        return out

    # occupied windows: (phi = sum_{b'' <= b} n_b'' C_b''., its suffix minima, known part)
    Occ = list[tuple[list[int], list[int], int]]

    counts = [0] * (k_max + 1)
    counts[0] = 1

    def search(a: int, occ: Occ, left: int, depth_sum: int) -> bool | None:
        nonlocal nodes
        nodes += 1
        if nodes > max_nodes:
            return None
        if depth_sum + left * depth[k_max] < need:
            return False
        if any(known + left * suf[a + 1] > 0 for _, suf, known in occ):
            return False
        if left == 0:
            return True
        c = a + 1
        for k in range(left, -1, -1) if c < k_max else (left,):
            counts[c] = k
            if k == 0:
                got = search(c, occ, left, depth_sum)
            else:
                grown = [(phi, suf, known + k * phi[c]) for phi, suf, known in occ]
                last = occ[-1][0]
                phi = [x + k * y for x, y in zip(last, coef[c], strict=True)]
                grown.append((phi, suffix_min(phi), 0))
                got = search(c, grown, left - k, depth_sum + k * depth[c])
            if got is None or got:
                return got
        counts[c] = 0
        return False

    first = coef[0]
    found = search(0, [(first, suffix_min(first), 0)], robots - 1, 0)
    if found is None:
        return Enumeration("budget", nodes)
    if found:
        return Enumeration("point", nodes, tuple(counts))
    return Enumeration("empty", nodes)


def cell_failures(cell: Cell, force: ExactForce, robots: int, *, line: bool = False) -> set[str]:
    """Names of the conditions one cell fails (empty: no equilibrium of ``robots`` robots has
    its farthest radius in the cell).

    For a :class:`CellCertificate`: re-derives the cut forms from ``force``'s pieces
    (:func:`cut_weights`), builds :math:`W` from the cell's rationals and checks
    ``cell-shape``, ``cell-size``, ``lambda-sign``, ``tau-sign``, ``margin-sign`` and
    ``dominance`` exactly. For an :class:`EnumeratedCell`: ``cell-shape``, and
    ``enumeration`` unless :func:`enumerate_cell`, repeated with the cell's node budget, finds
    the model empty.
    """
    bad: set[str] = set()
    if not (0 < cell.r_lo <= cell.r_hi and cell.width > 0):
        return {"cell-shape"}
    if isinstance(cell, EnumeratedCell):
        got = enumerate_cell(
            force, robots, cell.r_lo, cell.r_hi, cell.width, line=line, max_nodes=cell.nodes
        )
        return set() if got.status == "empty" else {"enumeration"}
    k_max = cell.windows
    n = k_max + 1
    if len(cell.lam) != k_max or len(cell.tau) != n or len(cell.kappa) != n:
        return {"cell-size"}
    if any(len(r) != len(cell.gram[0]) for r in cell.gram) or len(cell.gram) != n:
        return {"cell-size"}
    if any(x < 0 for x in cell.lam):
        bad.add("lambda-sign")
    if any(x < 0 for x in cell.tau):
        bad.add("tau-sign")
    if not cell.margin > 0:
        bad.add("margin-sign")
    W = combined_form(cut_weights(force, robots, cell.r_hi, cell.width, line=line), cell.lam)
    l_row, h_row = model_rows(robots, cell.r_lo, cell.r_hi, cell.width)
    gram = cell.gram
    for i in range(n):
        for j in range(i, n):  # W is symmetric: each entry once, then mirrored
            w = W[i][j] - (cell.tau[i] * l_row[j] + l_row[i] * cell.tau[j]) / 2
            w -= (cell.kappa[i] * h_row[j] + h_row[i] * cell.kappa[j]) / 2
            w -= sum((a * b for a, b in zip(gram[i], gram[j], strict=True)), _Q(0))
            W[i][j] = W[j][i] = w
    W[0][0] -= cell.margin
    for i in range(n):
        off = sum((-W[i][j] for j in range(n) if j != i and W[i][j] < 0), _Q(0))
        if W[i][i] < off:
            bad.add("dominance")
            break
    return bad


def explain_cut_balance(
    cert: CutBalanceCertificate, force: ExactForce, start: Start, eventual: EventualCertificate
) -> tuple[str, ...]:
    """Names of the failed conditions of ``cert`` (empty: it proves its bound).

    ``start-eventual`` (``eventual`` is a proved eventual certificate of the same ``N`` that
    :func:`~fuzzynsb.bounds.eventual.check_eventual` accepts, and ``top`` is at least its bound),
    ``cell-cover`` (cells contiguous from ``bound`` to at least ``top``), and per cell
    ``cell-shape``, ``cell-size``, ``lambda-sign``, ``tau-sign``, ``margin-sign``,
    ``dominance``.
    """
    bad: set[str] = set()
    if cert.status != "proved" or cert.bound is None:
        return ("status",)
    if (
        eventual.status != "proved"
        or eventual.bound is None
        or eventual.robots != cert.robots
        or cert.top < eventual.bound
        or not check_eventual(eventual, force, start)
    ):
        bad.add("start-eventual")
    cells = cert.cells
    if (
        not cells
        or cells[0].r_lo != cert.bound
        or cells[-1].r_hi < cert.top
        or any(a.r_hi != b.r_lo for a, b in itertools.pairwise(cells))
    ):
        bad.add("cell-cover")
    for cell in cells:
        bad |= cell_failures(cell, force, cert.robots, line=cert.line)
    return tuple(sorted(bad))


def check_cut_balance(
    cert: CutBalanceCertificate, force: ExactForce, start: Start, eventual: EventualCertificate
) -> bool:
    """``True`` iff :func:`explain_cut_balance` finds nothing wrong."""
    return not explain_cut_balance(cert, force, start, eventual)
