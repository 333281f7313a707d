"""Hypothesis strategies that *build* valid designs (no filtering), for your own tests.

Every drawn design satisfies the sign pattern of eq. (4) by construction: breakpoints are
sorted with the middle one at 0 and the first at or below ``-d``; centres are negative on the
repulsion side, zero in the middle and positive on the attraction side. All numbers are small
rationals, so the designs have exact descriptions. :func:`designs` draws the kinds it is
asked for (``kinds``; all three are :data:`DESIGN_KINDS`, the default is ``("partition",)``):

* ``"partition"`` -- triangular sets forming a partition of unity, centres increasing
  (:math:`F` piecewise linear and non-decreasing);
* ``"non-monotone"`` -- the same sets, but the attraction centres dip once (:math:`F` rises,
  falls, rises again), so at least two attraction sets;
* ``"trapezoids"`` -- trapezoidal input sets whose plateaus overlap their neighbours' slopes,
  so the memberships do not sum to one and :math:`F` is piecewise *linear-fractional*
  (centres increasing, or dipping like ``"non-monotone"``).

Examples
--------
>>> from hypothesis import given
>>> @given(designs(kinds=DESIGN_KINDS))
... def test_force_is_bounded(design):
...     ...
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Literal

from hypothesis import strategies as st

from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import parse_rules, partition_spec
from fuzzynsb.fuzzy.spec import RuleSpec

__all__ = [
    "DESIGN_KINDS",
    "DesignKind",
    "designs",
    "partition_points",
    "partition_specs",
    "trapezoid_specs",
]

#: What :func:`designs` can draw.
DesignKind = Literal["partition", "non-monotone", "trapezoids"]

#: Every kind :func:`designs` can draw.
DESIGN_KINDS: tuple[DesignKind, ...] = ("partition", "non-monotone", "trapezoids")


def _increasing(weights: Sequence[int], start: Fraction, stop: Fraction) -> list[Fraction]:
    """Points strictly between ``start`` and ``stop`` at the cumulative ``weights`` (excl. last)."""
    total = sum(weights)
    out: list[Fraction] = []
    acc = 0
    for w in weights[:-1]:
        acc += w
        out.append(start + (stop - start) * Fraction(acc, total))
    return out


@st.composite
def partition_points(
    draw: st.DrawFn,
    *,
    nf: st.SearchStrategy[int] | None = None,
    distance: st.SearchStrategy[Fraction] | None = None,
    monotone: bool = True,
) -> tuple[list[Fraction], list[Fraction], Fraction]:
    """Draw ``(u, a, d)`` for a valid partition design with exact rationals.

    With ``monotone=False`` the attraction centres are not increasing: one of them exceeds
    the next (``N_f`` is then at least 2, the least that allows it).
    """
    n = draw(nf if nf is not None else st.integers(1, 4))
    if not monotone:
        n = max(n, 2)
    d = draw(distance if distance is not None else st.integers(2, 60).map(lambda k: Fraction(k, 2)))
    # input breakpoints: u_1 <= -d < ... < 0 < ... < beta_b
    extra = draw(st.sampled_from([Fraction(0), Fraction(1, 4), Fraction(1, 2), Fraction(1)]))
    u1 = -d * (1 + extra)
    rep_w = draw(st.lists(st.integers(1, 6), min_size=n, max_size=n))
    att_w = draw(st.lists(st.integers(1, 8), min_size=n, max_size=n))
    u_rep = [u1, *_increasing(rep_w, u1, Fraction(0))]
    step = d / 4
    u_att: list[Fraction] = []
    acc = Fraction(0)
    for w in att_w:
        acc += w * step
        u_att.append(acc)
    u = [*u_rep, Fraction(0), *u_att]
    # centres: negative increasing, 0, positive increasing
    a_min = draw(st.integers(1, 8).map(lambda k: Fraction(k, 4)))
    a_max = draw(st.integers(1, 12).map(lambda k: Fraction(k, 4)))
    ra = draw(st.lists(st.integers(1, 5), min_size=n, max_size=n))
    aa = draw(st.lists(st.integers(1, 5), min_size=n, max_size=n))
    a_rep = [-a_min, *_increasing(ra, -a_min, Fraction(0))]
    a_att = [*_increasing(aa, Fraction(0), a_max), a_max]
    if not monotone:  # centre k rises above centre k + 1: F dips on the attraction side
        k = draw(st.integers(0, n - 2))
        a_att[k] = a_att[k + 1] + draw(st.integers(1, 8).map(lambda j: Fraction(j, 8)))
    a = [*a_rep, Fraction(0), *a_att]
    return u, a, d


@st.composite
def partition_specs(
    draw: st.DrawFn,
    *,
    nf: st.SearchStrategy[int] | None = None,
    distance: st.SearchStrategy[Fraction] | None = None,
    monotone: bool = True,
) -> RuleSpec:
    """Draw a validated partition-of-unity :class:`~fuzzynsb.fuzzy.spec.RuleSpec`."""
    u, a, d = draw(partition_points(nf=nf, distance=distance, monotone=monotone))
    return partition_spec(u, a, distance=d)


def _trap(a: Fraction, b: Fraction, c: Fraction, e: Fraction) -> list[object]:
    return ["trapmf", a, b, c, e]


@st.composite
def trapezoid_specs(
    draw: st.DrawFn,
    *,
    nf: st.SearchStrategy[int] | None = None,
    distance: st.SearchStrategy[Fraction] | None = None,
    monotone: bool = True,
) -> RuleSpec:
    """Draw a centre-average :class:`~fuzzynsb.fuzzy.rules.RuleSpec` with trapezoidal sets.

    Input set :math:`k` rises from breakpoint :math:`u_{k-1}` to a plateau centred on
    :math:`u_k` and falls to :math:`u_{k+1}`; the plateau reaches a drawn fraction of the way
    to the nearer neighbour (0 or 1/4; 1/4 or 1/2 for the middle set, so there is always
    one), and where it overlaps a neighbour's slope the memberships sum to more than one and
    :math:`F` is linear-fractional there. Output set
    :math:`k` is a trapezoid whose plateau is centred on the partition centre :math:`a_k`.
    Every input is covered (set :math:`k` is positive on :math:`(u_{k-1}, u_{k+1})`).
    """
    u, a, d = draw(partition_points(nf=nf, distance=distance, monotone=monotone))
    m = len(u) - 1
    inputs: dict[str, list[object]] = {}
    for k in range(m + 1):
        lo = u[k - 1] if k > 0 else u[0]
        hi = u[k + 1] if k < m else u[m]
        # the middle set always has a plateau, so the sets are never a partition of unity
        shares = [Fraction(1, 4), Fraction(1, 2)] if 2 * k == m else [Fraction(0), Fraction(1, 4)]
        if k == 0:
            h = (hi - u[0]) * draw(st.sampled_from(shares))
            inputs[f"B{k + 1}"] = _trap(u[0], u[0], u[0] + h, hi)
        elif k == m:
            h = (u[m] - lo) * draw(st.sampled_from(shares))
            inputs[f"B{k + 1}"] = _trap(lo, u[m] - h, u[m], u[m])
        else:
            h = min(u[k] - lo, hi - u[k]) * draw(st.sampled_from(shares))
            inputs[f"B{k + 1}"] = _trap(lo, u[k] - h, u[k] + h, hi)
    spread = max(a) - min(a)
    outputs = {
        f"A{k + 1}": _trap(ak - spread / 4, ak - spread / 8, ak + spread / 8, ak + spread / 4)
        for k, ak in enumerate(a)
    }
    return parse_rules(
        {
            "distance": d,
            "defuzzify": "center-average",
            "input": {"universe": [u[0], u[m]], "terms": inputs},
            "output": {
                "universe": [min(a) - spread / 4, max(a) + spread / 4],
                "terms": outputs,
            },
            "rules": [[f"B{k + 1}", f"A{k + 1}"] for k in range(m + 1)],
        }
    )


@st.composite
def designs(
    draw: st.DrawFn,
    *,
    nf: st.SearchStrategy[int] | None = None,
    distance: st.SearchStrategy[Fraction] | None = None,
    kinds: Sequence[DesignKind] = ("partition",),
) -> Design:
    """Draw a compiled :class:`~fuzzynsb.fuzzy.design.Design` (centre-average, exact pieces).

    ``kinds`` says what may be drawn (see the module docstring): the default gives the
    monotone partitions of unity only, ``kinds=DESIGN_KINDS`` also non-monotone and
    linear-fractional designs.
    """
    kind = draw(st.sampled_from(list(kinds)))
    if kind == "partition":
        return build_design(draw(partition_specs(nf=nf, distance=distance)))
    if kind == "non-monotone":
        return build_design(draw(partition_specs(nf=nf, distance=distance, monotone=False)))
    monotone = draw(st.booleans())
    return build_design(draw(trapezoid_specs(nf=nf, distance=distance, monotone=monotone)))
