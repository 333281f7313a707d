"""Tests for fuzzynsb.bounds.farthest: the certified farthest-robot radius bound.

Independent references used here:

* ``force_np`` / ``velocity_np``: a separate numpy implementation of F (``np.interp`` through
  the breakpoints) and of eq. (8), written in this file;
* brute-force minimisation of ``t g(s)`` over dense feasible ``(t, s)`` grids and a grid lower
  convex hull (the envelope bound of ``docs/certificate.rst``, Step 2), also written here;
* tampered certificates, which the exact checker must reject.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynsb.bounds import RadiusCertificate, certify_radius, check_certificate
from fuzzynsb.fuzzy.design import Piece, load_design

U_PAPER = (-10, -6, -3, 0, 10, 25, 50)
A_PAPER = ("-1", "-0.6", "-0.3", "0", "0.2", "0.5", "1")
A_STRONG = ("-1", "-0.6", "-0.3", "0", "0.4", "1", "2")
A_WEAK = ("-1", "-0.6", "-0.3", "0", "0.02", "0.05", "0.1")


@dataclass(frozen=True)
class StandIn:
    """Minimal exact force: piecewise-linear interpolation, written independently of fis."""

    pieces: tuple[Piece, ...] | None
    distance_exact: Fraction
    u: tuple[float, ...]
    a: tuple[float, ...]

    @property
    def d(self) -> float:
        return float(self.distance_exact)


def interp_force(u: tuple[int | Fraction, ...], a: tuple[str, ...], d: int = 10) -> StandIn:
    uq = [Fraction(x) for x in u]
    aq = [Fraction(x) for x in a]
    pieces = []
    for k in range(len(uq) - 1):
        m = (aq[k + 1] - aq[k]) / (uq[k + 1] - uq[k])
        pieces.append(Piece(uq[k], uq[k + 1], m, aq[k] - m * uq[k], Fraction(0), Fraction(1)))
    return StandIn(tuple(pieces), Fraction(d), tuple(map(float, uq)), tuple(map(float, aq)))


PAPER = interp_force(U_PAPER, A_PAPER)
STRONG = interp_force(U_PAPER, A_STRONG)


def force_np(f: StandIn, u: np.ndarray) -> np.ndarray:
    return np.interp(u, f.u, f.a)


def velocity_np(f: StandIn, p: np.ndarray) -> np.ndarray:
    """Eq. (8): v_i = sum_j F(s_ij - d) (p_j - p_i) / s_ij."""
    diff = p[None, :, :] - p[:, None, :]  # p_j - p_i
    s = np.linalg.norm(diff, axis=2)
    np.fill_diagonal(s, 1.0)
    w = force_np(f, s - f.d) / s
    np.fill_diagonal(w, 0.0)
    return np.einsum("ij,ijk->ik", w, diff)


def farthest_radial_speeds(f: StandIn, p: np.ndarray) -> tuple[float, np.ndarray]:
    e = p - p.mean(axis=0)
    r = np.linalg.norm(e, axis=1)
    rmax = float(r.max())
    far = np.flatnonzero(r >= rmax * (1 - 1e-12))
    v = velocity_np(f, p)
    return rmax, np.array([float(v[i] @ e[i] / r[i]) for i in far])


@pytest.fixture(scope="module")
def paper_certs() -> dict[int, RadiusCertificate]:
    return {n: certify_radius(PAPER, robots=n) for n in (2, 10, 30, 100)}


def test_paper_design_finite_and_plausible(paper_certs: dict[int, RadiusCertificate]) -> None:
    for n in (10, 30, 100):
        c = paper_certs[n]
        assert c.status == "proved" and c.checked, c.reason
        assert c.bound is not None and c.bound_exact is not None
        assert Fraction(c.bound) >= c.bound_exact
        # a rough float grid trial gives about 24 / 28 / 29; simulations end near 10
        assert 15.0 < c.bound < 40.0
        assert c.robots == n and c.dim == 2 and c.tail_from == c.cells[-1].r_lo
    # two robots: the only neighbour is the antipode (t = s = 2R): bound is d/2
    assert paper_certs[2].bound == pytest.approx(5.0, rel=1e-6)


def test_through_load_design(paper_certs: dict[int, RadiusCertificate]) -> None:
    design = load_design("examples/paper.yaml")
    c = certify_radius(design, robots=30)
    assert c.status == "proved" and check_certificate(c, design)
    assert c.bound == pytest.approx(paper_certs[30].bound, rel=1e-6)
    # the certificate is about F, not its representation: it checks against the stand-in too
    assert check_certificate(c, PAPER)
    strong = certify_radius(load_design("examples/strong.yaml"), robots=30)
    assert strong.status == "proved" and strong.bound is not None and c.bound is not None
    assert strong.bound < c.bound  # twice the attraction, smaller proved radius


def brute_m(f: StandIn, r: float, ts: np.ndarray, ns: int = 400) -> np.ndarray:
    """Grid estimate of m_R(t) = t min{g(s): t <= s <= min(2R, sqrt(2Rt))} (an upper bound)."""
    out = np.empty_like(ts)
    for k, t in enumerate(ts):
        smax = min(2 * r, np.sqrt(2 * r * t))
        s = np.linspace(t, smax, ns)
        out[k] = np.min(t * force_np(f, s - f.d) / s)
    return out


def lower_hull_at(x: np.ndarray, y: np.ndarray, x0: float) -> float:
    """Value at x0 of the lower convex hull of points (x, y) (monotone chain)."""
    hull: list[tuple[float, float]] = []
    for px, py in sorted(zip(x.tolist(), y.tolist(), strict=True)):
        while len(hull) >= 2:
            (ax, ay), (bx, by) = hull[-2], hull[-1]
            if (bx - ax) * (py - ay) - (by - ay) * (px - ax) <= 0:
                hull.pop()
            else:
                break
        hull.append((px, py))
    hx = np.array([h[0] for h in hull])
    hy = np.array([h[1] for h in hull])
    return float(np.interp(x0, hx, hy))


def test_line_is_minorant_on_dense_feasible_grid(paper_certs: dict[int, RadiusCertificate]) -> None:
    c = paper_certs[30]
    cell = c.cells[0]
    al, ka = float(cell.alpha), float(cell.kappa)
    for r in (float(cell.r_lo), 1.3 * float(cell.r_lo), 4.0 * float(cell.r_lo), 1e4):
        s = np.linspace(1e-6, 2 * r, 3001)
        lam = np.linspace(0.0, 1.0, 201)
        t = s[:, None] ** 2 / (2 * r) + lam[None, :] * (s[:, None] - s[:, None] ** 2 / (2 * r))
        val = t * (force_np(PAPER, s - PAPER.d) / s)[:, None]
        line = al + ka * t / r
        assert np.all(line <= val + 1e-12), r


def test_brute_force_hull_agrees_with_certified_radius(
    paper_certs: dict[int, RadiusCertificate],
) -> None:
    """Grid m_R is an upper bound of m_R, so its hull must be > 0 above R*; tight below."""
    for n in (10, 30):
        rstar = float(paper_certs[n].bound_exact or 0)
        for factor, positive in ((1.02, True), (1.5, True), (3.0, True), (0.95, False)):
            r = factor * rstar
            ts = np.concatenate([np.linspace(1e-4, 12.0, 500), np.linspace(12.0, 2 * r, 400)])
            m = brute_m(PAPER, r, ts)
            val = lower_hull_at(ts, m, n * r / (n - 1))
            assert (val > 0) == positive, (n, factor, val)


def test_random_configurations_move_inward(paper_certs: dict[int, RadiusCertificate]) -> None:
    rng = np.random.default_rng(7)
    for n in (10, 30):
        c = paper_certs[n]
        rstar, mu = float(c.bound_exact or 0), float(c.inward_speed or 0)
        checked = 0
        for trial in range(300):
            dim = (2, 3)[trial % 2]
            kind = trial % 3
            if kind == 0:  # uniform in a ball, scaled so that the largest radius exceeds R*
                p = rng.normal(size=(n, dim))
                p /= np.linalg.norm(p, axis=1, keepdims=True)
                p *= rng.uniform(0, 1, size=(n, 1)) ** (1 / dim)
            elif kind == 1:  # adversarial: one robot far out, the rest in a tight cluster
                p = rng.normal(scale=rng.uniform(0.001, 0.3), size=(n, dim))
                p[0] = 0.0
                p[0, 0] = 1.0
            else:  # ring plus centre cluster
                ang = rng.uniform(0, 2 * np.pi, size=n)
                p = np.zeros((n, dim))
                p[:, 0], p[:, 1] = np.cos(ang), np.sin(ang)
                p[: n // 2] *= rng.uniform(0, 0.2)
            e = p - p.mean(axis=0)
            scale = rstar * rng.uniform(1.0001, 3.0) / np.linalg.norm(e, axis=1).max()
            rmax, speeds = farthest_radial_speeds(PAPER, p * scale)
            assert rmax > rstar
            assert np.all(speeds < 0), (n, trial, speeds)
            assert np.all(speeds <= -mu + 1e-9 * (1 + abs(speeds))), (n, trial)
            checked += 1
        assert checked == 300


def test_weak_attraction_not_proved() -> None:
    weak = interp_force(U_PAPER, A_WEAK)
    c = certify_radius(weak, robots=30)
    assert c.status == "not-proved" and c.bound is None and not c.checked
    assert "attraction too weak" in c.reason
    # the necessary condition N F(beta_b) > (N-2)|F(-d)| holds for N = 2 only
    assert certify_radius(weak, robots=2).status == "proved"
    assert certify_radius(weak, robots=3).status == "not-proved"


def test_no_pieces_not_proved() -> None:
    c = certify_radius(StandIn(None, Fraction(10), (), ()), robots=10)
    assert c.status == "not-proved" and "pieces" in c.reason
    assert not check_certificate(c, PAPER)


def test_tampering_is_detected(paper_certs: dict[int, RadiusCertificate]) -> None:
    c = paper_certs[30]
    assert check_certificate(c, PAPER)
    cell = c.cells[0]
    # shrink the bound (consistently everywhere)
    smaller = cell.r_lo * Fraction(99, 100)
    t1 = replace(
        c,
        bound_exact=smaller,
        bound=float(smaller) + 1e-9,
        tail_from=smaller,
        cells=(replace(cell, r_lo=smaller),),
    )
    assert not check_certificate(t1, PAPER)
    # edit a margin
    t2 = replace(c, cells=(replace(cell, margin=cell.margin * 2),))
    assert not check_certificate(t2, PAPER)
    # a steeper line with its margin recomputed consistently: the inequalities fail
    kap = cell.kappa + Fraction(1, 100)
    t3 = replace(c, cells=(replace(cell, kappa=kap, margin=29 * cell.alpha + 30 * kap),))
    assert not check_certificate(t3, PAPER)
    # a bound below the exact one, a gap in the cover, a certificate for another design
    assert not check_certificate(replace(c, bound=float(cell.r_lo) * 0.9), PAPER)
    assert not check_certificate(replace(c, tail_from=cell.r_lo + 1), PAPER)
    weak = interp_force(U_PAPER, A_WEAK)
    assert not check_certificate(c, weak)
    # the strong design's certificate does not hold for the paper design
    s30 = certify_radius(STRONG, robots=30)
    assert check_certificate(s30, STRONG) and not check_certificate(s30, PAPER)


def test_fixed_radius_r0(paper_certs: dict[int, RadiusCertificate]) -> None:
    rstar = float(paper_certs[30].bound_exact or 0)
    c = certify_radius(PAPER, robots=30, r0=2 * rstar)
    assert c.status == "proved" and c.checked and c.bound == pytest.approx(2 * rstar, rel=1e-8)
    assert c.inward_speed is not None and c.inward_speed > (paper_certs[30].inward_speed or 0)
    assert certify_radius(PAPER, robots=30, r0=0.9 * rstar).status == "not-proved"


def test_dimension_one_is_sharper_and_sound(paper_certs: dict[int, RadiusCertificate]) -> None:
    c1 = certify_radius(PAPER, robots=10, dim=1)
    assert c1.status == "proved" and c1.checked and c1.bound is not None
    assert c1.bound <= (paper_certs[10].bound or 0) + 1e-9
    # the 1-D certificate does not transfer to dimension 2
    assert not check_certificate(replace(c1, dim=2), PAPER) or c1.bound == paper_certs[10].bound
    rng = np.random.default_rng(3)
    rstar = float(c1.bound_exact or 0)
    for _ in range(200):
        p = rng.uniform(-1, 1, size=(10, 1))
        if rng.uniform() < 0.5:
            p[1:] *= rng.uniform(0.001, 0.3)
        e = p - p.mean(axis=0)
        p = p * rstar * rng.uniform(1.0001, 3) / np.abs(e).max()
        _, speeds = farthest_radial_speeds(PAPER, p)
        assert np.all(speeds < 0)


def test_to_dict_is_json_ready(paper_certs: dict[int, RadiusCertificate]) -> None:
    d = paper_certs[10].to_dict()
    back = json.loads(json.dumps(d))
    assert (
        back["status"] == "proved" and Fraction(back["bound_exact"]) == paper_certs[10].bound_exact
    )
    assert Fraction(back["cells"][0]["margin"]) == paper_certs[10].cells[0].margin


def test_invalid_arguments() -> None:
    with pytest.raises(ValueError):
        certify_radius(PAPER, robots=1)
    with pytest.raises(ValueError):
        certify_radius(PAPER, robots=10, dim=0)


def random_interp_force(draw: st.DrawFn) -> StandIn:
    nf = draw(st.integers(1, 3))
    d = draw(st.integers(2, 20))
    neg = sorted(draw(st.lists(st.integers(1, 99), min_size=nf - 1, max_size=nf - 1, unique=True)))
    pos = sorted(draw(st.lists(st.integers(1, 400), min_size=nf, max_size=nf, unique=True)))
    u = tuple(
        [Fraction(-d)]
        + [Fraction(-d * k, 100) for k in reversed(neg)]
        + [Fraction(0)]
        + [Fraction(d * k, 40) for k in pos]
    )
    aneg = [-Fraction(draw(st.integers(1, 20)), 10) for _ in range(nf)]
    apos = [Fraction(draw(st.integers(1, 40)), 10) for _ in range(nf)]
    a = tuple(str(x) for x in [*aneg, Fraction(0), *apos])
    return interp_force(u, a, d)


@pytest.mark.slow
@settings(max_examples=12)
@given(st.data(), st.integers(2, 40))
def test_random_designs_sound(data: st.DataObject, n: int) -> None:
    """Random (also non-monotone) designs: a proved radius survives brute-force checks."""
    f = data.draw(st.composite(random_interp_force)())
    c = certify_radius(f, robots=n)
    if c.status != "proved":
        return
    assert check_certificate(c, f)
    rstar = float(c.bound_exact or 0)
    rng = np.random.default_rng(n)
    for cell in c.cells:
        r = float(cell.r_lo) * 1.01
        s = np.linspace(1e-6, 2 * r, 2001)
        lam = np.linspace(0.0, 1.0, 51)
        t = s[:, None] ** 2 / (2 * r) + lam[None, :] * (s[:, None] - s[:, None] ** 2 / (2 * r))
        val = t * (force_np(f, s - f.d) / s)[:, None]
        assert np.all(float(cell.alpha) + float(cell.kappa) * t / r <= val + 1e-9)
    for _ in range(20):
        p = rng.normal(size=(n, 2))
        if rng.uniform() < 0.5:
            p[1:] *= rng.uniform(0.001, 0.3)
        e = p - p.mean(axis=0)
        p = p * rstar * rng.uniform(1.001, 3) / np.linalg.norm(e, axis=1).max()
        _, speeds = farthest_radial_speeds(f, p)
        assert np.all(speeds < 0)


def two_clusters(n: int, k: int, r: float, eps: float, seed: int = 0) -> np.ndarray:
    """Robot 0 at (r, 0) with k - 1 robots just inside it on the same ray, the other n - k
    in a tiny ball on the far side, placed so that the centroid is the origin.

    This is the extremal family of the farthest-robot argument for monotone forces: every
    near neighbour pushes outwards with almost F(-d), every far one pulls with F(2r - d).
    """
    rng = np.random.default_rng(seed)
    p = np.zeros((n, 2))
    p[:k, 0] = r - eps * np.arange(k)
    q = rng.normal(size=(n - k, 2))
    q -= q.mean(axis=0)
    if n - k > 1:
        q *= eps / np.linalg.norm(q, axis=1).max()
    p[k:] = q
    p[k:, 0] -= p[:k, 0].sum() / (n - k)
    return p


@pytest.mark.parametrize("robots", [2, 10, 30])
def test_bound_is_attained_by_two_clusters(
    paper_certs: dict[int, RadiusCertificate], robots: int
) -> None:
    """Above R* every two-cluster swarm contracts; just below R*, half-and-half expands.

    So for the paper design (even N) the certified radius is the exact threshold of the
    farthest-robot property, not merely an upper estimate of it.
    """
    rstar = float(paper_certs[robots].bound_exact or 0)
    half = robots // 2
    for factor in (1.0 + 1e-6, 1.001, 1.1, 3.0):
        r = rstar * factor
        for k in range(1, robots):
            for eps in (1e-5 * r, 1e-2 * r):
                rmax, speeds = farthest_radial_speeds(PAPER, two_clusters(robots, k, r, eps))
                assert rmax >= rstar  # (for k > N/2 the far cluster is the farthest)
                assert np.all(speeds < 0), (factor, k, eps)
    rmax, speeds = farthest_radial_speeds(PAPER, two_clusters(robots, half, 0.999 * rstar, 1e-6))
    assert np.max(speeds) > 0


def test_certificate_is_about_f_not_its_representation(
    paper_certs: dict[int, RadiusCertificate],
) -> None:
    """Each piece rewritten as (k p u + k q)/(k r u + k s): same function, same certificate."""
    scaled = StandIn(
        tuple(
            Piece(pc.lo, pc.hi, m * pc.p, m * pc.q, m * pc.r, m * pc.s)
            for i, pc in enumerate(PAPER.pieces or ())
            for m in [Fraction(3) if i % 2 else Fraction(1, 7)]
        ),
        PAPER.distance_exact,
        PAPER.u,
        PAPER.a,
    )
    c = paper_certs[30]
    assert check_certificate(c, scaled)
    again = certify_radius(scaled, robots=30)
    assert again.status == "proved" and again.bound_exact == c.bound_exact
