r"""Proof of a cell by exhaustion: no vector of whole robot counts satisfies its model.

The cut-balance model of a cell (:mod:`fuzzynsb.bounds.cutmodel`) is a system of quadratic
inequalities in the numbers of robots per depth window. For small swarms these numbers are few
whole numbers, and :func:`enumerate_cell` searches them all, depth first over the windows, in
exact integer arithmetic. :func:`enumerate_banded` refines the search: the model whose states
are a depth window *and* a band of distances from the farthest robot's axis
(:func:`~fuzzynsb.bounds.cutmodel.banded_pair_bounds`) has larger pair bounds, so each of its
points lies over a point of the window model; it searches the band assignments of every window
point. Both count their nodes, so a checker repeats a search with the same budget. Pure exact
arithmetic; imports :mod:`fuzzynsb.bounds.cutmodel`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal

from fuzzynsb.bounds.certificate import ExactForce
from fuzzynsb.bounds.cutmodel import CellShape, banded_pair_bounds, pair_lower_bounds

__all__ = ["MAX_ENUMERATED_WINDOWS", "Enumeration", "enumerate_banded", "enumerate_cell"]

#: Most windows :func:`enumerate_cell` takes (its depth-first search recurses once per window).
MAX_ENUMERATED_WINDOWS = 400


@dataclass(frozen=True)
class Enumeration:
    """What :func:`enumerate_cell` or :func:`enumerate_banded` found.

    Attributes
    ----------
    status:
        ``"empty"`` (no count vector satisfies the model), ``"point"`` or ``"budget"``.
    nodes:
        Nodes of the search tree visited.
    point:
        With ``"point"``: the counts, :math:`(n_0 = 1, n_1, \\dots, n_K)` per window for
        :func:`enumerate_cell`, one per state of the banded model for :func:`enumerate_banded`.
    """

    status: Literal["empty", "point", "budget"]
    nodes: int
    point: tuple[int, ...] | None = None


class _Budget(Exception):
    """The node budget ran out (internal: ends a search)."""


class _Nodes:
    """A node counter with a budget."""

    def __init__(self, limit: int) -> None:
        self.count = 0
        self.limit = limit

    def visit(self) -> None:
        self.count += 1
        if self.count > self.limit:
            raise _Budget


def _integer_rows(values: Sequence[Fraction]) -> list[int]:
    """``values`` times their common denominator, as integers (the same positive scale)."""
    den = 1
    for x in values:
        den = den * x.denominator // math.gcd(den, x.denominator)
    return [int(x * den) for x in values]


def _check_windows(cell: CellShape) -> None:
    if cell.windows > MAX_ENUMERATED_WINDOWS:
        raise ValueError(
            f"enumerate_cell: {cell.windows} windows; at most {MAX_ENUMERATED_WINDOWS} (the"
            " search goes one level deeper per window)"
        )


def _window_points(
    force: ExactForce, robots: int, cell: CellShape, *, line: bool, nodes: _Nodes
) -> Iterator[tuple[int, ...]]:
    """Every count vector of the window model (see :func:`enumerate_cell`), one at a time."""
    r_lo, r_hi, width = cell.r_lo, cell.r_hi, cell.width
    k_max = cell.windows
    C = pair_lower_bounds(force, r_hi, width, line=line)
    keys = sorted(C)
    ints = _integer_rows([C[k] for k in keys])
    coef = [[0] * (k_max + 1) for _ in range(k_max + 1)]
    for (b, c), x in zip(keys, ints, strict=True):
        coef[b][c] = x
    top = 2 * r_hi
    depth_rows = _integer_rows([robots * r_lo, *(min(c * width, top) for c in range(1, k_max + 1))])
    need, depth = depth_rows[0], [0, *depth_rows[1:]]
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

    def search(a: int, occ: Occ, left: int, depth_sum: int) -> Iterator[tuple[int, ...]]:
        nodes.visit()
        if depth_sum + left * depth[k_max] < need:
            return
        if any(known + left * suf[a + 1] > 0 for _, suf, known in occ):
            return
        if left == 0:
            yield tuple(counts)
            return
        c = a + 1
        for k in range(left, -1, -1) if c < k_max else (left,):
            counts[c] = k
            if k == 0:
                yield from search(c, occ, left, depth_sum)
            else:
                grown = [(phi, suf, known + k * phi[c]) for phi, suf, known in occ]
                last = occ[-1][0]
                phi = [x + k * y for x, y in zip(last, coef[c], strict=True)]
                grown.append((phi, suffix_min(phi), 0))
                yield from search(c, grown, left - k, depth_sum + k * depth[c])
        counts[c] = 0

    first = coef[0]
    yield from search(0, [(first, suffix_min(first), 0)], robots - 1, 0)


def enumerate_cell(
    force: ExactForce, robots: int, cell: CellShape, *, line: bool = False, max_nodes: int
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
    _check_windows(cell)
    nodes = _Nodes(max_nodes)
    try:
        for point in _window_points(force, robots, cell, line=line, nodes=nodes):
            return Enumeration("point", nodes.count, point)
    except _Budget:
        return Enumeration("budget", nodes.count)
    return Enumeration("empty", nodes.count)


def enumerate_banded(
    force: ExactForce, robots: int, cell: CellShape, band: Fraction, *, max_nodes: int
) -> Enumeration:
    r"""Search the banded model of a cell (states: a depth window and a lateral band).

    The model in counts per state :math:`i` (:func:`~fuzzynsb.bounds.cutmodel.band_states`):
    the window counts sum over each window's states, the count and centroid rows as in
    :func:`enumerate_cell`, and for every cut :math:`a`, :math:`\sum B_{ij}n_in_j \le 0` over
    the state pairs with :math:`\text{window}(i) \le a < \text{window}(j)`
    (:func:`~fuzzynsb.bounds.cutmodel.banded_pair_bounds`). Since every :math:`B_{ij}` is at
    least the window bound of its two windows, a point of this model lies over a point of the
    window model; so the search takes every point of :func:`enumerate_cell`'s search (for
    robots off a line) and looks for an assignment of bands to its robots, window by window in
    depth order, robot by robot (the robots of one window in non-decreasing band order). A
    branch is cut when a cut between two occupied windows, all of whose robots on the shallow
    side have their bands, cannot be met: its known part plus, for every robot beyond it still
    without a band, the least it can add.

    Nodes of both searches count against ``max_nodes``. Returns an :class:`Enumeration` as
    :func:`enumerate_cell` does, with the point's counts per state.
    """
    _check_windows(cell)
    nodes = _Nodes(max_nodes)
    states, bounds = banded_pair_bounds(force, cell.r_hi, cell.width, band)
    keys = sorted(bounds)
    ints = _integer_rows([bounds[k] for k in keys])
    n_states = len(states)
    coef = [[0] * n_states for _ in range(n_states)]
    for (i, j), x in zip(keys, ints, strict=True):
        coef[i][j] = x
    of_window: list[list[int]] = [[] for _ in range(cell.windows + 1)]
    for i, st in enumerate(states):
        of_window[st.window].append(i)
    try:
        for counts in _window_points(force, robots, cell, line=False, nodes=nodes):
            found = _assign_bands(counts, of_window, coef, nodes)
            if found is not None:
                point = [0] * n_states
                for i in found:
                    point[i] += 1
                return Enumeration("point", nodes.count, tuple(point))
    except _Budget:
        return Enumeration("budget", nodes.count)
    return Enumeration("empty", nodes.count)


def _assign_bands(
    counts: tuple[int, ...], of_window: list[list[int]], coef: list[list[int]], nodes: _Nodes
) -> list[int] | None:
    """A state for every robot of the window point ``counts`` that meets every cut, or None.

    Robot 0 is the farthest robot (state 0). A *gap* ``g`` is the cut between the ``g``-th and
    the next occupied window; it opens once every robot up to the ``g``-th occupied window has
    a state: then ``phi[s]`` is what a robot in state ``s`` beyond it adds to it.
    """
    windows = [c for c, k in enumerate(counts) for _ in range(k)]  # robot -> window, sorted
    n = len(windows)
    # the first robot of each occupied window after the first opens the gap before it
    opens = {r for r in range(1, n) if windows[r] != windows[r - 1]}
    state = [0] * n
    # open gaps: (phi per state, least phi per window, known part, least rest)
    gaps: list[tuple[list[int], dict[int, int], int, int]] = []

    def search(r: int) -> bool:
        if r == n:
            return all(known <= 0 for _, _, known, _ in gaps)
        if r in opens:
            phi = [sum(coef[state[i]][s] for i in range(r)) for s in range(len(coef))]
            least = {c: min(phi[s] for s in of_window[c]) for c in set(windows[r:])}
            rest = sum(least[c] for c in windows[r:])
            if rest > 0:
                return False
            gaps.append((phi, least, 0, rest))
        c = windows[r]
        start = state[r - 1] if windows[r - 1] == c else of_window[c][0]
        saved = list(gaps)
        for s in of_window[c]:
            if s < start:
                continue
            nodes.visit()
            grown = [
                (phi, least, known + phi[s], rest - least[c]) for phi, least, known, rest in saved
            ]
            if any(known + rest > 0 for _, _, known, rest in grown):
                continue
            state[r] = s
            gaps[:] = grown
            if search(r + 1):
                return True
        gaps[:] = saved
        if r in opens:
            gaps.pop()
        return False

    return list(state) if search(1) else None
