r"""The optimiser's linear model: everything that is linear in the output centres.

For a centre-average design :math:`F(u) = \sum_k a_k w_k(u)` with weights :math:`w_k` that do
not depend on the centres (:func:`force_weights`), so the design constraints and the sampled
certificate conditions are linear rows in :math:`a` (``docs/optimize.rst``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.fuzzy.design import Design, membership, membership_exact
from fuzzynsb.fuzzy.spec import RuleSpec, input_knots
from fuzzynsb.optimize.constraints import Constraints
from fuzzynsb.optimize.options import OptimizeOptions

__all__ = ["FloatArray", "LinearModel", "Row", "force_weights", "round_centers"]

FloatArray = NDArray[np.float64]


def force_weights(spec: RuleSpec, u: Sequence[float] | FloatArray) -> FloatArray:
    r"""The weights :math:`w_k(u)` with :math:`F(u) = \sum_k a_k w_k(u)` (centre-average).

    Inputs are clipped to the input universe, as :meth:`fuzzynsb.fuzzy.design.Design.force` does.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(u), 2 Nf + 1)``; column ``k`` belongs to the ``k``-th input set.

    Examples
    --------
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> force_weights(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10), [-5.0]).tolist()
    [[0.5, 0.5, 0.0]]
    """
    lo, hi = spec.input.universe
    x = np.clip(np.asarray(u, dtype=np.float64).reshape(-1), lo, hi)
    mu = np.stack([membership(t, x) for t in spec.input.terms], axis=1)
    total = mu.sum(axis=1, keepdims=True)
    out: FloatArray = mu / total
    return out


def _knots(spec: RuleSpec) -> list[Fraction]:
    """Breakpoints of every input membership (with the universe ends, 0 and -d).

    Between consecutive knots every membership is affine, so for *every* choice of centres
    :math:`F` is linear-fractional there (the merged :attr:`~fuzzynsb.fuzzy.design.Design.pieces` of
    one design may have fewer breakpoints; the optimiser needs the ones valid for all).
    """
    return input_knots(spec.input, Fraction(0), -spec.distance_exact)


def _slope_rows(spec: RuleSpec, knots: Sequence[Fraction]) -> tuple[FloatArray, FloatArray]:
    """Rows ``r`` with ``F'(0-) = r_minus @ a`` and ``F'(0+) = r_plus @ a``."""
    zero = Fraction(0)
    left = max(k for k in knots if k < 0)
    right = min(k for k in knots if k > 0)
    rows: list[FloatArray] = []
    for x0, x1, at in ((left, zero, zero), (zero, right, zero)):
        t1, t2 = x0 + (x1 - x0) / 3, x0 + 2 * (x1 - x0) / 3
        m1 = [membership_exact(t, t1) for t in spec.input.terms]
        m2 = [membership_exact(t, t2) for t in spec.input.terms]
        slope = [(b - a) / (t2 - t1) for a, b in zip(m1, m2, strict=True)]
        val = [a + sl * (at - t1) for a, sl in zip(m1, slope, strict=True)]
        tot, dtot = sum(val, zero), sum(slope, zero)
        rows.append(
            np.array(
                [
                    float((sl * tot - v * dtot) / (tot * tot))
                    for v, sl in zip(val, slope, strict=True)
                ]
            )
        )
    return rows[0], rows[1]


@dataclass(frozen=True)
class Row:
    """Linear inequality ``coef @ a <= rhs`` (or ``==`` when ``eq``), in a named group."""

    group: str
    coef: FloatArray
    rhs: float
    eq: bool = False


class LinearModel:
    """Everything linear in the centres: design constraints and certificate rows."""

    def __init__(
        self, design: Design, cons: Constraints, options: OptimizeOptions, *, slack: bool
    ) -> None:
        self.design = design
        self.use_slack = slack
        self.spec = design.spec
        self.cons = cons
        self.options = options
        spec = self.spec
        self.K = len(spec.input.terms)
        self.nf = spec.nf
        self.d = design.distance
        self.knots = _knots(design.spec)
        self.kf = np.array([float(k) for k in self.knots])
        self.lo, self.hi = design.universe
        self.rows = self._design_rows()
        self.scale = cons.max_force

    # ---- design constraints
    def _design_rows(self) -> list[Row]:
        spec, K, nf, cons = self.spec, self.K, self.nf, self.cons
        eye = np.eye(K)
        rows: list[Row] = []
        eps = cons.sign_margin
        # rounding headroom (second attempt only): written centres move by <= half a quantum
        slack = 4.0 * self.quantum(cons.max_force) if self.use_slack else 0.0
        for k in range(K):
            if k < nf:
                rows.append(Row("sign", eye[k], -eps - slack))
            elif k == nf:
                rows.append(Row("sign", eye[k], 0.0, eq=True))
            else:
                rows.append(Row("sign", -eye[k], -eps - slack))
        wk = force_weights(spec, self.kf)
        w0 = force_weights(spec, [0.0])[0]
        if np.max(np.abs(w0 - eye[nf])) > 0:
            rows.append(Row("sign", w0, 0.0, eq=True))
        neg = [i for i, x in enumerate(self.knots) if x < 0]
        pos = [i for i, x in enumerate(self.knots) if x > 0]
        rows.append(Row("sign", wk[neg[-1]], -eps - slack))
        rows.append(Row("sign", -wk[pos[0]], -eps - slack))
        for k in range(K - 1):
            rows.append(Row("monotone", eye[k] - eye[k + 1], 0.0))
        for i in range(len(self.knots) - 1):
            diff = wk[i] - wk[i + 1]
            if np.max(np.abs(diff)) > 1e-15:
                rows.append(Row("monotone", diff, 0.0))
        m = cons.max_force - slack
        for k in (0, K - 1):
            rows.append(Row("max_force", eye[k], m))
            rows.append(Row("max_force", -eye[k], m))
        for i in range(len(self.knots)):
            rows.append(Row("max_force", wk[i], m))
            rows.append(Row("max_force", -wk[i], m))
        wr = force_weights(spec, [-self.d / 2.0])[0]
        rows.append(Row("min_repulsion", wr, -cons.min_repulsion - slack))
        if cons.min_slope is not None:
            r_minus, r_plus = _slope_rows(spec, self.knots)
            dl = float(-max(k for k in self.knots if k < 0))
            dr = float(min(k for k in self.knots if k > 0))
            rows.append(Row("min_slope", -r_minus, -cons.min_slope - slack / dl))
            rows.append(Row("min_slope", -r_plus, -cons.min_slope - slack / dr))
        names = [t.name for t in spec.input.terms]
        groups: dict[str, list[int]] = {}
        for k, name in enumerate(names):
            groups.setdefault(spec.consequent(name).name, []).append(k)
        for members in groups.values():
            for k in members[1:]:
                rows.append(Row("shared_outputs", eye[members[0]] - eye[k], 0.0, eq=True))
        return rows

    def quantum_exact(self, scale: float, digits: int | None = None) -> Fraction:
        """Rounding step of the written centres: ``10**(e - digits + 1)``, ``e`` = exponent."""
        dig = self.options.digits if digits is None else digits
        return Fraction(10) ** (math.floor(math.log10(scale)) - dig + 1)

    def quantum(self, scale: float) -> float:
        """:meth:`quantum_exact` as a float."""
        return float(self.quantum_exact(scale))

    def groups(self) -> tuple[str, ...]:
        seen: list[str] = []
        for r in self.rows:
            if r.group not in seen:
                seen.append(r.group)
        return tuple(seen)

    def constraints(
        self, a: Any, groups: Sequence[str] | None = None, tau: Any = None
    ) -> list[Any]:
        """cvxpy constraints ``coef @ a <= rhs * tau`` (``tau`` = 1 unless homogenised)."""
        out: list[Any] = []
        use = set(self.groups() if groups is None else groups)
        by: dict[tuple[str, bool], list[Row]] = {}
        for r in self.rows:
            if r.group in use:
                by.setdefault((r.group, r.eq), []).append(r)
        for (_, eq), rows in by.items():
            mat = np.array([r.coef for r in rows])
            rhs = np.array([r.rhs for r in rows])
            lhs = mat @ a
            rr = rhs if tau is None else rhs * tau
            out.append(lhs == rr if eq else lhs <= rr)
        return out

    # ---- certificate rows for the tail cell [R, inf)
    def cert_rows(self, radius: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Rows ``W a - alpha - c kappa >= 0`` (returns ``W``, ``ca`` (alpha coef), ``c``)."""
        d, two_r = self.d, 2.0 * radius
        sk = self.kf + d  # knots in the variable s
        edges = np.unique(np.concatenate([[0.0], sk[(sk > 0) & (sk < two_r)], [two_r]]))
        pts: list[FloatArray] = []
        n = self.options.samples
        for a0, b0 in itertools.pairwise(edges):
            pts.append(np.linspace(a0, b0, n + 2))
        s = np.unique(np.concatenate(pts))
        w = force_weights(self.spec, s - d)
        mats = [w]
        ca = [np.ones_like(s)]
        cs = [s / radius]
        if self.options.dim >= 2:
            # (s F - 2 R alpha - kappa s^2 / R) / (2R) >= 0
            mats.append(w * (s / two_r)[:, None])
            ca.append(np.ones_like(s))
            cs.append(s * s / (two_r * radius))
        s3 = np.unique(np.concatenate([[two_r], sk[sk > two_r]]))
        mats.append(force_weights(self.spec, s3 - d))
        ca.append(np.ones_like(s3))
        cs.append(np.full_like(s3, 2.0))
        return np.vstack(mats), np.concatenate(ca), np.concatenate(cs)


def round_centers(a: FloatArray, model: LinearModel, digits: int | None = None) -> list[Fraction]:
    """Centres rounded to the model's quantum, the middle one 0, shared sets kept equal."""
    q = model.quantum_exact(model.cons.max_force, digits)
    out = [Fraction(round(Fraction(float(x)) / q)) * q for x in a]
    out[model.nf] = Fraction(0)
    # shared output sets: one value per group (the first member's)
    spec = model.spec
    first: dict[str, int] = {}
    for k, t in enumerate(spec.input.terms):
        name = spec.consequent(t.name).name
        if name in first:
            out[k] = out[first[name]]
        else:
            first[name] = k
    return out
