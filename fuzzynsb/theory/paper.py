"""The paper's convergence bound, exactly as printed, and its three readings.

Section 3 of the paper concludes :math:`\\dot V < 0` whenever
:math:`\\sum_i \\lVert e_i\\rVert^2 > \\sigma^2` with

.. math::

    \\alpha = \\min\\{G_{a\\min}, |A_{\\min}|\\}, \\qquad
    \\beta = |A_{\\min}|\\, d, \\qquad
    \\sigma = \\sqrt{\\frac{\\beta\\, d}{2 N \\alpha}}
           = d \\sqrt{\\frac{|A_{\\min}|}{2 N \\alpha}},

and states that "all individuals converge in the restricted area" :math:`\\sigma`. The text
does not say which quantity is restricted, so this module offers all three readings as
functions of a configuration (see :data:`READINGS`):

* ``sum_sq``: :math:`\\sum_i \\lVert e_i\\rVert^2 \\le \\sigma^2` (what the derivation gives);
* ``max_radius``: :math:`\\max_i \\lVert e_i\\rVert \\le \\sigma`;
* ``diameter``: :math:`\\max_{i,j} \\lVert p_i - p_j\\rVert \\le \\sigma`.

Nothing here claims the bound is true; :mod:`fuzzynsb.theory.falsify` tests it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzynsb.fuzzy.constants import derive_constants, paper_alpha, paper_beta
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.swarm.kernel import pair_energy, pair_extremes

__all__ = [
    "READINGS",
    "DesignLike",
    "PaperBound",
    "PaperConstants",
    "Reading",
    "diameter",
    "max_radius",
    "offsets",
    "paper_bound",
    "paper_constants",
    "paper_sigma",
    "reading_limit",
    "reading_values",
    "readings",
    "sum_sq",
    "vdot",
]


class DesignLike(Protocol):
    """The part of :class:`fuzzynsb.fuzzy.design.Design` this module needs."""

    @property
    def distance(self) -> float: ...  # pragma: no cover

    @property
    def peaks(self) -> tuple[float, ...]: ...  # pragma: no cover

    @property
    def centers(self) -> tuple[float, ...]: ...  # pragma: no cover

    def force(self, u: ArrayLike) -> NDArray[np.float64]: ...  # pragma: no cover


@dataclass(frozen=True)
class PaperConstants:
    """The design constants the paper's bound uses (eqs. 5 and 7).

    Attributes
    ----------
    A_min, A_max:
        Smallest and largest output centres :math:`a_1`, :math:`a_{2N_f+1}`.
    G_amin:
        Smallest slope of the attraction segments (:math:`k = N_f+1..2N_f`).
    alpha:
        :math:`\\min\\{G_{a\\min}, |A_{\\min}|\\}` (magnitudes, the only sensible reading).
    beta:
        :math:`|A_{\\min}|\\,d`.
    distance:
        The desired distance :math:`d`.
    exact:
        The same four numbers as :class:`~fractions.Fraction` (keys ``A_min``, ``A_max``,
        ``G_amin``, ``alpha``, ``beta``, ``distance``) when they are known exactly, else ``None``.
    """

    A_min: float
    A_max: float
    G_amin: float
    alpha: float
    beta: float
    distance: float
    exact: dict[str, Fraction] | None


def _exact(x: float) -> Fraction:
    """Exact rational of a decimal as written: ``0.2`` -> ``1/5`` (shortest repr)."""
    return Fraction(repr(float(x)))


def paper_constants(design: DesignLike) -> PaperConstants:
    """Compute :math:`A_{\\min}, A_{\\max}, G_{a\\min}, \\alpha, \\beta` for ``design``.

    Uses :func:`fuzzynsb.fuzzy.constants.derive_constants` for a
    :class:`fuzzynsb.fuzzy.design.Design`
    (``A_min``/``A_max`` are then the true extrema of :math:`F`, equal to :math:`a_1`,
    :math:`a_{2N_f+1}` for monotone designs) and otherwise computes them from
    ``design.peaks`` and ``design.centers`` (exact decimals as written).

    Parameters
    ----------
    design:
        A design with ``peaks``, ``centers`` (``2 N_f + 1`` of each) and ``distance``.

    Returns
    -------
    PaperConstants

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> des = SimpleNamespace(distance=10.0, peaks=(-10, -6, -3, 0, 10, 25, 50),
    ...                       centers=(-1, -0.6, -0.3, 0, 0.2, 0.5, 1))
    >>> c = paper_constants(des)
    >>> round(c.alpha, 12), c.beta
    (0.02, 10.0)
    """
    derived = _derive_from_lead(design)
    if derived is not None:
        return derived
    peaks = [float(u) for u in design.peaks]
    centers = [float(a) for a in design.centers]
    nf = (len(peaks) - 1) // 2
    d = float(design.distance)
    qu = [_exact(u) for u in peaks]
    qa = [_exact(a) for a in centers]
    qd = Fraction(getattr(design, "distance_exact", None) or _exact(d))
    slopes = [(qa[k + 1] - qa[k]) / (qu[k + 1] - qu[k]) for k in range(nf, 2 * nf)]
    g_amin = min(slopes)
    a_min, a_max = qa[0], qa[-1]
    alpha = paper_alpha(g_amin, a_min)
    beta = paper_beta(a_min, qd)
    exact = {
        "A_min": a_min,
        "A_max": a_max,
        "G_amin": g_amin,
        "alpha": alpha,
        "beta": beta,
        "distance": qd,
    }
    return PaperConstants(
        A_min=float(a_min),
        A_max=float(a_max),
        G_amin=float(g_amin),
        alpha=float(alpha),
        beta=float(beta),
        distance=d,
        exact=exact,
    )


def _derive_from_lead(design: DesignLike) -> PaperConstants | None:
    """Use :func:`fuzzynsb.fuzzy.constants.derive_constants` for a real
    :class:`~fuzzynsb.fuzzy.design.Design` (``None`` for a duck-typed stand-in).
    """
    if not isinstance(design, Design):
        return None  # a duck-typed stand-in: compute from peaks and centres
    c = derive_constants(design)
    d = float(design.distance)
    a_min = float(c.A_min)
    g_amin = float(c.G_amin)
    exact: dict[str, Fraction] | None = None
    if c.exact is not None:
        ex = c.exact
        qd = Fraction(design.distance_exact)
        exact = {
            "A_min": ex.A_min,
            "A_max": ex.A_max,
            "G_amin": ex.G_amin,
            "alpha": ex.alpha,
            "beta": ex.beta,
            "distance": qd,
        }
    return PaperConstants(
        A_min=a_min,
        A_max=float(c.A_max),
        G_amin=g_amin,
        alpha=float(c.alpha),
        beta=float(c.beta),
        distance=d,
        exact=exact,
    )


def paper_sigma(design: DesignLike, robots: int) -> float:
    """The paper's radius :math:`\\sigma = \\sqrt{\\beta d / (2 N \\alpha)}` for ``N = robots``.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> des = SimpleNamespace(distance=10.0, peaks=(-10, -6, -3, 0, 10, 25, 50),
    ...                       centers=(-1, -0.6, -0.3, 0, 0.2, 0.5, 1))
    >>> round(paper_sigma(des, 30), 4)
    9.1287
    """
    return paper_bound(design, robots).sigma


@dataclass(frozen=True)
class PaperBound:
    """The paper's bound for one swarm size.

    Attributes
    ----------
    robots:
        ``N``.
    sigma:
        :math:`\\sigma` (float).
    sigma_sq_exact:
        :math:`\\sigma^2 = \\beta d/(2N\\alpha)` as a Fraction, when the constants are exact.
    constants:
        The constants used.
    status:
        ``"defined"`` when :math:`\\alpha > 0`, else ``"undefined"`` (no attraction slope).
    """

    robots: int
    sigma: float
    sigma_sq_exact: Fraction | None
    constants: PaperConstants
    status: str


def paper_bound(design: DesignLike, robots: int) -> PaperBound:
    """Evaluate the paper's bound for ``robots`` robots (exact :math:`\\sigma^2` when possible)."""
    c = paper_constants(design)
    if c.alpha <= 0:
        return PaperBound(robots, math.inf, None, c, "undefined")
    sq: Fraction | None = None
    if c.exact is not None:
        ex = c.exact
        sq = ex["beta"] * ex["distance"] / (2 * robots * ex["alpha"])
        sigma = math.sqrt(float(sq))
    else:
        sigma = math.sqrt(c.beta * c.distance / (2.0 * robots * c.alpha))
    return PaperBound(robots, sigma, sq, c, "defined")


def offsets(positions: ArrayLike) -> NDArray[np.float64]:
    """Offsets :math:`e_i = p_i - p_c` from the centroid, shape ``(N, n)``."""
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    out: NDArray[np.float64] = p - p.mean(axis=0)
    return out


def sum_sq(positions: ArrayLike) -> float:
    """:math:`\\sum_i \\lVert e_i \\rVert^2`.

    >>> sum_sq([[0.0, 0.0], [2.0, 0.0]])
    2.0
    """
    e = offsets(positions)
    return float(np.sum(e * e))


def max_radius(positions: ArrayLike) -> float:
    """:math:`\\max_i \\lVert e_i \\rVert` (the farthest robot's distance to the centroid).

    >>> max_radius([[0.0, 0.0], [2.0, 0.0]])
    1.0
    """
    e = offsets(positions)
    return float(np.sqrt(np.max(np.sum(e * e, axis=1))))


def diameter(positions: ArrayLike) -> float:
    """:math:`\\max_{i,j} \\lVert p_i - p_j \\rVert` (:func:`~fuzzynsb.swarm.kernel.pair_extremes`).

    >>> diameter([[0.0, 0.0], [3.0, 4.0], [1.0, 1.0]])
    5.0
    """
    return pair_extremes(np.asarray(positions, dtype=np.float64))[1]


#: A reading of the paper's "restricted area".
Reading = Literal["sum_sq", "max_radius", "diameter"]

#: The three readings of the "restricted area": name -> (quantity, compare with σ or σ²).
READINGS: dict[Reading, Callable[[ArrayLike], float]] = {
    "sum_sq": sum_sq,
    "max_radius": max_radius,
    "diameter": diameter,
}


def readings(positions: ArrayLike) -> dict[Reading, float]:
    """The value of each reading (:data:`READINGS`) at a configuration.

    >>> readings([[0.0, 0.0], [2.0, 0.0]])
    {'sum_sq': 2.0, 'max_radius': 1.0, 'diameter': 2.0}
    """
    return {name: fn(positions) for name, fn in READINGS.items()}


def reading_limit(name: Reading, sigma: float) -> float:
    """The limit of reading ``name``: :math:`\\sigma^2` for ``sum_sq``, else :math:`\\sigma`.

    >>> reading_limit("sum_sq", 3.0), reading_limit("diameter", 3.0)
    (9.0, 3.0)
    """
    return sigma * sigma if name == "sum_sq" else sigma


def reading_values(positions: ArrayLike, sigma: float) -> dict[str, tuple[float, float, bool]]:
    """Each reading's (value, limit, holds) for a configuration.

    ``sum_sq`` is compared with :math:`\\sigma^2`, the other two with :math:`\\sigma`.

    >>> v = reading_values([[0.0, 0.0], [2.0, 0.0]], 1.5)
    >>> v["sum_sq"], v["max_radius"][2], v["diameter"][2]
    ((2.0, 2.25, True), True, False)
    """
    out: dict[str, tuple[float, float, bool]] = {}
    for name, value in readings(positions).items():
        limit = reading_limit(name, sigma)
        out[name] = (value, limit, value <= limit)
    return out


def vdot(
    positions: ArrayLike, force: Callable[[NDArray[np.float64]], ArrayLike], distance: float
) -> float:
    """:math:`\\dot V = -\\tfrac12 \\sum_i \\sum_{j \\ne i} F(s_{ij} - d)\\, s_{ij}`.

    The closed form of eq. (14) (proved in :mod:`fuzzynsb.theory.symbolic`), evaluated over pairs
    :math:`i < j` so each pair counts once, by :func:`fuzzynsb.swarm.kernel.pair_energy`
    (compiled for a design's force, memory :math:`O(N)`).

    Parameters
    ----------
    positions:
        ``(N, n)`` positions.
    force:
        :math:`F`, vectorised.
    distance:
        :math:`d`.

    Examples
    --------
    >>> round(vdot([[0.0], [4.0]], lambda u: 0.1 * np.asarray(u), 10.0), 12)
    2.4
    """
    return -pair_energy(np.asarray(positions, dtype=np.float64), force, distance)
