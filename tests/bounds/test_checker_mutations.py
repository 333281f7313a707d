"""The exact checker's soundness path: every condition it decides is needed.

For each condition of :func:`fuzzynsb.bounds.check.check_certificate` (one helper each, see
that module's docstring) there is a forged certificate, built here by hand from rational
numbers, that violates that condition and no other. The real checker must reject it; the
checker with that helper replaced by ``return True`` (a "mutant") must accept it. The second
half proves the forgery really isolates the condition, so that disabling the condition in the
code makes the first half fail.

Two conditions are implied by others (``docs/certificate.rst``): (ii) by (i) when
:math:`\\alpha \\le 0`, and the closed-form inequality beyond saturation by (i) at
:math:`s = 2R_T`. Their forgeries are judged with the implying condition disabled as well, so
each still has a test that fails when it alone is removed.

The sympy re-check (:func:`fuzzynsb.bounds.recheck.recheck_certificate`) must reject every
forgery whose condition it also checks (all but the stated ``inward_speed``).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, replace
from fractions import Fraction as Q

import pytest

from fuzzynsb.bounds import check as check_module
from fuzzynsb.bounds.certificate import CertCell, RadiusCertificate, usable_pieces
from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.polynomial import round_up
from fuzzynsb.bounds.recheck import recheck_certificate
from fuzzynsb.fuzzy.design import Piece


@dataclass(frozen=True)
class Force:
    """An exact piecewise-linear force through the points ``(u_k, F_k)``."""

    pieces: tuple[Piece, ...]
    distance_exact: Q


def through(points: list[tuple[int, Q]], d: int = 10) -> Force:
    pcs = []
    for (u0, f0), (u1, f1) in itertools.pairwise(points):
        m = (f1 - f0) / (u1 - u0)
        pcs.append(Piece(Q(u0), Q(u1), m, f0 - m * u0, Q(0), Q(1)))
    return Force(tuple(pcs), Q(d))


#: The paper's design: F through (-10, -1), (-6, -0.6), ..., (50, 1), d = 10.
PAPER = through(
    [
        (-10, Q(-1)),
        (-6, Q(-3, 5)),
        (-3, Q(-3, 10)),
        (0, Q(0)),
        (10, Q(1, 5)),
        (25, Q(1, 2)),
        (50, Q(1)),
    ]
)
#: Not monotone: F rises to 2 at u = 10, falls to 0 at u = 20, saturates at 1 from u = 30.
DIP = through([(-10, Q(-1)), (0, Q(0)), (10, Q(2)), (20, Q(0)), (30, Q(1))])
#: Constant attraction F = 1.
CONST = through([(-10, Q(1)), (50, Q(1))])


def cell(r_lo: Q, r_hi: Q | None, alpha: Q, kappa: Q, robots: int) -> CertCell:
    return CertCell(r_lo, r_hi, alpha, kappa, (robots - 1) * alpha + robots * kappa)


def cert(cells: tuple[CertCell, ...], robots: int, dim: int = 2) -> RadiusCertificate:
    """A certificate claiming ``cells``, with its summary fields consistent."""
    start = cells[0].r_lo
    return RadiusCertificate(
        status="proved",
        bound=round_up(start),
        bound_exact=start,
        theorem="forged",
        reason="forged",
        robots=robots,
        dim=dim,
        cells=cells,
        tail_from=cells[-1].r_lo,
        inward_speed=min(c.margin for c in cells),
    )


@pytest.fixture(scope="module")
def paper30() -> RadiusCertificate:
    c = certify_radius(PAPER, robots=30)
    assert c.status == "proved" and c.checked
    return c


# --------------------------------------------------------------------------- genuine ones

#: DIP, N = 2: the tail [16, oo) with alpha = -11/10, kappa = 57/100, margin 1/25. By hand:
#: (i) F(s-10) + 11/10 - 57 s/1600 > 0 on [0, 32] (piecewise linear: check the corners
#: s = 0, 10, 20, 30, 32: 1/10, .74, 2.39, .03, .16); (iii) F >= 1/5 > 1/25 for s >= 32.
DIP_TAIL = cell(Q(16), None, Q(-11, 10), Q(57, 100), 2)


def test_genuine_certificates_are_accepted(paper30: RadiusCertificate) -> None:
    assert check_certificate(paper30, PAPER)
    assert recheck_certificate(paper30, PAPER).status == "holds"
    dip = cert((DIP_TAIL,), robots=2)
    assert check_certificate(dip, DIP)
    assert recheck_certificate(dip, DIP).status == "holds"


# --------------------------------------------------------------------------- the forgeries


def _cover_forgery(kind: str) -> Callable[[RadiusCertificate], tuple[RadiusCertificate, Force]]:
    def build(c: RadiusCertificate) -> tuple[RadiusCertificate, Force]:
        (tail,) = c.cells
        r0 = tail.r_lo
        if kind == "gap":  # [R0, R0 + 1], then [R0 + 2, oo): [R0 + 1, R0 + 2] is not covered
            cells = (replace(tail, r_hi=r0 + 1), replace(tail, r_lo=r0 + 2))
            return replace(c, cells=cells, tail_from=r0 + 2), PAPER
        if kind == "bounded":  # the last cell made bounded: nothing above R0 + 1
            return replace(c, cells=(replace(tail, r_hi=r0 + 1),)), PAPER
        if kind == "empty":  # an empty cell [R0, R0] before the tail
            return replace(c, cells=(replace(tail, r_hi=r0), tail)), PAPER
        if kind == "lower":  # the claimed radius lowered below where the cover starts
            return replace(c, bound_exact=r0 / 2, bound=round_up(r0 / 2)), PAPER
        if kind == "round":  # the float bound below the exact one
            return replace(c, bound=float(r0) * 0.9), PAPER
        if kind == "tail":  # tail_from moved
            return replace(c, tail_from=r0 + 1), PAPER
        if kind == "speed":  # a faster inward speed than the margins give
            return replace(c, inward_speed=2 * tail.margin), PAPER
        if kind == "margin":  # a stated margin that is not (N-1) alpha + N kappa
            big = 2 * tail.margin
            return replace(c, cells=(replace(tail, margin=big),), inward_speed=big), PAPER
        raise AssertionError(kind)

    return build


def _line_forgery(kind: str) -> Callable[[RadiusCertificate], tuple[RadiusCertificate, Force]]:
    def build(_: RadiusCertificate) -> tuple[RadiusCertificate, Force]:
        if kind == "iv":  # alpha = -2 < min F, kappa = 0: (i)-(iii) hold, mu = -58 < 0
            return cert((cell(Q(20), None, Q(-2), Q(0), 30),), robots=30), PAPER
        if kind == "signs":  # dimension 1 (no (ii)): alpha = 1/2 > 0 under F = 1
            return cert((cell(Q(20), None, Q(1, 2), Q(0), 2),), robots=2, dim=1), CONST
        if kind == "ii":  # the same line in dimension 2: (ii) fails at s = 0 (-2 R alpha < 0)
            return cert((cell(Q(20), None, Q(1, 2), Q(0), 2),), robots=2), CONST
        if kind == "i":  # DIP's tail line made steeper: (i) fails at s = 30 only
            return cert((replace(DIP_TAIL, kappa=Q(59, 100), margin=Q(2, 25)),), robots=2), DIP
        if kind == "iii-cell":  # [10, 16] with kappa = 3/5: (iii) fails at s = 30 (F = 0)
            low = cell(Q(10), Q(16), Q(-11, 10), Q(3, 5), 2)
            return cert((low, DIP_TAIL), robots=2), DIP
        if kind == "iii-tail":  # the same line for the whole tail [10, oo)
            return cert((cell(Q(10), None, Q(-11, 10), Q(3, 5), 2),), robots=2), DIP
        if kind == "saturated":  # dimension 1, R = 40: F = 1 for s >= 60, 1 - alpha - 2 kappa < 0
            return cert((cell(Q(40), None, Q(-1, 2), Q(1), 2),), robots=2, dim=1), PAPER
        raise AssertionError(kind)

    return build


#: condition -> (the helper that decides it, helpers it is implied by, forgery, re-checked)
CASES: dict[
    str, tuple[str, tuple[str, ...], Callable[..., tuple[RadiusCertificate, Force]], bool]
] = {
    "contiguous cover": ("_contiguous", (), _cover_forgery("gap"), True),
    "unbounded last cell": ("_last_unbounded", (), _cover_forgery("bounded"), True),
    "non-empty cells": ("_cells_nonempty", (), _cover_forgery("empty"), True),
    "cover starts at bound_exact": ("_starts_at_bound", (), _cover_forgery("lower"), True),
    "bound rounds up": ("_bound_rounds_up", (), _cover_forgery("round"), True),
    "tail_from": ("_tail_from_matches", (), _cover_forgery("tail"), True),
    "inward_speed": ("_speed_matches", (), _cover_forgery("speed"), False),
    "stated margin": ("_margin_stated", (), _cover_forgery("margin"), True),
    "signs of the line": ("_line_signs", (), _line_forgery("signs"), True),
    "(i)": ("_ineq_i", (), _line_forgery("i"), True),
    "(ii)": ("_ineq_ii", ("_line_signs",), _line_forgery("ii"), True),
    "(iii) bounded cell": ("_ineq_iii_cell", (), _line_forgery("iii-cell"), True),
    "(iii) tail cell": ("_ineq_iii_tail", (), _line_forgery("iii-tail"), True),
    "(iii) beyond saturation": ("_ineq_saturated", ("_ineq_i",), _line_forgery("saturated"), True),
    "(iv)": ("_ineq_iv", (), _line_forgery("iv"), True),
}


def _disable(monkeypatch: pytest.MonkeyPatch, names: tuple[str, ...]) -> None:
    for name in names:
        assert callable(getattr(check_module, name))
        monkeypatch.setattr(check_module, name, lambda *args, **kwargs: True)


@pytest.mark.parametrize("condition", list(CASES))
def test_checker_rejects_the_forgery(
    condition: str, paper30: RadiusCertificate, monkeypatch: pytest.MonkeyPatch
) -> None:
    _, implied_by, forge, _ = CASES[condition]
    forged, force = forge(paper30)
    _disable(monkeypatch, implied_by)
    assert not check_certificate(forged, force)


@pytest.mark.parametrize("condition", list(CASES))
def test_mutant_without_the_condition_accepts_it(
    condition: str, paper30: RadiusCertificate, monkeypatch: pytest.MonkeyPatch
) -> None:
    helper, implied_by, forge, _ = CASES[condition]
    forged, force = forge(paper30)
    _disable(monkeypatch, (helper, *implied_by))
    assert check_certificate(forged, force)


@pytest.mark.parametrize("condition", [k for k, v in CASES.items() if v[3]])
def test_sympy_recheck_rejects_the_forgery(condition: str, paper30: RadiusCertificate) -> None:
    forged, force = CASES[condition][2](paper30)
    res = recheck_certificate(forged, force)
    assert res.status == "fails" and res.failures


def test_implied_conditions_are_implied(paper30: RadiusCertificate) -> None:
    """Without the implying condition disabled, the real checker already rejects these."""
    for condition in ("(ii)", "(iii) beyond saturation"):
        forged, force = CASES[condition][2](paper30)
        assert not check_certificate(forged, force)


# --------------------------------------------------------------------------- continuity of F


def _with_jump(force: Force, k: int, jump: Q) -> Force:
    """``force`` with piece ``k`` shifted up by ``jump``: F jumps where it meets its neighbours."""
    pcs = list(force.pieces)
    pc = pcs[k]
    pcs[k] = Piece(pc.lo, pc.hi, pc.p, pc.q + jump * pc.s, pc.r, pc.s)
    return Force(tuple(pcs), force.distance_exact)


def test_discontinuous_force_is_not_certified(paper30: RadiusCertificate) -> None:
    # a jump upwards at u = 25 only helps every inequality, yet the proof needs F continuous
    jumpy = _with_jump(PAPER, 5, Q(1, 10))
    reason = usable_pieces(jumpy)
    assert isinstance(reason, str) and "continuous" in reason and "u = 25" in reason
    res = certify_radius(jumpy, robots=30)
    assert res.status == "not-proved" and "continuous" in res.reason and not res.checked
    assert not check_certificate(paper30, jumpy)
    rc = recheck_certificate(paper30, jumpy)
    assert rc.status == "fails" and "continuous" in " ".join(rc.failures)
    # the same pieces without the jump are fine
    assert usable_pieces(_with_jump(PAPER, 5, Q(0))) == (PAPER.pieces, Q(10))


class _Constant:
    """F = 1 on [-10, 50] (attraction at every distance), d = 10."""

    distance_exact = Q(10)
    pieces = (Piece(Q(-10), Q(50), Q(0), Q(1), Q(0), Q(1)),)


def test_a_line_with_alpha_zero_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    """The theorem needs alpha < 0 strictly. On a line, with F = 1, the line alpha = 0,
    kappa = 1/4 meets (i), (iii) and (iv); only the sign condition refuses it, so the mutation
    ``<`` to ``<=`` in ``_line_signs`` is caught here (the mutant accepts the forgery)."""
    kappa = Q(1, 4)
    cell = CertCell(Q(30), None, Q(0), kappa, 2 * kappa)  # margin (N-1) 0 + N kappa, N = 2
    cert = RadiusCertificate("proved", 30.0, Q(30), "", "", 2, 1, (cell,), Q(30))
    assert not check_certificate(cert, _Constant())
    assert check_module.explain_certificate(cert, _Constant()) == (
        "cell 0 [30, inf]: line signs: alpha < 0 <= kappa",
    )
    ok = replace(cell, alpha=Q(-1, 10**6), margin=Q(-1, 10**6) + 2 * kappa)
    assert check_certificate(replace(cert, cells=(ok,)), _Constant())  # alpha < 0: accepted
    monkeypatch.setattr(check_module, "_line_signs", lambda c: c.alpha <= 0 <= c.kappa)
    assert check_certificate(cert, _Constant())  # the mutant lets the forgery through


def test_negated_pieces_are_refused_by_every_checker() -> None:
    """The same F with negated numerators and denominators: every checker refuses the force."""
    from fuzzynsb.bounds.eventual import explain_eventual
    from fuzzynsb.bounds.eventual_search import certify_eventual

    good = _Constant()
    cell = CertCell(Q(30), None, Q(-1, 10**6), Q(1, 4), Q(-1, 10**6) + Q(1, 2))
    cert = RadiusCertificate("proved", 30.0, Q(30), "", "", 2, 1, (cell,), Q(30))
    assert check_certificate(cert, good)

    class Negated:
        distance_exact = Q(10)
        pieces = (Piece(Q(-10), Q(50), Q(0), Q(-1), Q(0), Q(-1)),)

    assert isinstance(usable_pieces(Negated()), str)
    assert check_module.explain_certificate(cert, Negated())[0].startswith("force:")
    ev = certify_eventual(good, cert)
    assert ev.status == "proved" and explain_eventual(ev, good, cert) == ()
    assert explain_eventual(ev, Negated(), cert) == ("force",)
