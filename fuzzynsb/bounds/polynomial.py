r"""Exact rational helpers for certificates: polynomials and positivity tests.

Everything here works on :class:`fractions.Fraction` and is exact; nothing is rounded except
by the explicit, outward-rounding converter :func:`round_up`.

The certificate of :mod:`fuzzynsb.bounds.certificate` reduces to statements of the form
"the polynomial :math:`p` is strictly positive on the closed interval :math:`[a, b]`".
Two independent exact deciders are provided:

* :func:`sturm_positive` -- values at the two ends plus a Sturm sequence showing that
  :math:`p` has no root inside (complete: it answers ``True`` exactly when :math:`p > 0` on
  :math:`[a, b]`);
* :func:`bernstein_positive` -- Bernstein coefficients on :math:`[a, b]` with de Casteljau
  subdivision (sound: ``True`` implies :math:`p > 0` on :math:`[a, b]`; it may answer
  ``False`` for a positive polynomial with a near-tangency if the depth budget runs out).

Polynomials are tuples of coefficients, lowest degree first: ``(c0, c1, c2)`` is
:math:`c_0 + c_1 x + c_2 x^2`.

Examples
--------
>>> from fractions import Fraction as Q
>>> p = (Q(1, 4), Q(-1), Q(1))            # (x - 1/2)^2 + 0 ... = x^2 - x + 1/4
>>> sturm_positive(p, Q(0), Q(1))         # double root at 1/2: not strictly positive
False
>>> sturm_positive(poly_add(p, (Q(1, 100),)), Q(0), Q(1))
True
>>> bernstein_positive(poly_add(p, (Q(1, 100),)), Q(0), Q(1))
True
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from fractions import Fraction

__all__ = [
    "Poly",
    "bernstein_coefficients",
    "bernstein_positive",
    "poly_add",
    "poly_derivative",
    "poly_eval",
    "poly_mul",
    "poly_scale",
    "poly_sub",
    "poly_trim",
    "round_up",
    "short_rational",
    "sturm_positive",
    "sturm_sequence",
]

Poly = tuple[Fraction, ...]
"""A polynomial as exact coefficients, lowest degree first."""


# --------------------------------------------------------------------------- conversions


def round_up(x: Fraction) -> float:
    """The smallest float ``>= x`` (outward rounding upwards).

    >>> round_up(Fraction(1, 3)) >= Fraction(1, 3)
    True
    >>> round_up(Fraction(1, 2))
    0.5
    """
    f = float(x)
    if Fraction(f) < x:
        f = math.nextafter(f, math.inf)
    return f


# --------------------------------------------------------------------------- polynomials


def short_rational(x: float, *, up: bool, digits: int = 10) -> Fraction:
    """A rational with about ``digits`` significant digits, ``>= x`` (``up``) or ``<= x``.

    Used to turn a float found by a search into a short exact number; the comparison with
    ``x`` is exact.

    >>> short_rational(1 / 3, up=True, digits=3), short_rational(-1 / 3, up=True, digits=3)
    (Fraction(167, 500), Fraction(-333, 1000))
    """
    if x == 0:
        return Fraction(0)
    if x < 0:
        return -short_rational(-x, up=not up, digits=digits)
    m = digits - 1 - math.floor(math.log10(x))
    scale = Fraction(10) ** m
    q = Fraction(x) * scale
    return Fraction(math.ceil(q) if up else math.floor(q)) / scale


def poly_trim(p: Sequence[Fraction]) -> Poly:
    """Drop trailing zero coefficients (the zero polynomial becomes ``()``)."""
    n = len(p)
    while n and p[n - 1] == 0:
        n -= 1
    return tuple(Fraction(c) for c in p[:n])


def poly_add(p: Sequence[Fraction], q: Sequence[Fraction]) -> Poly:
    """:math:`p + q`."""
    n = max(len(p), len(q))
    zero = Fraction(0)
    return poly_trim(
        [(p[k] if k < len(p) else zero) + (q[k] if k < len(q) else zero) for k in range(n)]
    )


def poly_scale(p: Sequence[Fraction], c: Fraction) -> Poly:
    """:math:`c\\,p`."""
    return poly_trim([c * a for a in p])


def poly_sub(p: Sequence[Fraction], q: Sequence[Fraction]) -> Poly:
    """:math:`p - q`."""
    return poly_add(p, poly_scale(q, Fraction(-1)))


def poly_mul(p: Sequence[Fraction], q: Sequence[Fraction]) -> Poly:
    """:math:`p\\,q`."""
    if not p or not q:
        return ()
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        if a:
            for j, b in enumerate(q):
                out[i + j] += a * b
    return poly_trim(out)


def poly_eval(p: Sequence[Fraction], x: Fraction) -> Fraction:
    """:math:`p(x)` by Horner's rule, exactly."""
    acc = Fraction(0)
    for c in reversed(p):
        acc = acc * x + c
    return acc


def poly_derivative(p: Sequence[Fraction]) -> Poly:
    """:math:`p'`."""
    return poly_trim([k * p[k] for k in range(1, len(p))])


def _poly_rem(a: Poly, b: Poly) -> Poly:
    """Remainder of the division of ``a`` by ``b`` (``b`` non-zero)."""
    r = list(a)
    db = len(b) - 1
    lead = b[-1]
    while len(r) - 1 >= db and r:
        coef = r[-1] / lead
        shift = len(r) - 1 - db
        for k in range(len(b)):
            r[shift + k] -= coef * b[k]
        r = list(poly_trim(r))
    return tuple(r)


def sturm_sequence(p: Sequence[Fraction]) -> tuple[Poly, ...]:
    r"""Sturm chain :math:`p_0 = p`, :math:`p_1 = p'`, :math:`p_{k+1} = -(p_{k-1} \bmod p_k)`."""
    p0 = poly_trim(p)
    if not p0:
        return ()
    seq = [p0]
    p1 = poly_derivative(p0)
    while p1:
        seq.append(p1)
        p0, p1 = p1, poly_scale(_poly_rem(p0, p1), Fraction(-1))
    return tuple(seq)


def _variations(seq: Sequence[Poly], x: Fraction) -> int:
    signs = [v for v in (poly_eval(q, x) for q in seq) if v != 0]
    return sum(1 for a, b in itertools.pairwise(signs) if (a > 0) != (b > 0))


def sturm_positive(p: Sequence[Fraction], a: Fraction, b: Fraction) -> bool:
    r"""Decide exactly whether :math:`p(x) > 0` for every :math:`x \in [a, b]`.

    :math:`p(a) > 0`, :math:`p(b) > 0` and, by Sturm's theorem, no distinct real root in
    :math:`(a, b)` (the count is :math:`V(a) - V(b)`, valid because :math:`a, b` are not roots).

    Parameters
    ----------
    p:
        Coefficients, lowest degree first.
    a, b:
        Interval ends, ``a <= b``.
    """
    if a > b:
        raise ValueError(f"empty interval [{a}, {b}]")
    q = poly_trim(p)
    if not q:
        return False
    if poly_eval(q, a) <= 0 or poly_eval(q, b) <= 0:
        return False
    if len(q) <= 2 or a == b:
        return True  # affine and positive at both ends
    seq = sturm_sequence(q)
    return _variations(seq, a) == _variations(seq, b)


def bernstein_coefficients(p: Sequence[Fraction], a: Fraction, b: Fraction) -> Poly:
    r"""Bernstein coefficients of :math:`p` of its own degree on :math:`[a, b]`.

    With :math:`x = a + (b - a)\tau`, :math:`p = \sum_k \beta_k \binom{n}{k}\tau^k(1-\tau)^{n-k}`;
    :math:`\min_k \beta_k \le p \le \max_k \beta_k` on :math:`[a, b]`, and
    :math:`\beta_0 = p(a)`, :math:`\beta_n = p(b)`.
    """
    q = list(poly_trim(p)) or [Fraction(0)]
    n = len(q) - 1
    # Taylor shift to a: coefficients of p(a + y).
    c = q[:]
    for i in range(n):
        for k in range(n - 1, i - 1, -1):
            c[k] += a * c[k + 1]
    w = b - a
    c = [c[k] * w**k for k in range(n + 1)]  # coefficients in tau
    return tuple(
        sum(
            (Fraction(math.comb(k, j), math.comb(n, j)) * c[j] for j in range(k + 1)),
            Fraction(0),
        )
        for k in range(n + 1)
    )


def _casteljau_split(beta: Sequence[Fraction]) -> tuple[Poly, Poly]:
    n = len(beta) - 1
    rows = [list(beta)]
    half = Fraction(1, 2)
    for _ in range(n):
        prev = rows[-1]
        rows.append([(prev[k] + prev[k + 1]) * half for k in range(len(prev) - 1)])
    left = tuple(r[0] for r in rows)
    right = tuple(r[-1] for r in reversed(rows))
    return left, right


def bernstein_positive(
    p: Sequence[Fraction], a: Fraction, b: Fraction, *, max_depth: int = 40
) -> bool:
    r"""Sufficient exact test that :math:`p > 0` on :math:`[a, b]` (Bernstein subdivision).

    Returns ``True`` only if every sub-interval reached has all Bernstein coefficients
    positive (then :math:`p > 0` there, since a polynomial lies in the convex hull of its
    Bernstein coefficients); ``False`` if a sub-interval end has :math:`p \le 0` or the depth
    budget is exhausted.
    """
    if a > b:
        raise ValueError(f"empty interval [{a}, {b}]")
    stack = [(bernstein_coefficients(p, a, b), 0)]
    while stack:
        beta, depth = stack.pop()
        if beta[0] <= 0 or beta[-1] <= 0:
            return False
        if min(beta) > 0:
            continue
        if depth >= max_depth:
            return False
        left, right = _casteljau_split(beta)
        stack.append((left, depth + 1))
        stack.append((right, depth + 1))
    return True
