"""IEC 61131-7 point lists ``(x, y) (x, y) ...`` as triangles and trapezoids, and back.

A point list is flat beyond its first and last point (the standard's convention). After
collinear and flat-end points are dropped, heights ``0, 1, 0`` are a ``trimf``, ``0, 1, 1, 0`` a
``trapmf``, and ``1, 0`` / ``0, 1`` a shoulder (a ``trimf`` whose peak lies at or beyond the
universe's end, a ``trapmf`` otherwise); every other list is refused, naming the term's line.
:func:`term_points` writes the list of a term only where :func:`points_term` reads it back as
the same shape.

>>> t = points_term(None, DraftTerm("N", "trimf", (), 3), [("-10", "1"), ("0", "0")], ("-10", "10"))
>>> t.shape, t.params
('trimf', ('-10', '-10', '0'))
>>> from fractions import Fraction as Q
>>> term_points(Q(-10), Q(10), "trimf", (Q(-10), Q(0), Q(10)))
'(-10, 0) (0, 1) (10, 0)'
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from pathlib import Path

from fuzzynsb.formats.draft import DraftTerm, fail
from fuzzynsb.formats.metadata import number_text

__all__ = ["points_term", "term_points"]


def points_term(
    src: Path | None,
    term: DraftTerm,
    pts: list[tuple[str, str]],
    universe: tuple[str, str],
) -> DraftTerm:
    """The triangle or trapezoid a point list draws (IEC: flat beyond its first and last point)."""
    xy = [(Fraction(x), Fraction(y)) for x, y in pts]
    texts = {Fraction(x): x for x, _ in pts}
    texts.update({Fraction(x): x for x in universe})
    construct = f"TERM {term.name}"
    refuse = fail(
        src,
        term.line,
        construct,
        f"the point list {pts} is not a triangle, a trapezoid or a shoulder",
        "heights 0 and 1 only, rising then falling",
    )
    if len(xy) < 2 or any(b[0] < a[0] for a, b in itertools.pairwise(xy)):
        raise fail(
            src,
            term.line,
            construct,
            "points not in increasing x",
            "at least two points with increasing x",
        )
    # drop points on a straight line between their neighbours, and repeated flat ends
    pruned: list[tuple[Fraction, Fraction]] = []
    for pt in xy:
        while len(pruned) >= 2:
            (x0, y0), (x1, y1) = pruned[-2], pruned[-1]
            if (y1 - y0) * (pt[0] - x1) == (pt[1] - y1) * (x1 - x0):
                pruned.pop()
            else:
                break
        pruned.append(pt)
    while len(pruned) >= 2 and pruned[0][1] == pruned[1][1]:
        pruned.pop(0)
    while len(pruned) >= 2 and pruned[-1][1] == pruned[-2][1]:
        pruned.pop()
    xs = [x for x, _ in pruned]
    ys = [y for _, y in pruned]
    if any(b == a for a, b in itertools.pairwise(xs)) or any(y not in (0, 1) for y in ys):
        raise refuse
    lo, hi = (Fraction(x) for x in universe)
    if ys == [0, 1, 0]:
        shape, params = "trimf", xs
    elif ys == [0, 1, 1, 0]:
        shape, params = "trapmf", xs
    elif ys == [1, 0]:  # left shoulder
        b, c = xs
        shape, params = ("trimf", [b, b, c]) if b <= lo else ("trapmf", [lo, lo, b, c])
    elif ys == [0, 1]:  # right shoulder
        a, b = xs
        shape, params = ("trimf", [a, b, b]) if b >= hi else ("trapmf", [a, b, hi, hi])
    elif ys == [1, 1, 0] or ys == [0, 1, 1]:  # pragma: no cover - pruned to a shoulder above
        raise refuse
    else:
        raise refuse
    return DraftTerm(term.name, shape, tuple(texts[x] for x in params), term.line)  # type: ignore[arg-type]


def term_points(
    spec_lo: Fraction, spec_hi: Fraction, shape: str, p: tuple[Fraction, ...]
) -> str | None:
    """The standard point list of a term, when it reads back as the same shape."""
    fmt = number_text
    if shape == "trimf":
        a, b, c = p
        if a < b < c:
            return f"({fmt(a)}, 0) ({fmt(b)}, 1) ({fmt(c)}, 0)"
        if a == b <= spec_lo:
            return f"({fmt(b)}, 1) ({fmt(c)}, 0)"
        if b == c >= spec_hi:
            return f"({fmt(a)}, 0) ({fmt(b)}, 1)"
    elif shape == "trapmf":
        a, b, c, d = p
        if a < b < c < d:
            return f"({fmt(a)}, 0) ({fmt(b)}, 1) ({fmt(c)}, 1) ({fmt(d)}, 0)"
        if a == b == spec_lo and b < c < d:
            return f"({fmt(c)}, 1) ({fmt(d)}, 0)"
        if a < b < c and c == d == spec_hi:
            return f"({fmt(a)}, 0) ({fmt(b)}, 1)"
    return None
