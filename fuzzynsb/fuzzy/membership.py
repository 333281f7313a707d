"""Fuzzy sets (:class:`Term`) and their membership functions, in floats and exact rationals.

The float versions match :func:`skfuzzy.trimf`, :func:`skfuzzy.trapmf` and
:func:`skfuzzy.gaussmf` exactly, including degenerate shoulders (``a == b``); the exact
version follows the same edge conventions at rational points. Both the parser (coverage
checks) and the inference system use this one module.

>>> from fractions import Fraction
>>> t = Term("t", "trimf", (0.0, 1.0, 3.0), (Fraction(0), Fraction(1), Fraction(3)))
>>> membership(t, [0.5, 1.0, 2.0]).tolist(), membership_exact(t, Fraction(2))
([0.5, 1.0, 0.5], Fraction(1, 2))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["SHAPES", "Term", "membership", "membership_exact"]

FloatArray = NDArray[np.float64]

#: Membership shapes and their parameter names (scikit-fuzzy's meaning).
SHAPES: dict[str, tuple[str, ...]] = {
    "trimf": ("a", "b", "c"),
    "trapmf": ("a", "b", "c", "d"),
    "gaussmf": ("mean", "sigma"),
}


@dataclass(frozen=True)
class Term:
    """One fuzzy set.

    Attributes
    ----------
    name:
        Label used by the rules.
    shape:
        ``trimf``, ``trapmf`` or ``gaussmf``.
    params:
        Parameters as floats, in scikit-fuzzy's order.
    exact:
        The same parameters as exact rationals, read from the file's text.
    line:
        Line of the definition in the file, if known.
    """

    name: str
    shape: str
    params: tuple[float, ...]
    exact: tuple[Fraction, ...]
    line: int | None = field(default=None, compare=False)

    @property
    def peak_exact(self) -> Fraction:
        """Peak (trimf), middle of the plateau (trapmf) or mean (gaussmf), exactly."""
        if self.shape == "trimf":
            return self.exact[1]
        if self.shape == "trapmf":
            return (self.exact[1] + self.exact[2]) / 2
        return self.exact[0]

    @property
    def peak(self) -> float:
        """:attr:`peak_exact` as a float."""
        return float(self.peak_exact)

    @property
    def piecewise_linear(self) -> bool:
        """Whether the membership function is piecewise linear."""
        return self.shape in ("trimf", "trapmf")


def membership(term: Term, x: ArrayLike) -> FloatArray:
    """Membership of ``x`` (any shape) in ``term``, with scikit-fuzzy's conventions."""
    xs = np.asarray(x, dtype=np.float64)
    p = term.params
    if term.shape == "gaussmf":
        mean, sigma = p
        out: FloatArray = np.exp(-((xs - mean) ** 2) / (2.0 * sigma**2))
        return out
    if term.shape == "trimf":
        return _trimf(xs, *p)
    a, b, c, d = p
    y = np.ones_like(xs)
    y = np.where(xs <= b, _trimf(xs, a, b, b), y)
    y = np.where(xs >= c, _trimf(xs, c, c, d), y)
    return np.where((xs < a) | (xs > d), 0.0, y)


def _trimf(x: FloatArray, a: float, b: float, c: float) -> FloatArray:
    y = np.zeros_like(x)
    if a != b:
        y = np.where((a < x) & (x < b), (x - a) / (b - a), y)
    if b != c:
        y = np.where((b < x) & (x < c), (c - x) / (c - b), y)
    return np.where(x == b, 1.0, y)


def membership_exact(term: Term, x: Fraction) -> Fraction:
    """Exact membership of a piecewise-linear term at a rational point.

    Raises
    ------
    ValueError
        For a ``gaussmf`` term (not rational).
    """
    p = term.exact
    if term.shape == "trimf":
        a, b, c = p
        if x == b:
            return Fraction(1)
        if a < x < b:
            return (x - a) / (b - a)
        if b < x < c:
            return (c - x) / (c - b)
        return Fraction(0)
    if term.shape != "trapmf":
        raise ValueError(f"{term.shape} has no exact rational membership")
    a, b, c, d = p
    if x < a or x > d:
        return Fraction(0)
    if b <= x <= c:
        return Fraction(1)
    if x <= b:
        return Fraction(1) if x == b else ((x - a) / (b - a) if a < x else Fraction(0))
    return Fraction(1) if x == c else ((d - x) / (d - c) if x < d else Fraction(0))
