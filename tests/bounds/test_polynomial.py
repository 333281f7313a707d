"""Tests for fuzzynsb.bounds.polynomial: exact polynomials and positivity deciders.

Every decision is compared with an independent computation: sympy's exact real-root
isolation, or direct evaluation on a rational grid.
"""

from __future__ import annotations

import math
from fractions import Fraction

import sympy
from hypothesis import given
from hypothesis import strategies as st

from fuzzynsb.bounds.polynomial import (
    bernstein_coefficients,
    bernstein_positive,
    poly_add,
    poly_eval,
    poly_mul,
    poly_sub,
    round_up,
    sturm_positive,
)

small = st.fractions(min_value=-5, max_value=5, max_denominator=12)


def sympy_positive(coeffs: tuple[Fraction, ...], a: Fraction, b: Fraction) -> bool:
    """Reference: p > 0 on [a, b] via sympy's exact real roots and end values."""
    x = sympy.Symbol("x")
    expr = sum(sympy.Rational(c.numerator, c.denominator) * x**k for k, c in enumerate(coeffs))
    poly = sympy.Poly(expr, x)
    sa, sb = sympy.Rational(a.numerator, a.denominator), sympy.Rational(b.numerator, b.denominator)
    if poly.is_zero:
        return False
    if poly.eval(sa) <= 0 or poly.eval(sb) <= 0:
        return False
    if poly.degree() <= 0:
        return True
    return not any(sa < r < sb for r in sympy.real_roots(poly))


@given(st.lists(small, min_size=1, max_size=4), small, small)
def test_sturm_matches_sympy(coeffs: list[Fraction], a: Fraction, b: Fraction) -> None:
    a, b = min(a, b), max(a, b)
    p = tuple(coeffs)
    assert sturm_positive(p, a, b) == sympy_positive(p, a, b)


@given(st.lists(small, min_size=1, max_size=4), small, small)
def test_bernstein_is_sound(coeffs: list[Fraction], a: Fraction, b: Fraction) -> None:
    a, b = min(a, b), max(a, b)
    p = tuple(coeffs)
    if bernstein_positive(p, a, b):
        assert sympy_positive(p, a, b)


@given(st.lists(small, min_size=1, max_size=4), small, small)
def test_bernstein_complete_with_margin(coeffs: list[Fraction], a: Fraction, b: Fraction) -> None:
    """A polynomial clearly positive (min on a fine grid > 0.05) is accepted."""
    a, b = min(a, b), max(a, b)
    p = tuple(coeffs)
    grid = [a + (b - a) * Fraction(k, 400) for k in range(401)]
    # grid minimum minus a crude bound on the variation between grid points
    lip = sum(abs(c) * k * 6 ** max(k - 1, 0) for k, c in enumerate(p))
    low = min(poly_eval(p, x) for x in grid) - lip * (b - a) / 400
    if low > Fraction(1, 20):
        assert bernstein_positive(p, a, b)


def test_bernstein_coefficients_ends_and_hull() -> None:
    p = (Fraction(1), Fraction(-3), Fraction(0), Fraction(2))
    a, b = Fraction(-1, 2), Fraction(3, 2)
    beta = bernstein_coefficients(p, a, b)
    assert beta[0] == poly_eval(p, a) and beta[-1] == poly_eval(p, b)
    vals = [poly_eval(p, a + (b - a) * Fraction(k, 100)) for k in range(101)]
    assert min(beta) <= min(vals) and max(vals) <= max(beta)


def test_double_root_not_strictly_positive() -> None:
    p = poly_mul((Fraction(-1, 3), Fraction(1)), (Fraction(-1, 3), Fraction(1)))  # (x-1/3)^2
    assert not sturm_positive(p, Fraction(0), Fraction(1))
    assert not bernstein_positive(p, Fraction(0), Fraction(1))
    assert sturm_positive(p, Fraction(1, 2), Fraction(1))
    q = poly_add(p, (Fraction(1, 10**9),))
    assert sturm_positive(q, Fraction(0), Fraction(1))
    assert bernstein_positive(q, Fraction(0), Fraction(1), max_depth=60)


@given(st.lists(small, max_size=4), st.lists(small, max_size=4), small)
def test_poly_arithmetic_pointwise(p: list[Fraction], q: list[Fraction], x: Fraction) -> None:
    px, qx = poly_eval(p, x), poly_eval(q, x)
    assert poly_eval(poly_add(p, q), x) == px + qx
    assert poly_eval(poly_sub(p, q), x) == px - qx
    assert poly_eval(poly_mul(p, q), x) == px * qx


@given(st.fractions(min_value=-1e6, max_value=1e6))
def test_rounding_is_outward(x: Fraction) -> None:
    up = round_up(x)
    assert x <= Fraction(up)
    assert math.nextafter(up, -math.inf) < x or Fraction(up) == x
