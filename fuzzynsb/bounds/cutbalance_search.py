r"""Search for a cut-balance certificate (:mod:`fuzzynsb.bounds.cutbalance`).

Floats find the numbers: for each cell :math:`[R_a, R_b]` a semidefinite programme (cvxpy,
Clarabel) looks for multipliers that make the combined cut forms copositive on the model's
polytope (a positive semidefinite part plus an elementwise non-negative part). The solution
is converted to exact binary rationals and a cell is kept only when its exact check
(:func:`~fuzzynsb.bounds.cutbalance.cell_failures`) passes; the cells are contiguous by
construction, and :func:`~fuzzynsb.bounds.cutbalance.check_cut_balance` re-checks a whole
certificate from its numbers alone. Cells are laid from the proved eventual bound downwards; the
bound is where no cell of the smallest allowed width can be proved.

Examples
--------
No equilibrium of five robots of ``examples/weak.yaml`` has its farthest robot 40 to 50 from
the centroid (the widest found is 17.66):

>>> from fuzzynsb.fuzzy.design import load_design
>>> from fuzzynsb.bounds.cutbalance import cell_failures
>>> design = load_design("examples/weak.yaml")
>>> cell = prove_cell(design, 5, Fraction(40), Fraction(50), Fraction(4))
>>> cell is not None and cell.windows, cell_failures(cell, design, 5)
(25, set())
"""

from __future__ import annotations

import math
import threading
import warnings
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.bounds.certificate import ExactForce
from fuzzynsb.bounds.cutbalance import (
    CellCertificate,
    CutBalanceCertificate,
    cell_failures,
    cut_matrices,
)
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.polynomial import short_rational

__all__ = ["certify_cut_balance", "prove_cell"]

FloatArray = NDArray[np.float64]
_Q = Fraction
#: Diagonal margin the semidefinite programme keeps, so that rounding stays inside.
_EPS = 1e-6


def _exact(x: float) -> Fraction:
    return Fraction(float(x))


def _sdp(
    mf: list[FloatArray], lf: FloatArray, hf: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, float] | None:
    r"""Float ``(lambda, tau, kappa, Y, Z, t)`` with ``t > 0``, or ``None``.

    ``Y`` is the combined form :math:`\sum_a\lambda_a M_a - \operatorname{sym}(\tau l^\top) -
    \operatorname{sym}(\kappa h^\top)` at the solution.
    """
    import cvxpy

    cp: Any = cvxpy  # cvxpy's partial annotations do not cover its expression algebra
    k_max, n = len(mf), len(lf)
    lam = cp.Variable(k_max, nonneg=True)
    tau = cp.Variable(n, nonneg=True)
    kap = cp.Variable(n)
    z = cp.Variable((n, n), symmetric=True)
    t = cp.Variable()
    e00 = np.zeros((n, n))
    e00[0, 0] = 1.0
    y = sum(lam[a] * mf[a] for a in range(k_max))
    y = (
        y
        - (cp.outer(tau, lf) + cp.outer(lf, tau)) / 2
        - (cp.outer(kap, hf) + cp.outer(hf, kap)) / 2
    )
    s = y - t * e00 - z - _EPS * np.eye(n)
    prob = cp.Problem(cp.Maximize(t), [(s + s.T) / 2 >> 0, z >= 0, cp.sum(lam) == 1, t <= 1])
    failed: list[BaseException] = []

    def solve() -> None:
        try:
            prob.solve(solver="CLARABEL")
        except cp.error.SolverError as exc:
            failed.append(exc)

    # The solver runs in compiled code that does not look at signals; a worker thread keeps
    # the main thread free to take Ctrl-C at once (the abandoned solve ends with the process).
    worker = threading.Thread(target=solve, name="cut-balance-sdp", daemon=True)
    with warnings.catch_warnings():
        # "solution may be inaccurate": harmless, every cell is checked exactly afterwards
        warnings.simplefilter("ignore", UserWarning)
        worker.start()
        while worker.is_alive():
            worker.join(0.05)
    if failed:
        return None
    if prob.status not in ("optimal", "optimal_inaccurate") or t.value is None or t.value <= 0:
        return None
    return (
        np.maximum(np.asarray(lam.value, float), 0.0),
        np.maximum(np.asarray(tau.value, float), 0.0),
        np.asarray(kap.value, float),
        np.asarray(y.value, float),
        np.maximum(np.asarray(z.value, float), 0.0),
        float(t.value),
    )


def prove_cell(
    force: ExactForce, robots: int, r_lo: Fraction, r_hi: Fraction, width: Fraction
) -> CellCertificate | None:
    """Prove one cell: no equilibrium has its farthest radius in ``[r_lo, r_hi]``.

    Returns the exactly checked :class:`~fuzzynsb.bounds.cutbalance.CellCertificate`, or
    ``None`` when the semidefinite programme finds no multipliers or the rounded ones fail the
    exact check.
    """
    mats, l_row, h_row = cut_matrices(force, robots, r_lo, r_hi, width)
    mf = [np.array(M, dtype=float) for M in mats]
    lf = np.array(l_row, dtype=float)
    hf = np.array(h_row, dtype=float)
    found = _sdp(mf, lf, hf)
    if found is None:
        return None
    lam, tau, kap, y, z, t = found
    margin = t / 2
    sf = y - z
    sf[0, 0] -= margin
    vals, vecs = np.linalg.eigh((sf + sf.T) / 2)
    gram = vecs * np.sqrt(np.maximum(vals - _EPS / 2, 0.0))
    cell = CellCertificate(
        r_lo=r_lo,
        r_hi=r_hi,
        width=width,
        lam=tuple(_exact(x) for x in lam),
        tau=tuple(_exact(x) for x in tau),
        kappa=tuple(_exact(x) for x in kap),
        margin=short_rational(margin, up=False, digits=6),
        gram=tuple(tuple(_exact(x) for x in row) for row in gram),
    )
    return None if cell_failures(cell, force, robots) else cell


def certify_cut_balance(
    force: ExactForce,
    eventual: EventualCertificate,
    *,
    windows: tuple[int, ...] = (60,),
    min_width: float = 0.1,
    ratio: float = 1.25,
    min_ratio: float = 1.02,
    max_cells: int = 60,
) -> CutBalanceCertificate:
    r"""Prove that every equilibrium's farthest radius is below some :math:`\hat R`.

    Parameters
    ----------
    force:
        The design (exact pieces).
    eventual:
        A proved eventual certificate (:func:`~fuzzynsb.bounds.eventual_search.
        certify_eventual`): every equilibrium keeps to its bound, where the cells start.
    windows:
        How many windows a cell tries, coarsest first: :math:`w = \max(2R_b/\text{count},
        \text{min\_width}\cdot d)`, rounded up to a short rational; the next count is tried
        only when a coarser one fails.
    min_width:
        Smallest window width, in units of :math:`d`.
    ratio, min_ratio:
        A cell first tries :math:`R_a = R_b/\text{ratio}`; on failure the cell is narrowed
        (square root of its ratio) down to ``min_ratio``, where the search stops.
    max_cells:
        Budget of cells (a count, not a time).

    Returns
    -------
    CutBalanceCertificate
        ``"proved"`` with ``bound`` :math:`\hat R` the lowest cell's :math:`R_a` (when at least
        one cell was proved); otherwise ``"not-proved"`` with the reason.
    """
    robots = eventual.robots
    if eventual.status != "proved" or eventual.bound is None:
        return CutBalanceCertificate(
            robots, "not-proved", None, _Q(0), (), "the eventual bound is not proved"
        )
    top = eventual.bound
    d = float(force.distance_exact)
    cells: list[CellCertificate] = []
    r_hi = top
    tries = 0
    while tries < max_cells:
        step = ratio
        proved = None
        while step >= min_ratio and proved is None and tries < max_cells:
            r_lo = short_rational(float(r_hi) / step, up=False, digits=6)
            for count in windows:
                tries += 1
                w = max(float(r_hi) / (count / 2), min_width * d)
                width = short_rational(w, up=True, digits=4)
                proved = prove_cell(force, robots, r_lo, r_hi, width)
                if proved is not None or w == min_width * d or tries >= max_cells:
                    break
            step = math.sqrt(step)
        if proved is None:
            break
        cells.append(proved)
        r_hi = proved.r_lo
    if not cells:
        return CutBalanceCertificate(
            robots, "not-proved", None, top, (), "no cell below the eventual bound could be proved"
        )
    cells.reverse()
    return CutBalanceCertificate(robots, "proved", cells[0].r_lo, top, tuple(cells))
