r"""Independent exact check of a farthest-robot certificate (:func:`check_certificate`).

This path shares no code with the search of :mod:`fuzzynsb.bounds.farthest` except the
validation of the pieces (:func:`fuzzynsb.bounds.certificate.usable_pieces`): it works in the
variable :math:`u = s - d` directly on ``force.pieces`` and decides polynomial positivity with
Sturm sequences (:func:`fuzzynsb.bounds.polynomial.sturm_positive`), while the search found
the lines in floating point and accepted them with Bernstein subdivision in the variable
:math:`s`.

Each condition of the theorem (``docs/certificate.rst``) is decided by one helper, so a test
can disable any one of them and see a forged certificate get through:

* the cover: it starts at ``bound_exact`` (:func:`_starts_at_bound`), ``bound`` rounds it up
  (:func:`_bound_rounds_up`), cells are non-empty (:func:`_cells_nonempty`) and contiguous
  (:func:`_contiguous`), the last one is unbounded (:func:`_last_unbounded`) and starts at
  ``tail_from`` (:func:`_tail_from_matches`), ``inward_speed`` is the least margin
  (:func:`_speed_matches`);
* per cell: :math:`\alpha < 0 \le \kappa` (:func:`_line_signs`), the stated margin is
  :math:`(N-1)\alpha + N\kappa` (:func:`_margin_stated`) and positive, inequality (iv)
  (:func:`_ineq_iv`);
* per cell and piece of :math:`F`: inequalities (i) (:func:`_ineq_i`) and (ii)
  (:func:`_ineq_ii`) on :math:`0 \le s \le 2R_a`, (iii) on :math:`[2R_a, 2R_b]` for a bounded
  cell (:func:`_ineq_iii_cell`), on :math:`s \ge 2R_T` over the pieces for the tail cell
  (:func:`_ineq_iii_tail`) and beyond saturation, where :math:`F` is constant
  (:func:`_ineq_saturated`).

Two of these are implied by the others and serve as a second line of defence: (ii) follows
from (i) when :math:`\alpha \le 0` (the affine function :math:`t \mapsto \ell_R(t) - t g(s)`
is negative at :math:`t = 0` and at :math:`t = s`, hence between), and the closed-form
inequality beyond saturation is (i) or (iii) at the end of the last piece.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from fractions import Fraction

from fuzzynsb.bounds.certificate import (
    CertCell,
    ExactForce,
    PieceLike,
    RadiusCertificate,
    piece_value,
    usable_pieces,
)
from fuzzynsb.bounds.polynomial import Poly, poly_mul, poly_sub, poly_trim, sturm_positive

__all__ = ["check_certificate", "explain_certificate"]

#: One piece of :math:`F` in the variable ``u``: ``(lo, hi, num, den)``, ``hi`` ``None`` for
#: the constant extension beyond the universe.
_UPiece = tuple[Fraction, Fraction | None, Poly, Poly]


# --------------------------------------------------------------------------- the cover


def _starts_at_bound(cert: RadiusCertificate) -> bool:
    """The first cell starts at ``bound_exact > 0``."""
    first = cert.cells[0].r_lo
    return cert.bound_exact is not None and first == cert.bound_exact and first > 0


def _bound_rounds_up(cert: RadiusCertificate) -> bool:
    """The float ``bound`` is not below the exact one."""
    return (
        cert.bound is not None
        and cert.bound_exact is not None
        and Fraction(cert.bound) >= cert.bound_exact
    )


def _cells_nonempty(cells: Sequence[CertCell]) -> bool:
    """Every bounded cell has ``r_lo < r_hi``."""
    return all(c.r_hi is None or c.r_lo < c.r_hi for c in cells)


def _contiguous(cells: Sequence[CertCell]) -> bool:
    """Each cell ends where the next one starts (no gap, no overlap, no inner unbounded cell)."""
    return all(c1.r_hi is not None and c1.r_hi == c2.r_lo for c1, c2 in itertools.pairwise(cells))


def _last_unbounded(cells: Sequence[CertCell]) -> bool:
    """The last cell is :math:`[R_T, \\infty)`."""
    return cells[-1].r_hi is None


def _tail_from_matches(cert: RadiusCertificate) -> bool:
    """``tail_from`` is where the last cell starts."""
    return cert.tail_from == cert.cells[-1].r_lo


def _speed_matches(cert: RadiusCertificate) -> bool:
    """``inward_speed``, when stated, is the least margin."""
    return cert.inward_speed is None or cert.inward_speed == min(c.margin for c in cert.cells)


# --------------------------------------------------------------------------- one cell's line


def _line_signs(cell: CertCell) -> bool:
    """:math:`\\alpha < 0 \\le \\kappa`."""
    return cell.alpha < 0 <= cell.kappa


def _margin_stated(cell: CertCell, robots: int) -> bool:
    """The stated margin is :math:`(N-1)\\alpha + N\\kappa`."""
    return cell.margin == (robots - 1) * cell.alpha + robots * cell.kappa


def _ineq_iv(cell: CertCell, robots: int) -> bool:
    """(iv): :math:`\\mu = (N-1)\\alpha + N\\kappa > 0`."""
    return (robots - 1) * cell.alpha + robots * cell.kappa > 0


# --------------------------------------------------------------------------- inequalities


def _minus(num: Poly, den: Poly, extra: Poly) -> Poly:
    """``num - extra * den``: :math:`(F - e) \\cdot den` for :math:`F = num/den`."""
    return poly_sub(num, poly_mul(extra, den))


def _ineq_i(num: Poly, den: Poly, lo: Fraction, hi: Fraction, cell: CertCell, d: Fraction) -> bool:
    """(i): :math:`F - \\alpha - \\kappa (u + d)/R_a > 0` for ``u`` in ``[lo, hi]``."""
    ra, al, ka = cell.r_lo, cell.alpha, cell.kappa
    return sturm_positive(_minus(num, den, poly_trim((al + ka * d / ra, ka / ra))), lo, hi)


def _ineq_ii(num: Poly, den: Poly, lo: Fraction, hi: Fraction, cell: CertCell, d: Fraction) -> bool:
    """(ii): :math:`(u + d) F - 2R_a\\alpha - \\kappa (u + d)^2/R_a > 0` on ``[lo, hi]``."""
    ra, al, ka = cell.r_lo, cell.alpha, cell.kappa
    extra = poly_trim((2 * ra * al + ka * d * d / ra, 2 * ka * d / ra, ka / ra))
    shift = poly_trim((d, Fraction(1)))
    return sturm_positive(poly_sub(poly_mul(shift, num), poly_mul(extra, den)), lo, hi)


def _iii(num: Poly, den: Poly, lo: Fraction, hi: Fraction, cell: CertCell) -> bool:
    """:math:`F - \\alpha - 2\\kappa > 0` on ``[lo, hi]``."""
    return sturm_positive(_minus(num, den, (cell.alpha + 2 * cell.kappa,)), lo, hi)


def _ineq_iii_cell(num: Poly, den: Poly, lo: Fraction, hi: Fraction, cell: CertCell) -> bool:
    """(iii) of a bounded cell, for ``u`` in ``[lo, hi]`` within :math:`[2R_a, 2R_b] - d`."""
    return _iii(num, den, lo, hi, cell)


def _ineq_iii_tail(num: Poly, den: Poly, lo: Fraction, hi: Fraction, cell: CertCell) -> bool:
    """(iii) of the tail cell on one bounded piece, ``u`` in ``[lo, hi]``, ``u >= 2R_T - d``."""
    return _iii(num, den, lo, hi, cell)


def _ineq_saturated(f_hi: Fraction, cell: CertCell) -> bool:
    """(iii) of the tail cell beyond saturation, where :math:`F = F(\\beta_b)`: closed form."""
    return f_hi - cell.alpha - 2 * cell.kappa > 0


def _upieces(pieces: Sequence[PieceLike], d: Fraction) -> tuple[list[_UPiece], Fraction]:
    """Pieces of :math:`F(u)` for :math:`u \\ge -d`: constant below, the pieces, constant above."""
    u_lo, u_hi = pieces[0].lo, pieces[-1].hi
    f_lo, f_hi = piece_value(pieces[0], u_lo), piece_value(pieces[-1], u_hi)
    one = Fraction(1)
    out: list[_UPiece] = []
    if -d < u_lo:
        out.append((-d, u_lo, (f_lo,), (one,)))
    for pc in pieces:
        if pc.hi > -d:
            out.append((max(pc.lo, -d), pc.hi, poly_trim((pc.q, pc.p)), poly_trim((pc.s, pc.r))))
    out.append((max(u_hi, -d), None, (f_hi,), (one,)))
    return out, f_hi


def _cell_failure(
    cell: CertCell, upieces: Sequence[_UPiece], f_hi: Fraction, d: Fraction, robots: int, dim: int
) -> str | None:
    """The first condition on one cell's line that fails, piece by piece (``None``: none)."""
    if not _line_signs(cell):
        return "line signs: alpha < 0 <= kappa"
    if not _margin_stated(cell, robots):
        return "margin: the stated margin is not (N-1) alpha + N kappa"
    if not _ineq_iv(cell, robots):
        return "(iv): (N-1) alpha + N kappa > 0"
    top_i = 2 * cell.r_lo - d  # (i), (ii) for u in [-d, 2 R_a - d]
    for lo, hi, num, den in upieces:
        top = top_i if hi is None else min(hi, top_i)
        where = f"u in [{lo}, {top}]"
        if lo <= top:
            if not _ineq_i(num, den, lo, top, cell, d):
                return f"(i): F - alpha - kappa s / R_a > 0 for {where}"
            if dim >= 2 and not _ineq_ii(num, den, lo, top, cell, d):
                return f"(ii): s F - 2 R_a alpha - kappa s^2 / R_a > 0 for {where}"
        lo3 = max(lo, top_i)
        if cell.r_hi is not None:
            hi3 = 2 * cell.r_hi - d if hi is None else min(hi, 2 * cell.r_hi - d)
            if lo3 <= hi3 and not _ineq_iii_cell(num, den, lo3, hi3, cell):
                return f"(iii): F - alpha - 2 kappa > 0 for u in [{lo3}, {hi3}]"
        elif hi is None:
            if not _ineq_saturated(f_hi, cell):
                return "(iii): F - alpha - 2 kappa > 0 beyond saturation"
        elif lo3 <= hi and not _ineq_iii_tail(num, den, lo3, hi, cell):
            return f"(iii): F - alpha - 2 kappa > 0 for u in [{lo3}, {hi}]"
    return None


def explain_certificate(cert: RadiusCertificate, force: ExactForce) -> tuple[str, ...]:
    """The conditions ``cert`` fails, in the order of the theorem (empty: it proves its bound).

    The same conditions as :func:`check_certificate` (which is ``not explain_certificate``):
    the status, the force (:func:`~fuzzynsb.bounds.certificate.usable_pieces`), the cover, and
    per cell the first failed inequality, named with its cell and range of ``u``.
    """
    if cert.status != "proved":
        return ("status: not proved",)
    if not cert.cells or cert.bound_exact is None:
        return ("cover: no cells or no bound",)
    n, dim = cert.robots, cert.dim
    if n < 2 or dim < 1:
        return ("size: N >= 2 and dim >= 1",)
    usable = usable_pieces(force)
    if isinstance(usable, str):
        return (f"force: {usable}",)
    pieces, d = usable
    cells = cert.cells
    cover = (
        ("cover: the first cell starts at bound_exact > 0", _starts_at_bound(cert)),
        ("cover: bound >= bound_exact", _bound_rounds_up(cert)),
        ("cover: every bounded cell has r_lo < r_hi", _cells_nonempty(cells)),
        ("cover: each cell ends where the next starts", _contiguous(cells)),
        ("cover: the last cell is unbounded", _last_unbounded(cells)),
        ("cover: tail_from is where the last cell starts", _tail_from_matches(cert)),
        ("cover: inward_speed is the least margin", _speed_matches(cert)),
    )
    bad = tuple(name for name, ok in cover if not ok)
    if bad:
        return bad
    upieces, f_hi = _upieces(pieces, d)
    out = []
    for k, c in enumerate(cells):
        failed = _cell_failure(c, upieces, f_hi, d, n, dim)
        if failed is not None:
            hi = "inf" if c.r_hi is None else str(c.r_hi)
            out.append(f"cell {k} [{c.r_lo}, {hi}]: {failed}")
    return tuple(out)


def check_certificate(cert: RadiusCertificate, force: ExactForce) -> bool:
    r"""Re-check every condition of ``cert`` in exact rational arithmetic.

    Checks: the pieces are usable (:func:`fuzzynsb.bounds.certificate.usable_pieces`:
    contiguous, continuous, positive denominators); the cells cover :math:`[R^*, \infty)`
    contiguously starting at ``bound_exact`` with the last one unbounded and starting at
    ``tail_from``; ``bound >= bound_exact``; for each cell :math:`\alpha < 0 \le \kappa`,
    margin :math:`= (N-1)\alpha + N\kappa > 0`, and inequalities (i)-(iii) of
    :mod:`fuzzynsb.bounds.certificate` on every piece (see the module docstring for the
    helper that decides each).

    Returns
    -------
    bool
        ``True`` only if everything holds (``False`` for a not-proved certificate).

    Examples
    --------
    >>> from fuzzynsb.bounds.certificate import CertCell
    >>> from fuzzynsb.fuzzy.design import Piece
    >>> Q = Fraction
    >>> class Lin:  # F(u) = u/10 on [-10, 0], u/50 on [0, 50]
    ...     distance_exact = Q(10)
    ...     pieces = (Piece(Q(-10), Q(0), Q(1, 10), Q(0), Q(0), Q(1)),
    ...               Piece(Q(0), Q(50), Q(1, 50), Q(0), Q(0), Q(1)))
    >>> cell = CertCell(Q(30), None, Q(-11, 10), Q(1), 9 * Q(-11, 10) + 10)
    >>> cert = RadiusCertificate("proved", 30.0, Q(30), "", "", 10, 2, (cell,), Q(30))
    >>> check_certificate(cert, Lin())
    True
    """
    return not explain_certificate(cert, force)
