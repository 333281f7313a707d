"""Tests of the eventual radius (:mod:`fuzzynsb.bounds.eventual`).

Independent checks: the minorant and the W-step inequality sampled densely with the design's
own float evaluator; Phi evaluated in exact rationals inside each cell; swarms integrated with
a plain Euler loop written here (not the package's) end inside the bound; and forged
certificates, each breaking one condition, are rejected naming that condition.
"""

from __future__ import annotations

import dataclasses
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from fuzzynsb.bounds.eventual import (
    CONDITIONS,
    EventualCertificate,
    SPart,
    check_eventual,
    explain_eventual,
)
from fuzzynsb.bounds.eventual_search import certify_eventual
from fuzzynsb.bounds.farthest import RadiusCertificate, certify_radius
from fuzzynsb.fuzzy.design import Design, load_design
from tests.reference import euler, radius

#: Every test here builds or reads certificates of real searches (module fixtures): not in the
#: quick subset (``-m "not slow"``).
pytestmark = pytest.mark.slow

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def nf2() -> Design:
    return load_design(EXAMPLES / "nf2.yaml")


@pytest.fixture(scope="module")
def paper10(paper: Design) -> tuple[RadiusCertificate, EventualCertificate]:
    start = certify_radius(paper, robots=10)
    return start, certify_eventual(paper, start)


@pytest.fixture(scope="module")
def nf2_10(nf2: Design) -> tuple[RadiusCertificate, EventualCertificate]:
    start = certify_radius(nf2, robots=10)
    return start, certify_eventual(nf2, start)


# --------------------------------------------------------------------------- results


@pytest.mark.slow
def test_paper_is_proved_below_the_all_time_bound(
    paper10: tuple[RadiusCertificate, EventualCertificate], paper: Design
) -> None:
    start, cert = paper10
    assert start.status == "proved" and start.bound_exact is not None
    assert cert.status == "proved" and cert.bound is not None
    assert cert.bound < start.bound_exact
    assert check_eventual(cert, paper, start)
    assert explain_eventual(cert, paper, start) == ()
    d = cert.summary()
    assert d["status"] == "proved" and d["bound"] == float(cert.bound)
    assert d["assumptions"] and isinstance(d["theorem"], str)


def test_not_proved_without_a_start(paper: Design) -> None:
    start = certify_radius(paper, robots=10)
    broken = dataclasses.replace(start, status="not-proved", bound_exact=None, bound=None)
    cert = certify_eventual(paper, broken)
    assert cert.status == "not-proved" and cert.bound is None and "R*" in cert.reason


@pytest.mark.slow
def test_minorant_and_w_step_hold_on_dense_samples(
    paper10: tuple[RadiusCertificate, EventualCertificate], paper: Design
) -> None:
    _, cert = paper10
    d = float(paper.distance)
    rng = np.random.default_rng(0)
    for st in cert.stages:
        s = np.linspace(0.0, float(st.w.span), 20001)
        lhs = s * np.asarray(paper.force(s - d), dtype=float)
        assert np.all(lhs >= float(st.w.a) * s * s - float(st.w.b) - 1e-9)
        for cell in st.cells:
            rb = float(cell.r_hi)
            s = rng.uniform(1e-9, 2 * rb, 20000)
            t = s * s / (2 * rb) + rng.uniform(0, 1, s.size) * (s - s * s / (2 * rb))
            h = t * np.asarray(paper.force(s - d), dtype=float) / s
            al, ka, la, c = (float(x) for x in (cell.alpha, cell.kappa, cell.lam, cell.c))
            assert np.all(h >= al + ka * t - la * (c - t) ** 2 - 1e-9)
            # Phi > 0 inside the cell, in exact rationals
            for k in range(11):
                r = cell.r_lo + (cell.r_hi - cell.r_lo) * Fraction(k, 10)
                assert cell.phi(cert.robots, st.w.w_bound, r) > 0


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_converged_swarms_end_inside_the_bound(
    paper10: tuple[RadiusCertificate, EventualCertificate], paper: Design, dim: int
) -> None:
    _, cert = paper10
    assert cert.bound is not None
    rng = np.random.default_rng(dim)
    n = cert.robots
    starts = [rng.uniform(-60, 60, (n, dim))]
    line = np.zeros((n, dim))
    line[:, 0] = np.linspace(-40, 40, n)
    starts.append(line)
    two = np.zeros((n, dim))
    two[: n // 2, 0] = -25 + rng.normal(0, 0.5, n // 2)
    two[n // 2 :, 0] = 25 + rng.normal(0, 0.5, n - n // 2)
    starts.append(two)
    for p0 in starts:
        p, converged = euler(paper, p0, dt=0.5, steps=20000)
        assert converged
        assert radius(p) <= float(cert.bound)


# --------------------------------------------------------------------------- forged certificates


def _replace_cell(cert: EventualCertificate, k: int, j: int, **kw: object) -> EventualCertificate:
    stages = list(cert.stages)
    cells = list(stages[k].cells)
    cells[j] = dataclasses.replace(cells[j], **kw)  # type: ignore[arg-type]
    stages[k] = dataclasses.replace(stages[k], cells=tuple(cells))
    return dataclasses.replace(cert, stages=tuple(stages))


def _replace_w(cert: EventualCertificate, k: int, **kw: object) -> EventualCertificate:
    stages = list(cert.stages)
    stages[k] = dataclasses.replace(stages[k], w=dataclasses.replace(stages[k].w, **kw))  # type: ignore[arg-type]
    return dataclasses.replace(cert, stages=tuple(stages))


def _forgeries(
    cert: EventualCertificate, start: RadiusCertificate, design: Design
) -> dict[str, tuple[EventualCertificate, RadiusCertificate, bool]]:
    """For each condition: a forged certificate, its start, and whether that condition is
    the *only* one it breaks (then the checker without it would accept the forgery)."""
    st0 = cert.stages[0]
    w = st0.w
    cell = st0.cells[len(st0.cells) // 2]
    j = st0.cells.index(cell)
    out: dict[str, tuple[EventualCertificate, RadiusCertificate, bool]] = {}
    assert start.bound_exact is not None
    out["start"] = (cert, dataclasses.replace(start, bound_exact=start.bound_exact + 1), True)
    out["w-span"] = (_replace_w(cert, 0, span=w.span / 2), start, True)
    out["w-sign"] = (_replace_w(cert, 0, a=Fraction(0)), start, True)
    out["w-bound"] = (_replace_w(cert, 0, w_bound=w.w_bound - 1), start, True)
    half = w.b / 2
    out["w-poly"] = (
        _replace_w(cert, 0, b=half, w_bound=half * (cert.robots - 1) / (2 * w.a)),
        start,
        True,
    )
    cells = list(st0.cells)
    del cells[j]
    stages = (dataclasses.replace(st0, cells=tuple(cells)), *cert.stages[1:])
    out["cell-cover"] = (dataclasses.replace(cert, stages=stages), start, True)
    out["cell-shape"] = (_replace_cell(cert, 0, j, lam=-cell.lam - 1), start, True)
    # lowering alpha keeps the minorant true and lowers Phi at both ends of the cell
    lo = cell.phi(cert.robots, w.w_bound, cell.r_lo)
    hi = cell.phi(cert.robots, w.w_bound, cell.r_hi)
    n1 = cert.robots - 1
    small, big = ("phi-lo", "phi-hi") if lo < hi else ("phi-hi", "phi-lo")
    between = (min(lo, hi) + max(lo, hi)) / 2
    out[small] = (_replace_cell(cert, 0, j, alpha=cell.alpha - between / n1), start, True)
    out[big] = (
        _replace_cell(cert, 0, j, alpha=cell.alpha - 2 * max(lo, hi) / n1),
        start,
        False,
    )
    parts = list(cell.parts)
    mid = len(parts) // 2
    out["part-cover"] = (
        _replace_cell(cert, 0, j, parts=tuple(parts[:mid] + parts[mid + 1 :])),
        start,
        True,
    )
    # one part across a breakpoint of F
    seg_breaks = {pc.hi + design.distance_exact for pc in design.pieces or ()}
    k = next(i for i in range(len(parts) - 1) if parts[i].hi in seg_breaks)
    merged = SPart(parts[k].lo, parts[k + 1].hi, parts[k].kind)
    out["part-segment"] = (
        _replace_cell(cert, 0, j, parts=(*parts[:k], merged, *parts[k + 2 :])),
        start,
        True,
    )
    # a part relabelled with a case that does not hold there: only the case check fails
    relabel = None
    for i, part in enumerate(parts):
        for kind in ("left", "right", "vertex"):
            if kind == part.kind:
                continue
            forged = _replace_cell(
                cert,
                0,
                j,
                parts=(*parts[:i], SPart(part.lo, part.hi, kind), *parts[i + 1 :]),  # type: ignore[arg-type]
            )
            if explain_eventual(forged, design, start) == ("kind",):
                relabel = forged
                break
        if relabel is not None:
            break
    assert relabel is not None
    out["kind"] = (relabel, start, True)
    # raising alpha breaks the tightest of the end conditions first
    for name, shift in (("right-end", Fraction(1, 10**6)), ("left-end", Fraction(1))):
        forged = cert
        bump = shift
        while True:
            forged = _replace_cell(cert, 0, j, alpha=cell.alpha + bump)
            got = explain_eventual(forged, design, start)
            if name in got or bump > 100:
                break
            bump *= 2
        out[name] = (forged, start, False)
    bound = cert.bound
    assert bound is not None
    out["final-bound"] = (dataclasses.replace(cert, bound=bound / 2), start, True)
    if len(cert.stages) > 1:
        s1 = cert.stages[1]
        out["stage-chain"] = (
            dataclasses.replace(
                cert,
                stages=(cert.stages[0], dataclasses.replace(s1, r_from=s1.r_from + 1)),
            ),
            start,
            False,
        )
    return out


@pytest.fixture(scope="module")
def forgeries(
    nf2_10: tuple[RadiusCertificate, EventualCertificate], nf2: Design
) -> dict[str, tuple[EventualCertificate, RadiusCertificate, bool]]:
    start, cert = nf2_10
    assert cert.status == "proved" and len(cert.stages) > 1
    return _forgeries(cert, start, nf2)


@pytest.mark.slow
@pytest.mark.parametrize("condition", [c for c in CONDITIONS if c != "force"])
def test_each_condition_rejects_a_forgery(
    forgeries: dict[str, tuple[EventualCertificate, RadiusCertificate, bool]],
    nf2: Design,
    condition: str,
) -> None:
    """Disabling any one condition of the checker makes this test fail for it."""
    forged, start, only = forgeries[condition]
    got = explain_eventual(forged, nf2, start)
    assert condition in got
    assert not check_eventual(forged, nf2, start)
    if only:
        assert got == (condition,)


@pytest.mark.slow
def test_forged_parts_are_really_false(
    forgeries: dict[str, tuple[EventualCertificate, RadiusCertificate, bool]], nf2: Design
) -> None:
    """A forgery that breaks the minorant has a sampled point where the minorant fails."""
    forged, _, _ = forgeries["right-end"]
    d = float(nf2.distance)
    bad = False
    for cell in forged.stages[0].cells:
        rb = float(cell.r_hi)
        s = np.linspace(1e-6, 2 * rb, 20001)
        h = np.asarray(nf2.force(s - d), dtype=float)  # t = s: h = F(s - d)
        al, ka, la, c = (float(x) for x in (cell.alpha, cell.kappa, cell.lam, cell.c))
        bad |= bool(np.any(h < al + ka * s - la * (c - s) ** 2))
    assert bad


@pytest.mark.slow
def test_starts_from_the_v_bound_where_r_star_fails() -> None:
    """Weak attraction: R* is not proved, the V-based statement is, and the bootstrap improves on
    its sqrt(B) (the start must have a square strictly above B)."""
    from fuzzynsb.bounds.vbound import vdot_sum_sq_bound
    from fuzzynsb.fuzzy.design import build_design
    from fuzzynsb.fuzzy.rules import partition_spec

    weak = build_design(
        partition_spec([-10, -5, 0, 10, 80], [-1, -0.4, 0, 0.02, 0.08], distance=10)
    )
    assert certify_radius(weak, robots=10).status == "not-proved"
    vb = vdot_sum_sq_bound(weak, 10)
    assert vb.status == "proved" and vb.bound_sum_sq is not None
    cert = certify_eventual(weak, vb)
    assert cert.status == "proved" and cert.bound is not None and cert.start is not None
    assert cert.start**2 > vb.bound_sum_sq
    assert cert.bound < cert.start
    assert len(cert.stages) > 4  # the bootstrap keeps gaining here: more than four rounds
    assert check_eventual(cert, weak, vb)
    low = dataclasses.replace(cert, start=cert.start / 2)
    assert "start" in explain_eventual(low, weak, vb)
    other = dataclasses.replace(vb, robots=11)
    assert "start" in explain_eventual(cert, weak, other)


def test_cover_ends_and_empty_parts_are_rejected(
    nf2_10: tuple[RadiusCertificate, EventualCertificate], nf2: Design
) -> None:
    """The cover must reach both ends (a cell or part cut off at an end leaves a gap there
    that contiguity alone does not see), and a part must not be empty."""
    start, cert = nf2_10
    st0 = cert.stages[0]
    top = max(st0.cells, key=lambda c: c.r_hi)
    cells = tuple(c for c in st0.cells if c is not top)
    no_top = dataclasses.replace(
        cert, stages=(dataclasses.replace(st0, cells=cells), *cert.stages[1:])
    )
    assert explain_eventual(no_top, nf2, start) == ("cell-cover",)
    cell = st0.cells[0]
    j = 0
    parts = sorted(cell.parts, key=lambda p: p.lo)
    no_first = _replace_cell(cert, 0, j, parts=tuple(parts[1:]))
    assert explain_eventual(no_first, nf2, start) == ("part-cover",)
    empty = SPart(parts[1].lo, parts[1].lo, parts[1].kind)
    with_empty = _replace_cell(cert, 0, j, parts=(parts[0], empty, *parts[1:]))
    assert explain_eventual(with_empty, nf2, start) == ("part-cover",)


class _Negated:
    """The same F with every numerator and denominator negated: denominators negative."""

    def __init__(self, design: Design) -> None:
        assert design.pieces is not None
        self.distance_exact = design.distance_exact
        self.pieces = tuple(
            dataclasses.replace(pc, p=-pc.p, q=-pc.q, r=-pc.r, s=-pc.s) for pc in design.pieces
        )


def test_the_force_is_validated_before_any_inequality(
    paper10: tuple[RadiusCertificate, EventualCertificate], paper: Design
) -> None:
    """Negated pieces describe the same F but flip every inequality multiplied through by a
    denominator: the checker refuses the force itself, for the genuine certificate too."""
    from fuzzynsb.bounds.certificate import piece_value

    start, cert = paper10
    neg = _Negated(paper)
    assert paper.pieces is not None
    for a, b in zip(paper.pieces, neg.pieces, strict=True):  # the same function
        assert piece_value(a, (a.lo + a.hi) / 2) == piece_value(b, (b.lo + b.hi) / 2)
    assert explain_eventual(cert, neg, start) == ("force",)
    assert not check_eventual(cert, neg, start)


@pytest.mark.slow
def test_a_start_with_square_equal_to_b_is_refused(paper: Design) -> None:
    """The V-based start needs R0^2 > B strictly: a forgery with R0^2 = B is rejected (the
    mutation ``>`` to ``>=`` in ``_start_ok`` would accept it), R0^2 just above B is not."""
    from fuzzynsb.bounds.vbound import vdot_sum_sq_bound

    vb = vdot_sum_sq_bound(paper, 5)
    cert = certify_eventual(paper, vb)
    assert cert.status == "proved" and cert.start is not None
    assert explain_eventual(cert, paper, vb) == ()
    exact = dataclasses.replace(vb, bound_sum_sq=cert.start**2)
    assert explain_eventual(cert, paper, exact) == ("start",)
    below = dataclasses.replace(vb, bound_sum_sq=cert.start**2 - Fraction(1, 10**30))
    assert explain_eventual(cert, paper, below) == ()


def _interior_forgery(cert: EventualCertificate, design: Design) -> EventualCertificate | None:
    """Stage 0's W step with b lowered so that its polynomial dips below zero strictly inside
    one segment while staying positive at every segment end (``None`` if no such dip)."""
    from fuzzynsb.bounds.eventual import clip_segments, segments_in_s, w_poly
    from fuzzynsb.bounds.polynomial import poly_eval

    assert design.pieces is not None
    st = cert.stages[0]
    w = st.w
    parts = clip_segments(segments_in_s(design.pieces, design.distance_exact), w.span)
    inner, ends = None, []
    for lo, hi, sg in parts:
        if sg.den != (Fraction(1),):
            return None
        p = w_poly(sg, w.a, w.b)
        ends += [poly_eval(p, lo), poly_eval(p, hi)]
        if len(p) == 3 and p[2] > 0:  # convex quadratic: its vertex
            s = -p[1] / (2 * p[2])
            if lo < s < hi and (inner is None or poly_eval(p, s) < inner):
                inner = poly_eval(p, s)
    if inner is None or not inner < min(ends):
        return None
    b = w.b - inner - (min(ends) - inner) / 2  # the vertex now at -(gap/2), every end at >= gap/2
    if b <= 0:
        return None
    n = cert.robots
    forged_w = dataclasses.replace(w, b=b, w_bound=b * (n - 1) / (2 * w.a))
    return dataclasses.replace(cert, stages=(dataclasses.replace(st, w=forged_w), *cert.stages[1:]))


def test_the_w_step_needs_sturm_not_only_the_ends(
    paper10: tuple[RadiusCertificate, EventualCertificate],
    paper: Design,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A W step whose inequality fails strictly inside a segment, positive at every end: the
    checker rejects it (``w-poly``); a checker testing only the ends would accept it."""
    from fuzzynsb.bounds import eventual as eventual_module
    from fuzzynsb.bounds.polynomial import poly_eval

    start, cert = paper10
    forged = _interior_forgery(cert, paper)
    assert forged is not None
    assert explain_eventual(forged, paper, start) == ("w-poly",)

    class EndsOnly:
        @staticmethod
        def positive(p: tuple[Fraction, ...], lo: Fraction, hi: Fraction) -> bool:
            return poly_eval(p, lo) > 0 and poly_eval(p, hi) > 0

    monkeypatch.setattr(eventual_module, "SturmDecider", EndsOnly)
    assert explain_eventual(forged, paper, start) == ()  # the weakened checker is fooled


def test_phi_uses_the_whole_w_bound(
    paper10: tuple[RadiusCertificate, EventualCertificate],
    paper: Design,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Raise a stage's b (and B with it) until Phi is just non-positive at a cell's end: the
    checker rejects it (``phi-lo`` or ``phi-hi``); Phi built with B/2 would accept it."""
    from fuzzynsb.bounds import eventual as eventual_module

    start, cert = paper10
    n = cert.robots
    st = cert.stages[0]
    w = st.w

    def zero(cell: eventual_module.RCell) -> Fraction:
        """Phi is affine in B with slope -lam: the B where it reaches zero."""
        phi = min(cell.phi(n, w.w_bound, cell.r_lo), cell.phi(n, w.w_bound, cell.r_hi))
        assert phi > 0
        return w.w_bound + phi / cell.lam

    big = min(zero(c) for c in st.cells if c.lam > 0)  # the first cell to fail
    b = big * 2 * w.a / (n - 1)
    forged_w = dataclasses.replace(w, b=b, w_bound=big)
    forged = dataclasses.replace(
        cert, stages=(dataclasses.replace(st, w=forged_w), *cert.stages[1:])
    )
    got = explain_eventual(forged, paper, start)
    assert got and set(got) <= {"phi-lo", "phi-hi"}
    original = eventual_module.RCell.phi
    monkeypatch.setattr(
        eventual_module.RCell,
        "phi",
        lambda self, robots, w_bound, r: original(self, robots, w_bound / 2, r),
    )
    assert explain_eventual(forged, paper, start) == ()  # the weakened Phi is fooled
