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

* cut :math:`a = 0, \dots, K-1`: :math:`v^\top M_a v \le 0`
  (:func:`~fuzzynsb.bounds.cutmodel.cut_matrices`);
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
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal

from fuzzynsb.bounds.certificate import ExactForce, usable_pieces
from fuzzynsb.bounds.cutmodel import (
    CellShape,
    Matrix,
    combined_form,
    cut_weights,
    model_rows,
)
from fuzzynsb.bounds.eventual import EventualCertificate, Start, check_eventual
from fuzzynsb.bounds.exhaustion import MAX_ENUMERATED_WINDOWS, enumerate_banded, enumerate_cell
from fuzzynsb.io.limits import MAX_BAND_NODES
from fuzzynsb.io.rational import (
    q_list,
    q_or_none,
    q_text,
    read_list,
    read_q,
    read_q_list,
    read_q_or_none,
)
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "THEOREM",
    "BandedCell",
    "CellCertificate",
    "CutBalanceCertificate",
    "EnumeratedCell",
    "cell_failures",
    "check_cut_balance",
    "explain_cut_balance",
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


@dataclass(frozen=True)
class CellCertificate(CellShape):
    """Proof that no equilibrium has its farthest radius in ``[r_lo, r_hi]``.

    Attributes
    ----------
    r_lo, r_hi, width:
        The cell and its window width (:class:`~fuzzynsb.bounds.cutmodel.CellShape`).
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

    lam: tuple[Fraction, ...]
    tau: tuple[Fraction, ...]
    kappa: tuple[Fraction, ...]
    margin: Fraction
    gram: Matrix


@dataclass(frozen=True)
class EnumeratedCell(CellShape):
    """Proof by exhaustion that no equilibrium has its farthest radius in ``[r_lo, r_hi]``.

    No vector of whole robot counts per window satisfies the cell's model
    (:func:`enumerate_cell` searches them all, in exact integer arithmetic, and visits
    ``nodes`` nodes of its tree). Tighter than :class:`CellCertificate` (no relaxation of the
    counts), and affordable for small swarms.

    Attributes
    ----------
    r_lo, r_hi, width:
        The cell and its window width (:class:`~fuzzynsb.bounds.cutmodel.CellShape`).
    nodes:
        The size of the search tree; the checker repeats the search with this budget.
    """

    nodes: int


@dataclass(frozen=True)
class BandedCell(CellShape):
    """Proof by exhaustion in the banded model: no vector of whole robot counts per state
    (a depth window and a band of distances from the farthest robot's axis) satisfies the
    cell's model (:func:`~fuzzynsb.bounds.exhaustion.enumerate_banded`, ``nodes`` nodes).
    Tighter than :class:`EnumeratedCell` off a line: a pair's distance range comes from both
    robots' bands, not from the farthest room their depths allow.

    Attributes
    ----------
    r_lo, r_hi, width:
        The cell and its window width (:class:`~fuzzynsb.bounds.cutmodel.CellShape`).
    band:
        The band width :math:`h > 0`.
    nodes:
        The size of the search tree; the checker repeats the search with this budget.
    """

    band: Fraction
    nodes: int


Cell = CellCertificate | EnumeratedCell | BandedCell

#: How each kind of cell is proved, as the JSON names it.
_METHODS: dict[type, str] = {
    CellCertificate: "multipliers",
    EnumeratedCell: "enumeration",
    BandedCell: "bands",
}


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
        """JSON-ready and lossless: every cell with its multipliers or its exhaustion record,
        exact, as strings (:meth:`from_dict` reads it back; :meth:`summary` is the short form
        of reports)."""
        return {
            "status": self.status,
            "robots": self.robots,
            "bound": q_or_none(self.bound),
            "top": q_text(self.top),
            "line": self.line,
            "cells": [_cell_dict(c) for c in self.cells],
            "reason": self.reason,
            "theorem": self.theorem,
            "statement": LINE_STATEMENT if self.line else STATEMENT,
            "assumptions": list(self.assumptions),
        }

    @classmethod
    def from_dict(
        cls, data: object, *, reader: Reader | None = None, path: KeyPath = ()
    ) -> CutBalanceCertificate:
        """The certificate :meth:`to_dict` wrote; a malformed one raises ``reader.error``
        naming the key path (a plain :class:`~fuzzynsb.errors.InputError` without a reader)."""
        rd = reader or Reader()
        keys = (
            "status",
            "robots",
            "bound",
            "top",
            "line",
            "cells",
            "reason",
            "theorem",
            "statement",
            "assumptions",
        )
        m = rd.mapping(path, data, keys=keys, required=keys)
        status = rd.choice((*path, "status"), m["status"], ("proved", "not-proved"))
        line = m["line"]
        if not isinstance(line, bool):
            raise rd.fail((*path, "line"), f"got {line!r}", "true or false")
        cells = read_list(rd, (*path, "cells"), m["cells"], expected="a list of cells")
        notes = read_list(rd, (*path, "assumptions"), m["assumptions"], expected="strings")
        rd.string((*path, "statement"), m["statement"])
        return cls(
            robots=rd.integer((*path, "robots"), m["robots"], minimum=2),
            status="proved" if status == "proved" else "not-proved",
            bound=read_q_or_none(rd, (*path, "bound"), m["bound"]),
            top=read_q(rd, (*path, "top"), m["top"]),
            cells=tuple(_read_cell(rd, (*path, "cells", i), c) for i, c in enumerate(cells)),
            reason=rd.string((*path, "reason"), m["reason"]),
            line=line,
            theorem=rd.string((*path, "theorem"), m["theorem"]),
            assumptions=tuple(rd.string((*path, "assumptions", i), a) for i, a in enumerate(notes)),
        )

    def summary(self) -> dict[str, object]:
        """JSON-ready summary for reports (numbers as floats, exact values as strings)."""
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
                        "method": _METHODS[type(c)],
                    }
                    for c in self.cells
                ],
            },
        }


def _cell_dict(c: Cell) -> dict[str, object]:
    out: dict[str, object] = {
        "method": _METHODS[type(c)],
        "r_lo": q_text(c.r_lo),
        "r_hi": q_text(c.r_hi),
        "width": q_text(c.width),
    }
    if isinstance(c, CellCertificate):
        out["lam"] = q_list(c.lam)
        out["tau"] = q_list(c.tau)
        out["kappa"] = q_list(c.kappa)
        out["margin"] = q_text(c.margin)
        out["gram"] = [q_list(row) for row in c.gram]
    else:
        if isinstance(c, BandedCell):
            out["band"] = q_text(c.band)
        out["nodes"] = c.nodes
    return out


#: The keys of each kind of cell in :meth:`CutBalanceCertificate.to_dict`.
_CELL_KEYS: dict[str, tuple[str, ...]] = {
    "multipliers": ("lam", "tau", "kappa", "margin", "gram"),
    "enumeration": ("nodes",),
    "bands": ("band", "nodes"),
}


def _read_cell(rd: Reader, path: KeyPath, value: object) -> Cell:
    """One cell of :func:`_cell_dict`, its window count within what the checker takes."""
    head = rd.mapping(path, value, required=("method",))
    method = rd.choice((*path, "method"), head["method"], tuple(_CELL_KEYS))
    keys = ("method", "r_lo", "r_hi", "width", *_CELL_KEYS[method])
    m = rd.mapping(path, value, keys=keys, required=keys)
    r_lo = read_q(rd, (*path, "r_lo"), m["r_lo"])
    r_hi = read_q(rd, (*path, "r_hi"), m["r_hi"])
    width = read_q(rd, (*path, "width"), m["width"])
    if not (0 < r_lo <= r_hi and width > 0):
        raise rd.fail(path, "not a cell", "0 < r_lo <= r_hi and width > 0")
    shape = CellShape(r_lo, r_hi, width)
    if shape.windows > MAX_ENUMERATED_WINDOWS:
        raise rd.fail(
            (*path, "width"),
            f"{shape.windows} windows",
            f"at most {MAX_ENUMERATED_WINDOWS} windows (2 r_hi / width)",
        )
    if method != "multipliers":
        nodes = rd.integer((*path, "nodes"), m["nodes"], minimum=1, maximum=MAX_BAND_NODES)
        if method == "enumeration":
            return EnumeratedCell(r_lo, r_hi, width, nodes)
        return BandedCell(r_lo, r_hi, width, read_q(rd, (*path, "band"), m["band"]), nodes)
    k = shape.windows
    gram_rows = read_list(rd, (*path, "gram"), m["gram"], expected="a list of rows")
    return CellCertificate(
        r_lo,
        r_hi,
        width,
        lam=read_q_list(rd, (*path, "lam"), m["lam"], length=k),
        tau=read_q_list(rd, (*path, "tau"), m["tau"], length=k + 1),
        kappa=read_q_list(rd, (*path, "kappa"), m["kappa"], length=k + 1),
        margin=read_q(rd, (*path, "margin"), m["margin"]),
        gram=tuple(read_q_list(rd, (*path, "gram", i), row) for i, row in enumerate(gram_rows)),
    )


def cell_failures(cell: Cell, force: ExactForce, robots: int, *, line: bool = False) -> set[str]:
    """Names of the conditions one cell fails (empty: no equilibrium of ``robots`` robots has
    its farthest radius in the cell).

    ``force`` when the pieces are not usable
    (:func:`~fuzzynsb.bounds.certificate.usable_pieces`). For a :class:`CellCertificate`:
    re-derives the cut forms from ``force``'s pieces
    (:func:`~fuzzynsb.bounds.cutmodel.cut_weights`), builds :math:`W` from the cell's
    rationals and checks ``cell-shape``, ``cell-size``, ``lambda-sign``, ``tau-sign``,
    ``margin-sign`` and ``dominance`` exactly. For an :class:`EnumeratedCell`: ``cell-shape``, and
    ``enumeration`` unless :func:`enumerate_cell`, repeated with the cell's node budget, finds
    the model empty.
    """
    bad: set[str] = set()
    if isinstance(usable_pieces(force), str):
        return {"force"}
    if not (0 < cell.r_lo <= cell.r_hi and cell.width > 0):
        return {"cell-shape"}
    if isinstance(cell, EnumeratedCell):
        got = enumerate_cell(force, robots, cell, line=line, max_nodes=cell.nodes)
        return set() if got.status == "empty" else {"enumeration"}
    if isinstance(cell, BandedCell):
        if line or not cell.band > 0:
            return {"band"}
        got = enumerate_banded(force, robots, cell, cell.band, max_nodes=cell.nodes)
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
    l_row, h_row = model_rows(robots, cell)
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

    ``force`` first: the pieces must be usable
    (:func:`~fuzzynsb.bounds.certificate.usable_pieces`: contiguous, continuous, positive
    denominators), as every pair bound is derived from them.
    ``start-eventual`` (``eventual`` is a proved eventual certificate of the same ``N`` that
    :func:`~fuzzynsb.bounds.eventual.check_eventual` accepts, and ``top`` is at least its bound),
    ``cell-cover`` (cells contiguous from ``bound`` to at least ``top``), and per cell
    ``cell-shape``, ``cell-size``, ``lambda-sign``, ``tau-sign``, ``margin-sign``,
    ``dominance``.
    """
    bad: set[str] = set()
    if isinstance(usable_pieces(force), str):
        return ("force",)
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
