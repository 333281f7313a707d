r"""The fuzzy inference system: scikit-fuzzy objects and a compiled evaluator ``F(u)``.

A :class:`Design` wraps a validated :class:`~fuzzynsb.fuzzy.spec.RuleSpec` and evaluates the force
:math:`F(u)` on numpy arrays of any shape, without a Python loop over elements.

``defuzzify: center-average`` is the paper's eq. (3):

.. math::

    F(u) = \frac{\sum_k a_k\,\mu_{B_k}(u)}{\sum_k \mu_{B_k}(u)},

with :math:`a_k` the centre of the output set that the rule of :math:`B_k` fires. When every
input set is piecewise linear, each membership is linear between consecutive breakpoints, so
:math:`F` is *piecewise linear-fractional*; :attr:`Design.pieces` holds that description in
exact rational arithmetic (for a partition of unity it is the piecewise-linear interpolation
through :math:`(u_k, a_k)`), and the compiled evaluator uses it.

``defuzzify: centroid`` reproduces scikit-fuzzy's Mamdani engine (min implication, max
aggregation, centroid) on the discrete universes of the file, vectorised
(:mod:`fuzzynsb.fuzzy.centroid`).

**Saturation.** Inputs outside the input universe :math:`[\alpha_b, \beta_b]` are clipped to
it before evaluation, so :math:`F(u) = F(\alpha_b)` for :math:`u < \alpha_b` and
:math:`F(u) = F(\beta_b)` for :math:`u > \beta_b` (scikit-fuzzy's ``clip_to_bounds``).

Examples
--------
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> d = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
>>> d.force([-20.0, -5.0, 0.0, 2.5, 99.0]).tolist()
[-1.0, -0.5, 0.0, 0.25, 1.0]
>>> len(d.pieces), d.pieces[0].p, d.pieces[0].r  # F(u) = u/10: one affine piece
(1, Fraction(1, 10), Fraction(0, 1))
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.centroid import CentroidSystem, compile_centroid
from fuzzynsb.fuzzy.membership import membership, membership_exact
from fuzzynsb.fuzzy.rules import load_rules
from fuzzynsb.fuzzy.spec import RuleSpec, input_knots
from fuzzynsb.io.html import html_table

__all__ = [
    "Design",
    "Piece",
    "build_design",
    "centroid_system",
    "control_system",
    "load_design",
    "membership",
    "membership_exact",
    "sampled_universe",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Piece:
    r"""One piece of an exact piecewise linear-fractional force.

    On :math:`[lo, hi]`, :math:`F(u) = (p u + q)/(r u + s)` with :math:`r u + s > 0`.
    """

    lo: Fraction
    hi: Fraction
    p: Fraction
    q: Fraction
    r: Fraction
    s: Fraction

    def __call__(self, u: Fraction) -> Fraction:
        """Exact value at ``u`` (meant for ``lo <= u <= hi``)."""
        return (self.p * u + self.q) / (self.r * u + self.s)

    @property
    def linear(self) -> bool:
        """Whether the piece is affine (denominator constant)."""
        return self.r == 0


def sampled_universe(lo: float, hi: float, points: int) -> FloatArray:
    """The discrete universe handed to scikit-fuzzy: ``np.linspace(lo, hi, points)``."""
    return np.linspace(lo, hi, points)


# --------------------------------------------------------------------------- exact pieces


def _exact_pieces(spec: RuleSpec) -> tuple[tuple[Piece, ...] | None, str]:
    """Exact piecewise linear-fractional description of eq. (3), or ``None`` with a reason."""
    if spec.defuzzify != "center-average":
        return None, "defuzzify is centroid: F has no closed rational form"
    terms = spec.input.terms
    if not all(t.piecewise_linear for t in terms):
        return None, "an input set is not piecewise linear (gaussmf)"
    centers = spec.centers_exact
    knots = input_knots(spec.input, Fraction(0), -spec.distance_exact)

    def num_den(x: Fraction) -> tuple[Fraction, Fraction]:
        mus = [membership_exact(t, x) for t in terms]
        return sum((a * m for a, m in zip(centers, mus, strict=True)), Fraction(0)), sum(
            mus, Fraction(0)
        )

    pieces: list[Piece] = []
    for x0, x1 in itertools.pairwise(knots):
        t1, t2 = x0 + (x1 - x0) / 3, x0 + 2 * (x1 - x0) / 3
        n1, d1 = num_den(t1)
        n2, d2 = num_den(t2)
        h = t2 - t1
        p, r = (n2 - n1) / h, (d2 - d1) / h
        q, s = n1 - p * t1, d1 - r * t1
        piece = Piece(x0, x1, p, q, r, s)
        # continuity: the closed-interval formula must give the true values at both ends
        for x in (x0, x1):
            n, d = num_den(x)
            if r * x + s <= 0 or n / d != piece(x):
                return None, f"F is discontinuous at u = {float(x):g}"
        pieces.append(piece)
    return _merge(pieces), ""


def _merge(pieces: list[Piece]) -> tuple[Piece, ...]:
    """Merge neighbours with the same formula (normalised so that the denominator is monic)."""

    def key(pc: Piece) -> tuple[Fraction, Fraction, Fraction, Fraction]:
        scale = pc.s if pc.r == 0 else pc.r
        return (pc.p / scale, pc.q / scale, pc.r / scale, pc.s / scale)

    out: list[Piece] = []
    for pc in pieces:
        if out and key(out[-1]) == key(pc):
            prev = out[-1]
            out[-1] = Piece(prev.lo, pc.hi, prev.p, prev.q, prev.r, prev.s)
        else:
            out.append(pc)
    return tuple(out)


# --------------------------------------------------------------------------- evaluators


def _compile_pieces(pieces: tuple[Piece, ...]) -> Callable[[FloatArray], FloatArray]:
    if all(pc.linear for pc in pieces):
        xs = np.array([float(pieces[0].lo)] + [float(pc.hi) for pc in pieces])
        ys = np.array([float(pieces[0](pieces[0].lo))] + [float(pc(pc.hi)) for pc in pieces])

        def interp(u: FloatArray) -> FloatArray:
            out: FloatArray = np.interp(u, xs, ys)
            return out

        return interp
    edges = np.array([float(pc.hi) for pc in pieces[:-1]])
    coef = np.array([[float(pc.p), float(pc.q), float(pc.r), float(pc.s)] for pc in pieces])

    def frac(u: FloatArray) -> FloatArray:
        idx = np.searchsorted(edges, u, side="left")
        c = coef[idx]
        out: FloatArray = (c[..., 0] * u + c[..., 1]) / (c[..., 2] * u + c[..., 3])
        return out

    return frac


def _compile_center_average(spec: RuleSpec) -> Callable[[FloatArray], FloatArray]:
    """Direct vectorised eq. (3) (used for gaussian sets and discontinuous designs)."""
    terms = spec.input.terms
    centers = np.array([float(c) for c in spec.centers_exact])

    def center_average(u: FloatArray) -> FloatArray:
        num = np.zeros_like(u)
        den = np.zeros_like(u)
        for t, a in zip(terms, centers, strict=True):
            m = membership(t, u)
            num += a * m
            den += m
        out: FloatArray = num / den
        return out

    return center_average


def centroid_system(spec: RuleSpec) -> CentroidSystem:
    """The sampled system scikit-fuzzy sees for a design (both universes and all sets sampled).

    The one place the samples are made: the evaluator (:func:`build_design`) and the certified
    lower envelope (:mod:`fuzzynsb.fuzzy.envelope`) read the same arrays.
    """
    uin = sampled_universe(*spec.input.universe, spec.input.points)
    uout = sampled_universe(*spec.output.universe, spec.output.points)
    out_names = spec.output.names
    return CentroidSystem(
        input_universe=uin,
        input_mfs=np.array([membership(t, uin) for t in spec.input.terms]),
        rule_output=tuple(out_names.index(spec.consequent(t.name).name) for t in spec.input.terms),
        output_universe=uout,
        output_mfs=np.array([membership(t, uout) for t in spec.output.terms]),
    )


def _compile_centroid(spec: RuleSpec) -> Callable[[FloatArray], FloatArray]:
    system = centroid_system(spec)
    try:
        fn = compile_centroid(system)
    except RuleFileError as exc:  # name the design file, not the internal arrays
        raise RuleFileError(
            exc.message, file=spec.source, key="rules", expected=exc.expected
        ) from None

    def centroid(u: FloatArray) -> FloatArray:
        return np.asarray(fn(u), dtype=np.float64)

    return centroid


@dataclass(frozen=True)
class Design:
    """A compiled design: the force ``F(u)``, the pair gain ``g(s)``, exact pieces.

    Build with :func:`build_design` or :func:`load_design`.

    Attributes
    ----------
    spec:
        The validated design file.
    pieces:
        Exact piecewise linear-fractional description of ``F`` on the input universe, or
        ``None`` (centroid, gaussian sets, or a discontinuous ``F``; see
        :attr:`pieces_reason`).
    pieces_reason:
        Why :attr:`pieces` is ``None`` (empty otherwise).
    """

    spec: RuleSpec
    pieces: tuple[Piece, ...] | None
    pieces_reason: str
    _evaluate: Callable[[FloatArray], FloatArray] = field(repr=False, compare=False)

    def _summary(self) -> list[tuple[str, object]]:
        spec = self.spec
        return [
            ("description", spec.description or "-"),
            ("d", f"{self.distance:g}"),
            ("sets", f"{2 * self.nf + 1} (Nf = {self.nf})"),
            ("defuzzify", spec.defuzzify),
            ("F", "exact rational pieces" if self.exact else f"numeric ({self.pieces_reason})"),
        ]

    def __repr__(self) -> str:
        """One line: what the design is, not its every set (``spec`` has those)."""
        name = f"{self.spec.description!r}, " if self.spec.description else ""
        kind = "exact" if self.exact else "numeric"
        return (
            f"Design({name}d={self.distance:g}, {2 * self.nf + 1} sets, {self.spec.defuzzify},"
            f" {kind})"
        )

    def _repr_html_(self) -> str:
        """The notebook view: a short table."""
        return html_table("fuzzynsb Design", self._summary())

    @property
    def distance(self) -> float:
        """Desired inter-robot distance ``d``."""
        return self.spec.distance

    @property
    def distance_exact(self) -> Fraction:
        """``d`` as an exact rational."""
        return self.spec.distance_exact

    @property
    def universe(self) -> tuple[float, float]:
        """Input universe ``(alpha_b, beta_b)``."""
        return self.spec.input.universe

    @property
    def nf(self) -> int:
        """``Nf``."""
        return self.spec.nf

    @property
    def peaks(self) -> tuple[float, ...]:
        """Peaks ``u_k`` of the input sets."""
        return tuple(float(x) for x in self.spec.peaks_exact)

    @property
    def centers(self) -> tuple[float, ...]:
        """Centres ``a_k`` of the consequents of the input sets, in input order."""
        return tuple(float(x) for x in self.spec.centers_exact)

    @property
    def exact(self) -> bool:
        """Whether an exact rational description of ``F`` is available."""
        return self.pieces is not None

    def force(self, u: ArrayLike) -> FloatArray:
        """``F(u)`` for an array of any shape (inputs clipped to the input universe)."""
        arr = np.asarray(u, dtype=np.float64)
        lo, hi = self.universe
        clipped = np.clip(arr, lo, hi)
        out = self._evaluate(clipped.reshape(-1)).reshape(arr.shape)
        return np.asarray(out, dtype=np.float64)

    def gain(self, s: ArrayLike) -> FloatArray:
        r"""Pair gain :math:`g(s) = F(s - d)/s` for distances :math:`s > 0`."""
        arr = np.asarray(s, dtype=np.float64)
        out: FloatArray = self.force(arr - self.distance) / arr
        return out

    def force_exact(self, u: Fraction) -> Fraction:
        """Exact ``F(u)`` from :attr:`pieces` (``ValueError`` if there are none)."""
        if self.pieces is None:
            raise ValueError(f"no exact description: {self.pieces_reason}")
        lo, hi = self.pieces[0].lo, self.pieces[-1].hi
        x = min(max(u, lo), hi)
        for pc in self.pieces:
            if pc.lo <= x <= pc.hi:
                return pc(x)
        raise ValueError(f"u = {u} outside the pieces")  # pragma: no cover

    def control_system(self) -> Any:
        """The scikit-fuzzy ``ControlSystem`` of this design (see :func:`control_system`)."""
        return control_system(self.spec)


def build_design(spec: RuleSpec) -> Design:
    """Compile a validated spec into a :class:`Design`."""
    pieces, reason = _exact_pieces(spec)
    if spec.defuzzify == "centroid":
        evaluate = _compile_centroid(spec)
    elif pieces is not None:
        evaluate = _compile_pieces(pieces)
    else:
        evaluate = _compile_center_average(spec)
    return Design(spec=spec, pieces=pieces, pieces_reason=reason, _evaluate=evaluate)


def load_design(path: str | Path) -> Design:
    """Read, validate and compile a ``rules.yaml`` file.

    Raises
    ------
    RuleFileError
        On any problem with the file.
    """
    return build_design(load_rules(path))


def control_system(spec: RuleSpec) -> Any:
    """Build scikit-fuzzy's ``Antecedent``/``Consequent``/``Rule``/``ControlSystem``.

    The antecedent is ``u`` and the consequent ``f``, on ``np.linspace`` universes with the
    file's ``points``; the consequent uses scikit-fuzzy's ``centroid`` defuzzification (it has
    no centre-average method: eq. (3) is evaluated by :class:`Design` itself).
    """
    import skfuzzy
    from skfuzzy import control as ctrl

    funcs = {"trimf": skfuzzy.trimf, "trapmf": skfuzzy.trapmf, "gaussmf": skfuzzy.gaussmf}
    u = ctrl.Antecedent(sampled_universe(*spec.input.universe, spec.input.points), "u")
    f = ctrl.Consequent(sampled_universe(*spec.output.universe, spec.output.points), "f")
    for var, terms in ((u, spec.input.terms), (f, spec.output.terms)):
        for t in terms:
            fn = funcs[t.shape]
            if t.shape == "gaussmf":
                var[t.name] = fn(var.universe, *t.params)
            else:
                var[t.name] = fn(var.universe, list(t.params))
    rules = [ctrl.Rule(u[a], f[b], label=f"{a}->{b}") for a, b in spec.rules]
    return ctrl.ControlSystem(rules)
