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
>>> cell = prove_cell(design, 5, CellShape(Fraction(40), Fraction(50), Fraction(4)))
>>> cell is not None and cell.windows, cell_failures(cell, design, 5)
(25, set())
"""

from __future__ import annotations

import math
import threading
import warnings
from collections.abc import Sequence
from fractions import Fraction
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.bounds.certificate import ExactForce
from fuzzynsb.bounds.cutbalance import (
    BandedCell,
    Cell,
    CellCertificate,
    CutBalanceCertificate,
    EnumeratedCell,
    cell_failures,
)
from fuzzynsb.bounds.cutmodel import CellShape, cut_weights, model_rows
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.exhaustion import enumerate_banded, enumerate_cell
from fuzzynsb.bounds.polynomial import short_rational
from fuzzynsb.io.validate import integer, number

__all__ = [
    "BAND",
    "BAND_NODES",
    "CELL_RATIO",
    "MAX_WINDOWS",
    "MIN_RATIO",
    "WINDOW_COUNTS",
    "WINDOW_WIDTH",
    "certify_cut_balance",
    "prove_cell",
    "valid_max_windows",
    "valid_window_width",
]

#: Default ratio :math:`R_b/R_a` of the first cell :func:`certify_cut_balance` tries.
CELL_RATIO = 1.25
#: Default band width of the banded model, in units of ``d`` (:func:`certify_cut_balance`).
BAND = 0.15
#: The band widths :func:`certify_cut_balance` takes lie in ``(MIN_BAND, MAX_BAND)``, in units of
#: ``d`` (narrower bands multiply the states: about ``2 R / (band d)`` per window).
MIN_BAND, MAX_BAND = 0.01, 100.0
#: Default node budget of one banded cell (a count, not a time).
BAND_NODES = 5_000_000
#: Default smallest cell ratio of :func:`certify_cut_balance` (narrower cells: tighter, slower).
MIN_RATIO = 1.004
#: Default smallest window width of :func:`certify_cut_balance`, in units of ``d``.
WINDOW_WIDTH = 0.1
#: The smallest window widths :func:`certify_cut_balance` takes lie in
#: ``(MIN_WINDOW_WIDTH, MAX_WINDOW_WIDTH)``, in units of ``d`` (the windows of a cell number
#: about ``2 R_b / (width d)``; narrower windows give tighter pair bounds and larger programmes).
MIN_WINDOW_WIDTH, MAX_WINDOW_WIDTH = 0.01, 100.0
#: Default window counts a cell tries, coarsest first (:func:`certify_cut_balance`).
WINDOW_COUNTS = (60, 90)
#: Default largest window count of a cell: the largest default count.
MAX_WINDOWS = WINDOW_COUNTS[-1]
#: The largest window counts :func:`certify_cut_balance` takes lie in
#: ``[MAX_WINDOWS, WINDOW_LIMIT]`` (a programme of ``K`` windows has a ``K + 1`` square matrix and
#: about ``K^2/2`` non-negative variables).
WINDOW_LIMIT = 400

FloatArray = NDArray[np.float64]
_Q = Fraction
#: Window count from which a cell tries SCS before Clarabel (:func:`prove_cell`).
FAST_FROM = 60

#: Diagonal margin the semidefinite programme keeps, so that rounding stays inside.
_EPS = 1e-6


def _exact(x: float) -> Fraction:
    return Fraction(float(x))


#: The programmes a cell may try (:func:`_solve`).
Kind = Literal["lp", "sdp-fast", "sdp"]

Found = tuple[FloatArray, FloatArray, FloatArray, FloatArray, float]


def _run(prob: Any, **opts: Any) -> bool:
    """Solve ``prob`` in a worker thread; ``False`` if the solver gave up.

    The solvers run in compiled code that does not look at signals; the worker keeps the main
    thread free to take Ctrl-C at once (the abandoned solve ends with the process).
    """
    import cvxpy

    failed: list[BaseException] = []

    def solve() -> None:
        try:
            prob.solve(**opts)
        except cvxpy.error.SolverError as exc:
            failed.append(exc)

    worker = threading.Thread(target=solve, name="cut-balance-solve", daemon=True)
    with warnings.catch_warnings():
        # "solution may be inaccurate": harmless, every cell is checked exactly afterwards
        warnings.simplefilter("ignore", UserWarning)
        worker.start()
        while worker.is_alive():
            worker.join(0.05)
    return not failed


def _solve(
    weights: FloatArray, lf: FloatArray, hf: FloatArray, kind: Kind
) -> Found | Literal["failed"] | None:
    r"""Float ``(lambda, tau, kappa, P, t)`` with ``t > 0``; ``None`` if the best margin is
    not positive; ``"failed"`` if the solver gave no answer (an error, an iteration limit).

    The combined form :math:`Y = \sum_a\lambda_a M_a - \operatorname{sym}(\tau l^\top) -
    \operatorname{sym}(\kappa h^\top)` is built from the pair weights and the prefix sums of
    :math:`\lambda` (:func:`~fuzzynsb.bounds.cutmodel.cut_weights`). ``P`` is the part of
    :math:`Y` the certificate's Gram matrix must cover:

    * ``"sdp-fast"`` (SCS, first order) and ``"sdp"`` (Clarabel, interior point): maximise
      :math:`t` with :math:`Y - tE_{00} - Z - \epsilon I \succeq 0`, :math:`Z \ge 0`
      elementwise; ``P`` is :math:`Y - Z`;
    * ``"lp"``: :math:`Y - tE_{00}` itself passes the dominance test with a small slack; no
      Gram part (``P`` is zero). Much faster and weaker: it proves the cells far above every
      equilibrium.
    """
    import cvxpy

    cp: Any = cvxpy  # cvxpy's partial annotations do not cover its expression algebra
    n = len(lf)
    lam = cp.Variable(n - 1, nonneg=True)
    tau = cp.Variable(n, nonneg=True)
    kap = cp.Variable(n)
    t = cp.Variable()
    prefix = cp.hstack([np.zeros(1), cp.cumsum(lam)])
    ones = np.ones((n, 1))
    gaps = (
        ones @ cp.reshape(prefix, (1, n), order="C")
        - cp.reshape(prefix, (n, 1), order="C") @ ones.T
    )
    upper = cp.multiply(weights, gaps)  # S_bc (Lambda_c - Lambda_b) above the diagonal
    y = (
        upper
        + upper.T
        - (cp.outer(tau, lf) + cp.outer(lf, tau)) / 2
        - (cp.outer(kap, hf) + cp.outer(hf, kap)) / 2
    )
    e00 = np.zeros((n, n))
    e00[0, 0] = 1.0
    cons: list[Any] = [cp.sum(lam) == 1, t <= 1]
    z = None
    if kind == "lp":
        w = y - t * e00
        m = cp.Variable((n, n), nonneg=True)
        off = cp.sum(cp.multiply(m, 1 - np.eye(n)), axis=1)
        cons += [m >= -w, cp.diag(w) - off >= _EPS / 10]
    else:
        z = cp.Variable((n, n), symmetric=True)
        part = y - t * e00 - z - _EPS * np.eye(n)
        cons += [(part + part.T) / 2 >> 0, z >= 0]
    prob = cp.Problem(cp.Maximize(t), cons)
    opts: dict[str, Any] = {"solver": "CLARABEL"}
    if kind == "sdp-fast":
        opts = {"solver": "SCS", "eps_abs": 1e-8, "eps_rel": 1e-8, "max_iters": 200_000}
    if not _run(prob, **opts) or prob.status not in ("optimal", "optimal_inaccurate"):
        return "failed"
    if t.value is None:
        return "failed"
    if t.value <= 0:
        return None
    yv = np.asarray(y.value, float)
    part_v = np.zeros((n, n)) if z is None else yv - np.maximum(np.asarray(z.value, float), 0.0)
    return (
        np.maximum(np.asarray(lam.value, float), 0.0),
        np.maximum(np.asarray(tau.value, float), 0.0),
        np.asarray(kap.value, float),
        part_v,
        float(t.value),
    )


def _round(found: Found, kind: Kind, cell: CellShape) -> CellCertificate:
    """The float solution as a cell certificate with exact binary rationals."""
    lam, tau, kap, part, t = found
    margin = t / 2
    if kind == "lp":
        gram = np.zeros((len(tau), 0))
    else:
        part = (part + part.T) / 2
        part[0, 0] -= margin
        vals, vecs = np.linalg.eigh(part)
        keep = vals > _EPS / 2
        gram = vecs[:, keep] * np.sqrt(vals[keep] - _EPS / 2)
    return CellCertificate(
        r_lo=cell.r_lo,
        r_hi=cell.r_hi,
        width=cell.width,
        lam=tuple(_exact(x) for x in lam),
        tau=tuple(_exact(x) for x in tau),
        kappa=tuple(_exact(x) for x in kap),
        margin=short_rational(margin, up=False, digits=6),
        gram=tuple(tuple(_exact(x) for x in row) for row in gram),
    )


def _kinds(windows: int, *, lp: bool) -> tuple[Kind, ...]:
    """The programmes a cell of ``windows`` windows tries, in order (see :func:`prove_cell`)."""
    sdp: tuple[Kind, ...] = ("sdp",) if windows < FAST_FROM else ("sdp-fast", "sdp")
    return ("lp", *sdp) if lp else sdp


def prove_cell(
    force: ExactForce,
    robots: int,
    cell: CellShape,
    *,
    line: bool = False,
    kinds: Sequence[Kind] | None = None,
) -> CellCertificate | None:
    """Prove one cell: no equilibrium has its farthest radius in ``[r_lo, r_hi]``.

    Tries the programmes of ``kinds`` in turn (:func:`_solve`; by default ``lp``, then
    ``sdp`` below :data:`FAST_FROM` windows, ``sdp-fast`` and ``sdp`` from there: measured, the
    interior-point solver is faster on small cells and SCS on large ones) and returns the first
    certificate whose rounded numbers pass the exact check
    (:func:`~fuzzynsb.bounds.cutbalance.cell_failures`), or ``None``. The linear programme is
    fast and weak, so its failure leads to the next kind; a semidefinite programme that finds
    no positive margin ends the search (the other one solves the same programme), and one whose
    solver gives no answer, or whose rounded numbers fail the check, leads to the next kind.
    """
    weights = np.array(cut_weights(force, robots, cell.r_hi, cell.width, line=line), dtype=float)
    l_row, h_row = model_rows(robots, cell)
    lf = np.array(l_row, dtype=float)
    hf = np.array(h_row, dtype=float)
    if kinds is None:
        kinds = _kinds(len(lf) - 1, lp=True)
    for kind in kinds:
        found = _solve(weights, lf, hf, kind)
        if isinstance(found, str) or (found is None and kind == "lp"):
            continue
        if found is None:
            return None
        got = _round(found, kind, cell)
        if not cell_failures(got, force, robots, line=line):
            return got
    return None


def valid_window_width(value: object, *, key: str = "min_width") -> float:
    """A smallest window width (units of ``d``) in ``(MIN_WINDOW_WIDTH, MAX_WINDOW_WIDTH)``.

    >>> valid_window_width(0.05)
    0.05
    """
    return number(value, key=key, above=MIN_WINDOW_WIDTH, below=MAX_WINDOW_WIDTH)


def valid_max_windows(
    value: object, *, key: str = "max_windows", counts: Sequence[int] = WINDOW_COUNTS
) -> int:
    """A largest window count: an integer from the largest of ``counts`` (the window counts
    a cell tries first) to :data:`WINDOW_LIMIT`.

    >>> valid_max_windows(125)
    125
    """
    return integer(value, key=key, minimum=max(counts), maximum=WINDOW_LIMIT)


def _widths(r_hi: float, windows: Sequence[int], floor: float) -> list[float]:
    """``2 R_b / count`` for each count, at least ``floor``; repeats dropped."""
    return list(dict.fromkeys(max(2 * r_hi / count, floor) for count in windows))


def _width(w: float) -> Fraction:
    """A cell's window width: ``w`` rounded up to a short rational."""
    return short_rational(w, up=True, digits=4)


def certify_cut_balance(
    force: ExactForce,
    eventual: EventualCertificate,
    *,
    windows: tuple[int, ...] = WINDOW_COUNTS,
    min_width: float = WINDOW_WIDTH,
    max_windows: int = MAX_WINDOWS,
    ratio: float = CELL_RATIO,
    min_ratio: float = MIN_RATIO,
    max_cells: int = 120,
    line: bool = False,
    enumerate_nodes: int = 200_000,
    band: float = BAND,
    band_nodes: int = BAND_NODES,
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
        0.1\,d)` (:data:`WINDOW_WIDTH`), rounded up to a short rational; the next count is
        tried only when a coarser one fails.
    min_width:
        Smallest window width, in units of :math:`d`: a number in ``(MIN_WINDOW_WIDTH,
        MAX_WINDOW_WIDTH)``. The windows above are at least :data:`WINDOW_WIDTH` (or
        ``min_width``, if larger) wide; below the last cell they prove, a smaller ``min_width``
        lays further cells with the same counts and this floor (only the widths at least 1 %
        narrower than the default ones). The floor binds when :math:`2R_b/\text{count}` is
        below it, i.e. for swarms a few :math:`d` across, where narrower windows prove lower
        cells (measured in ``docs/eventual.rst``) with larger programmes. Exhaustion, after
        that, keeps the default first width.
    max_windows:
        Largest window count, an integer from the largest of ``windows`` to
        :data:`WINDOW_LIMIT`: above that largest count, the cells below the last one the
        default windows prove also try :math:`w = \max(2R_b/\text{max\_windows},\
        \text{min\_width}\cdot d)`, if that is at least 1 % narrower than the default ones.
        This is what makes the windows of a swarm many :math:`d` across narrower
        (``min_width`` binds for small ones); the programme grows like the square of the count.
    ratio, min_ratio:
        A cell first tries :math:`R_a = R_b/\text{ratio}`; on failure the cell is narrowed
        (square root of its ratio) down to ``min_ratio``, where the search stops.
    max_cells:
        Budget of cells (a count, not a time).
    line:
        Robots on a line (dimension 1): the exact pair terms instead of the projected bounds,
        so the bound is lower but holds for the line only.
    enumerate_nodes:
        Below the last cell the programmes prove, cells are tried by exhaustion
        (:func:`~fuzzynsb.bounds.exhaustion.enumerate_cell`, the first window count) with this
        many nodes each (a count, not a time): exact, and much tighter for small swarms, whose
        count vectors are few. ``0`` turns it off.
    band, band_nodes:
        Off a line, a cell that :func:`~fuzzynsb.bounds.exhaustion.enumerate_cell` does not
        prove is tried in the banded model (:func:`~fuzzynsb.bounds.exhaustion.
        enumerate_banded`: states are a depth window and a band of distances from the
        farthest robot's axis), with bands ``band`` times :math:`d` wide (0, or a number in
        ``(MIN_BAND, MAX_BAND)``) and ``band_nodes`` nodes (a count); once a banded cell runs
        out of nodes, no further one is tried (lower cells have no fewer points).
        ``band_nodes = 0`` (or ``band = 0``) turns it off.

    Returns
    -------
    CutBalanceCertificate
        ``"proved"`` with ``bound`` :math:`\hat R` the lowest cell's :math:`R_a` (when at least
        one cell was proved); otherwise ``"not-proved"`` with the reason.
    """
    valid_window_width(min_width)
    valid_max_windows(max_windows, counts=windows)
    if band != 0:
        number(band, key="band", above=MIN_BAND, below=MAX_BAND)
    integer(band_nodes, key="band_nodes", minimum=0)
    robots = eventual.robots
    if eventual.status != "proved" or eventual.bound is None:
        return CutBalanceCertificate(
            robots, "not-proved", None, _Q(0), (), "the eventual bound is not proved", line
        )
    top = eventual.bound
    d = float(force.distance_exact)
    cells: list[Cell] = []
    r_hi = top
    tries = 0
    first = ratio  # the widest cell worth trying: the last one proved (lower cells are harder)
    lp = True
    # phases: the default windows, narrower ones (min_width below the default or max_windows
    # above the largest count), exhaustion
    coarse = max(WINDOW_WIDTH, min_width) * d
    fine_counts = (*windows, max_windows)  # _widths drops the repeats
    finer_exists = min_width < WINDOW_WIDTH or max_windows > max(windows)
    phases = ["coarse", "fine"] if finer_exists else ["coarse"]
    if enumerate_nodes > 0:
        phases.append("enumerate")
    phase = 0
    banded = not line and band > 0 and band_nodes > 0
    h = short_rational(band * d, up=False, digits=4) if banded else _Q(0)
    while tries < max_cells:
        step = first
        proved: Cell | None = None
        while step >= min_ratio and proved is None and tries < max_cells:
            r_lo = short_rational(float(r_hi) / step, up=False, digits=6)
            widths = default = _widths(float(r_hi), windows, coarse)
            if phases[phase] == "fine":  # only the widths the default windows did not try
                finer = _widths(float(r_hi), fine_counts, min_width * d)
                # at least 1% narrower than the default ones (a hair narrower proves no more)
                widest = _width(default[-1]) * _Q(99, 100)
                widths = [w for w in finer if _width(w) <= widest]
            enumerating = phases[phase] == "enumerate"
            for w in widths[:1] if enumerating else widths:
                tries += 1
                shape = CellShape(r_lo, r_hi, _width(w))
                if enumerating:
                    got = enumerate_cell(force, robots, shape, line=line, max_nodes=enumerate_nodes)
                    if got.status == "empty":
                        proved = EnumeratedCell(r_lo, r_hi, shape.width, got.nodes)
                    elif banded:
                        got = enumerate_banded(force, robots, shape, h, max_nodes=band_nodes)
                        if got.status == "empty":
                            proved = BandedCell(r_lo, r_hi, shape.width, h, got.nodes)
                        elif got.status == "budget":
                            banded = False  # too many points: lower cells have no fewer
                else:
                    kinds = _kinds(shape.windows, lp=lp)
                    proved = prove_cell(force, robots, shape, line=line, kinds=kinds)
                if proved is not None or tries >= max_cells:
                    break
            if proved is None:
                step = math.sqrt(step)
        if proved is None:
            phase += 1
            if phase == len(phases):
                break
            if phases[phase] == "enumerate":
                first = min(first, math.sqrt(ratio))
            continue
        if isinstance(proved, CellCertificate) and proved.gram and proved.gram[0]:
            lp = False  # the linear programme no longer suffices
        first = step
        cells.append(proved)
        r_hi = proved.r_lo
    if not cells:
        why = "no cell below the eventual bound could be proved"
        return CutBalanceCertificate(robots, "not-proved", None, top, (), why, line)
    cells.reverse()
    return CutBalanceCertificate(robots, "proved", cells[0].r_lo, top, tuple(cells), line=line)
