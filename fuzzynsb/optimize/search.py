r"""Search output centres that minimise the certified radius :math:`R^*(N)` (``fuzzynsb optimize``).

The decision variables are the output centres :math:`a_k` (the input sets, hence the peaks
:math:`u_k`, stay fixed). For a centre-average design

.. math::

    F(u) = \sum_k a_k\, w_k(u), \qquad w_k(u) = \frac{\mu_{B_k}(u)}{\sum_j \mu_{B_j}(u)},

so :math:`F(u)` is *linear* in :math:`a` for every fixed :math:`u` (the weights do not depend
on :math:`a`), and so is :math:`g(s) = F(s-d)/s` for every fixed :math:`s`.

``objective="corrected"`` (default). For a fixed radius :math:`R` the conditions of the
one-cell certificate of :mod:`fuzzynsb.bounds.farthest` (cell :math:`[R, \infty)`, supporting line
:math:`\alpha + \kappa t/R`):

.. math::

    F(s-d) - \alpha - \kappa s/R \ge 0, \quad
    s F(s-d) - 2R\alpha - \kappa s^2/R \ge 0 \quad (0 \le s \le 2R), \qquad
    F(s-d) - \alpha - 2\kappa \ge 0 \quad (s \ge 2R),

are linear in :math:`(a, \alpha, \kappa)`; sampled on a grid of :math:`s` they form a linear
programme that maximises the margin :math:`\mu = (N-1)\alpha + N\kappa` together with the
design constraints. Bisection over :math:`R` finds the smallest :math:`R` with
:math:`\mu > 0`. That LP is only a *proposal*: the proposed centres are rounded to short
decimals, written as a rules file, parsed back exactly as ``fuzzynsb verify`` parses a file,
and certified by :func:`fuzzynsb.bounds.farthest.certify_radius` plus
:func:`fuzzynsb.bounds.farthest.check_certificate`. Only that certified number is reported as
:math:`R^*`; if it is not below the input's certified :math:`R^*` (and the input satisfies
the constraints), the input design is returned unchanged.

``objective="paper"`` minimises the paper's
:math:`\sigma = d\sqrt{|A_{\min}|/(2N\alpha)}` (for comparison only), a linear-fractional
programme solved exactly by the Charnes--Cooper transformation.

Design constraints (all linear in :math:`a`, and checked *exactly* on the written file by
:func:`check_constraints`): the sign conditions of eq. (4) with a margin, a non-decreasing
:math:`F` (and non-decreasing centres), :math:`|A_{\min}|, A_{\max} \le` ``max_force``,
:math:`F(-d/2) \le -` ``min_repulsion`` and optionally :math:`F'(0^\pm) \ge` ``min_slope``.
The proofs are in ``docs/optimize.rst``.

Examples
--------
>>> from fuzzynsb.fuzzy.design import build_design
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> des = build_design(partition_spec(
...     [-10, -6, -3, 0, 10, 25, 50], [-1, -0.6, -0.3, 0, 0.2, 0.5, 1], distance=10))
>>> res = optimize_design(des, options=OptimizeOptions(robots=30))
>>> res.status, res.after.bound < res.before.bound, res.after.checked
('improved', True, True)
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.bounds import RadiusCertificate, certify_radius, check_certificate
from fuzzynsb.errors import OptimizationError, RuleFileError
from fuzzynsb.fuzzy.constants import derive_constants, fraction_str
from fuzzynsb.fuzzy.design import Design, build_design, membership, membership_exact
from fuzzynsb.fuzzy.rules import RuleSpec, input_knots, parse_rules, spec_to_dict, spec_to_yaml
from fuzzynsb.io.yamldoc import parse_yaml_text
from fuzzynsb.optimize.options import (
    CONSTRAINT_NAMES,
    OBJECTIVES,
    Objective,
    OptimizeOptions,
)
from fuzzynsb.theory.paper import paper_bound

__all__ = [
    "ConstraintCheck",
    "Constraints",
    "DesignSummary",
    "OptimizeResult",
    "check_constraints",
    "force_weights",
    "optimize_design",
    "resolve_constraints",
    "summarize",
    "with_centers",
]

FloatArray = NDArray[np.float64]
Status = Literal["improved", "input-kept", "infeasible", "not-proved"]

# --------------------------------------------------------------------------- the linear model


def _check_optimisable(design: Design) -> None:
    spec = design.spec
    if design.pieces is None:
        raise RuleFileError(
            f"cannot optimise: {design.pieces_reason}; the certified radius needs an exact "
            "description of F",
            file=spec.source,
            key="defuzzify" if spec.defuzzify != "center-average" else "input.terms",
            expected="defuzzify: center-average with piecewise-linear (trimf/trapmf) input sets",
        )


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


def _exact_weights(spec: RuleSpec, u: Fraction) -> list[Fraction]:
    lo, hi = spec.input.universe_exact
    x = min(max(u, lo), hi)
    mu = [membership_exact(t, x) for t in spec.input.terms]
    total = sum(mu, Fraction(0))
    return [m / total for m in mu]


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
class Constraints:
    """Resolved design constraints (floats for the LP, exact rationals for the checks).

    Attributes
    ----------
    max_force, min_repulsion, min_slope, sign_margin:
        As in :class:`OptimizeOptions`, with the defaults filled in (``min_slope`` may be
        ``None``: not imposed).
    exact:
        The same values as :class:`~fractions.Fraction` (keys as the attributes).
    defaults:
        Names of the values that were derived from the input design.
    """

    max_force: float
    min_repulsion: float
    min_slope: float | None
    sign_margin: float
    exact: dict[str, Fraction]
    defaults: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping."""
        return {
            "max_force": self.max_force,
            "min_repulsion": self.min_repulsion,
            "min_slope": self.min_slope,
            "sign_margin": self.sign_margin,
            "defaults": list(self.defaults),
        }


def _q(x: float) -> Fraction:
    return Fraction(repr(float(x)))


def resolve_constraints(design: Design, options: OptimizeOptions) -> Constraints:
    """Fill in the defaults of the constraint options from the input ``design``."""
    _check_optimisable(design)
    c = derive_constants(design)
    ex = c.exact
    if ex is None:  # pragma: no cover - pieces exist, so constants are exact
        raise OptimizationError("constants of the input are not exact")
    defaults: list[str] = []
    exact: dict[str, Fraction] = {}
    if options.max_force is None:
        exact["max_force"] = max(abs(ex.A_min), abs(ex.A_max))
        defaults.append("max_force")
    else:
        exact["max_force"] = _q(options.max_force)
    if options.min_repulsion is None:
        exact["min_repulsion"] = max(-design.force_exact(-design.distance_exact / 2), Fraction(0))
        defaults.append("min_repulsion")
    else:
        exact["min_repulsion"] = _q(options.min_repulsion)
    if options.sign_margin is None:
        exact["sign_margin"] = exact["max_force"] / 1000
        defaults.append("sign_margin")
    else:
        exact["sign_margin"] = _q(options.sign_margin)
    if options.min_slope is not None:
        exact["min_slope"] = _q(options.min_slope)
    for key in ("max_force", "sign_margin"):
        if exact[key] <= 0:
            raise OptimizationError(f"{key} must be positive, got {float(exact[key]):g}")
    return Constraints(
        max_force=float(exact["max_force"]),
        min_repulsion=float(exact["min_repulsion"]),
        min_slope=None if "min_slope" not in exact else float(exact["min_slope"]),
        sign_margin=float(exact["sign_margin"]),
        exact=exact,
        defaults=tuple(defaults),
    )


@dataclass(frozen=True)
class _Row:
    """Linear inequality ``coef @ a <= rhs`` (or ``==`` when ``eq``), in a named group."""

    group: str
    coef: FloatArray
    rhs: float
    eq: bool = False


class _Model:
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
    def _design_rows(self) -> list[_Row]:
        spec, K, nf, cons = self.spec, self.K, self.nf, self.cons
        eye = np.eye(K)
        rows: list[_Row] = []
        eps = cons.sign_margin
        # rounding headroom (second attempt only): written centres move by <= half a quantum
        slack = 4.0 * self.quantum(cons.max_force) if self.use_slack else 0.0
        for k in range(K):
            if k < nf:
                rows.append(_Row("sign", eye[k], -eps - slack))
            elif k == nf:
                rows.append(_Row("sign", eye[k], 0.0, eq=True))
            else:
                rows.append(_Row("sign", -eye[k], -eps - slack))
        wk = force_weights(spec, self.kf)
        w0 = force_weights(spec, [0.0])[0]
        if np.max(np.abs(w0 - eye[nf])) > 0:
            rows.append(_Row("sign", w0, 0.0, eq=True))
        neg = [i for i, x in enumerate(self.knots) if x < 0]
        pos = [i for i, x in enumerate(self.knots) if x > 0]
        rows.append(_Row("sign", wk[neg[-1]], -eps - slack))
        rows.append(_Row("sign", -wk[pos[0]], -eps - slack))
        for k in range(K - 1):
            rows.append(_Row("monotone", eye[k] - eye[k + 1], 0.0))
        for i in range(len(self.knots) - 1):
            diff = wk[i] - wk[i + 1]
            if np.max(np.abs(diff)) > 1e-15:
                rows.append(_Row("monotone", diff, 0.0))
        m = cons.max_force - slack
        for k in (0, K - 1):
            rows.append(_Row("max_force", eye[k], m))
            rows.append(_Row("max_force", -eye[k], m))
        for i in range(len(self.knots)):
            rows.append(_Row("max_force", wk[i], m))
            rows.append(_Row("max_force", -wk[i], m))
        wr = force_weights(spec, [-self.d / 2.0])[0]
        rows.append(_Row("min_repulsion", wr, -cons.min_repulsion - slack))
        if cons.min_slope is not None:
            r_minus, r_plus = _slope_rows(spec, self.knots)
            dl = float(-max(k for k in self.knots if k < 0))
            dr = float(min(k for k in self.knots if k > 0))
            rows.append(_Row("min_slope", -r_minus, -cons.min_slope - slack / dl))
            rows.append(_Row("min_slope", -r_plus, -cons.min_slope - slack / dr))
        names = [t.name for t in spec.input.terms]
        groups: dict[str, list[int]] = {}
        for k, name in enumerate(names):
            groups.setdefault(spec.consequent(name).name, []).append(k)
        for members in groups.values():
            for k in members[1:]:
                rows.append(_Row("shared_outputs", eye[members[0]] - eye[k], 0.0, eq=True))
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
        by: dict[tuple[str, bool], list[_Row]] = {}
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


# --------------------------------------------------------------------------- solving


@dataclass
class _SolveLog:
    solver: str
    solves: int = 0
    seconds: float = 0.0
    statuses: list[str] = field(default_factory=list)


def _solve(problem: Any, log: _SolveLog) -> str:
    import cvxpy as cp

    t0 = time.perf_counter()
    try:
        problem.solve(solver=log.solver)
    except cp.error.SolverError as exc:
        raise OptimizationError(f"solver {log.solver} failed: {exc}") from None
    finally:
        log.seconds += time.perf_counter() - t0
        log.solves += 1
    status = str(problem.status)
    log.statuses.append(status)
    return status


def _value(var: Any) -> FloatArray:
    """A solved variable's value (a solver that reports optimal without one is a failure)."""
    if var.value is None:
        raise OptimizationError("the solver reported success but returned no solution")
    out: FloatArray = np.asarray(var.value, dtype=np.float64)
    return out


_OK = ("optimal", "optimal_inaccurate")
# only a clean "infeasible" is reported as infeasible constraints (exit 1); an inaccurate
# infeasibility verdict is a solver failure (an error), never silently taken as a finding
_INFEASIBLE = ("infeasible",)


def _feasible(model: _Model, groups: Sequence[str], log: _SolveLog) -> bool:
    import cvxpy as cp

    a = cp.Variable(model.K)
    prob = cp.Problem(cp.Minimize(0), model.constraints(a, groups))
    status = _solve(prob, log)
    if status in _OK:
        return True
    if status in _INFEASIBLE:
        return False
    raise OptimizationError(f"solver {log.solver} returned status {status!r} (feasibility LP)")


def _conflict(model: _Model, log: _SolveLog) -> tuple[str, ...]:
    """An irreducible infeasible set of constraint groups (deletion filter)."""
    keep = list(model.groups())
    for g in list(keep):
        trial = [x for x in keep if x != g]
        if trial and not _feasible(model, trial, log):
            keep = trial
    return tuple(keep)


def _l1_to_input(model: _Model, a: Any) -> tuple[Any, list[Any]]:
    """``sum |a - a_input| / scale`` as a linear objective with auxiliary variables."""
    import cvxpy as cp

    a0 = np.array(model.design.centers)
    t = cp.Variable(model.K)
    return (np.ones(model.K) @ t) / model.scale, [t >= a - a0, t >= a0 - a]


def _margin_lp(
    model: _Model, radius: float, log: _SolveLog, *, keep: float | None = None
) -> tuple[float, FloatArray]:
    """Maximise the certificate margin ``mu`` at radius ``radius``; (mu / scale, centres).

    With ``keep``: instead minimise the L1 distance of the centres to the input's subject to
    ``mu / scale >= keep`` (a tie-break among the many optimal vertices).
    """
    import cvxpy as cp

    n = model.options.robots
    a = cp.Variable(model.K)
    alpha = cp.Variable()
    kappa = cp.Variable(nonneg=True)
    w, ca, cs = model.cert_rows(radius)
    mu: Any = ((n - 1) * alpha + n * kappa) / model.scale
    cons = [*model.constraints(a), w @ a - ca * alpha - cs * kappa >= 0]
    if keep is None:
        prob = cp.Problem(cp.Maximize(mu), cons)
    else:
        dist, extra = _l1_to_input(model, a)
        prob = cp.Problem(cp.Minimize(dist), [*cons, *extra, mu >= keep])
    status = _solve(prob, log)
    if status not in _OK:
        raise OptimizationError(
            f"solver {log.solver} returned status {status!r} for the margin LP at R = {radius:g}"
        )
    if keep is not None:
        return float(mu.value), _value(a)
    return float(prob.value), _value(a)


def _corrected(
    model: _Model, r_start: float | None, log: _SolveLog
) -> tuple[FloatArray | None, float | None, float | None]:
    """Bisection over R for the smallest sampled-feasible radius.

    Returns (centres, feasible radius, largest radius found infeasible or ``None``).
    """
    tol = 1e-9
    d = model.d
    hi = r_start if r_start is not None and r_start > 0 else d
    mu, a_hi = _margin_lp(model, hi, log)
    while mu <= tol:
        hi *= 2.0
        if hi > 1e6 * d:
            return None, None, hi / 2.0
        mu, a_hi = _margin_lp(model, hi, log)
    lo = 1e-3 * d
    mu_lo, a_lo = _margin_lp(model, lo, log)
    if mu_lo > tol:
        return a_lo, lo, None
    while hi - lo > model.options.rel_tol * hi:
        mid = 0.5 * (lo + hi)
        mu, a_mid = _margin_lp(model, mid, log)
        if mu > tol:
            hi, a_hi = mid, a_mid
        else:
            lo = mid
    # tie-break: among the designs keeping half of the margin at `hi`, the nearest to the input
    mu_hi, _ = _margin_lp(model, hi, log)
    _, a_hi = _margin_lp(model, hi, log, keep=0.5 * mu_hi)
    return a_hi, hi, lo


def _paper(model: _Model, log: _SolveLog) -> FloatArray:
    r"""Charnes--Cooper: minimise :math:`|A_{\min}|/G_{a\min}` as an LP in :math:`(y, \tau)`."""
    import cvxpy as cp

    spec, nf = model.spec, model.nf
    u = [float(x) for x in spec.peaks_exact]
    y = cp.Variable(model.K)
    tau = cp.Variable(nonneg=True)
    w_lo = force_weights(spec, [model.lo])[0]
    cons = model.constraints(y, tau=tau)
    for k in range(nf, 2 * nf):
        cons.append((y[k + 1] - y[k]) / (u[k + 1] - u[k]) >= 1.0)
    prob = cp.Problem(cp.Minimize(-(w_lo @ y)), cons)
    status = _solve(prob, log)
    if status not in _OK:
        raise OptimizationError(
            f"solver {log.solver} returned status {status!r} for the paper-sigma LP"
        )
    t = float(_value(tau))
    if not t > 0:
        raise OptimizationError("Charnes-Cooper LP returned tau = 0 (unbounded feasible set)")
    ratio = float(prob.value)  # the optimal |A_min| / G_amin
    # tie-break: the design nearest to the input (L1) with |A_min| <= ratio' * every slope
    a = cp.Variable(model.K)
    limit = ratio * (1.0 + 1e-7)
    cons = model.constraints(a)
    for k in range(nf, 2 * nf):
        cons.append(-(w_lo @ a) <= limit * (a[k + 1] - a[k]) / (u[k + 1] - u[k]))
    dist, extra = _l1_to_input(model, a)
    prob = cp.Problem(cp.Minimize(dist), [*cons, *extra])
    status = _solve(prob, log)
    if status not in _OK:
        raise OptimizationError(
            f"solver {log.solver} returned status {status!r} for the paper tie-break LP"
        )
    return _value(a)


# --------------------------------------------------------------------------- writing


def with_centers(
    spec: RuleSpec, centers: Sequence[Fraction], *, note: str | None = None
) -> RuleSpec:
    """The design ``spec`` with new output centres (input sets unchanged).

    The partition shorthand gets the new ``a`` list. In the full form every output set is
    *translated* so that its centre (peak, plateau middle or mean) lands on the new centre of
    the rules that fire it; shapes and widths are kept, and the output universe is widened if
    a centre would leave it. Rules that share an output set must get equal centres.

    Raises
    ------
    OptimizationError
        If two rules sharing one output set are given different centres.

    Examples
    --------
    >>> from fractions import Fraction as Q
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> s = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
    >>> with_centers(s, [Q(-1, 2), Q(0), Q(2)]).centers_exact
    (Fraction(-1, 2), Fraction(0, 1), Fraction(2, 1))
    """
    data = spec_to_dict(spec)
    if note is not None:
        data["description"] = f"{spec.description} [{note}]" if spec.description else note
    cs = [Fraction(c) for c in centers]
    if len(cs) != len(spec.input.terms):
        raise OptimizationError(f"{len(cs)} centres for {len(spec.input.terms)} input sets")
    if spec.form == "partition":
        data["partition"]["a"] = cs
    else:
        target: dict[str, Fraction] = {}
        for t, c in zip(spec.input.terms, cs, strict=True):
            name = spec.consequent(t.name).name
            if name in target and target[name] != c:
                raise OptimizationError(
                    f"rules sharing output set {name!r} were given different centres"
                )
            target[name] = c
        terms: dict[str, list[Any]] = {}
        peaks: list[Fraction] = []
        for ot in spec.output.terms:
            delta = target[ot.name] - ot.peak_exact if ot.name in target else Fraction(0)
            if ot.shape == "gaussmf":
                params = [ot.exact[0] + delta, ot.exact[1]]
            else:
                params = [x + delta for x in ot.exact]
            terms[ot.name] = [ot.shape, *params]
            peaks.append(ot.peak_exact + delta)
        lo, hi = spec.output.universe_exact
        data["output"]["terms"] = terms
        data["output"]["universe"] = [min(lo, *peaks), max(hi, *peaks)]
    return parse_rules(data, source=spec.source)


def _round_centers(a: FloatArray, model: _Model, digits: int | None = None) -> list[Fraction]:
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


# --------------------------------------------------------------------------- checks, summaries


@dataclass(frozen=True)
class ConstraintCheck:
    """One constraint evaluated exactly on a design.

    Attributes
    ----------
    name:
        Key of :data:`CONSTRAINT_NAMES`.
    holds:
        Whether it holds (exact rational arithmetic).
    detail:
        The numbers compared.
    """

    name: str
    holds: bool
    detail: str


def check_constraints(design: Design, cons: Constraints) -> tuple[ConstraintCheck, ...]:
    """Check every design constraint exactly on ``design`` (independent of the LP rows).

    Uses :func:`fuzzynsb.fuzzy.constants.derive_constants` (exact), the exact pieces of ``F`` and
    the one-sided derivatives :math:`(ps - qr)/(r u + s)^2` of the pieces at 0.
    """
    _check_optimisable(design)
    c = derive_constants(design)
    ex = c.exact
    if ex is None:  # pragma: no cover
        raise OptimizationError("constants are not exact")
    e = cons.exact
    nf = design.nf
    centers = ex.centers
    eps = e["sign_margin"]
    sign_ok = (
        c.conditions.eq4
        and all(x <= -eps for x in centers[:nf])
        and centers[nf] == 0
        and all(x >= eps for x in centers[nf + 1 :])
    )
    out = [
        ConstraintCheck(
            "sign",
            sign_ok,
            f"eq. (4) {'holds' if c.conditions.eq4 else 'fails'}; centres "
            f"a_1..a_Nf <= -{float(eps):g}, a_Nf+1 = 0, others >= {float(eps):g}",
        ),
        ConstraintCheck(
            "monotone",
            c.conditions.monotone and all(x <= y for x, y in itertools.pairwise(centers)),
            "F and the centres non-decreasing",
        ),
    ]
    big = max(abs(ex.A_min), abs(ex.A_max), abs(ex.a_first), abs(ex.a_last))
    out.append(
        ConstraintCheck(
            "max_force",
            big <= e["max_force"],
            f"max(|A_min|, A_max, |a_1|, |a_last|) = {float(big):.6g} <= {float(e['max_force']):g}",
        )
    )
    f_half = design.force_exact(-design.distance_exact / 2)
    out.append(
        ConstraintCheck(
            "min_repulsion",
            f_half <= -e["min_repulsion"],
            f"F(-d/2) = {float(f_half):.6g} <= -{float(e['min_repulsion']):g}",
        )
    )
    if "min_slope" in e:
        pieces = design.pieces or ()
        zero = Fraction(0)
        left = next(pc for pc in pieces if pc.lo < 0 <= pc.hi)
        right = next(pc for pc in pieces if pc.lo <= 0 < pc.hi)
        slopes = [(pc.p * pc.s - pc.q * pc.r) / (pc.r * zero + pc.s) ** 2 for pc in (left, right)]
        out.append(
            ConstraintCheck(
                "min_slope",
                min(slopes) >= e["min_slope"],
                f"F'(0-) = {float(slopes[0]):.6g}, F'(0+) = {float(slopes[1]):.6g} >= "
                f"{float(e['min_slope']):g}",
            )
        )
    return tuple(out)


@dataclass(frozen=True)
class DesignSummary:
    """Before/after figures of one design.

    Attributes
    ----------
    status:
        The certificate's status (``"proved"`` / ``"not-proved"``).
    bound, bound_exact:
        Certified :math:`R^*` (``None`` when not proved) and its exact value as a string.
    checked:
        Whether :func:`fuzzynsb.bounds.farthest.check_certificate` passed on this design.
    sigma:
        The paper's :math:`\\sigma` for the same :math:`N` (``None`` when undefined:
        :math:`\\alpha = \\min(G_{a\\min}, |A_{\\min}|) \\le 0`, e.g. a flat attraction
        segment).
    A_min, A_max, G_amin, alpha:
        The paper's constants (exact, as floats).
    centers:
        The output centres :math:`a_k` as exact strings.
    certificate:
        The certificate itself.
    """

    status: str
    bound: float | None
    bound_exact: str | None
    checked: bool
    sigma: float | None
    A_min: float
    A_max: float
    G_amin: float
    alpha: float
    centers: tuple[str, ...]
    certificate: RadiusCertificate = field(repr=False, compare=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (the certificate summarised by status, theorem and reason)."""
        return {
            "R_star": self.bound,
            "R_star_exact": self.bound_exact,
            "status": self.status,
            "checked": self.checked,
            "theorem": self.certificate.theorem,
            "reason": self.certificate.reason,
            "paper_sigma": self.sigma,
            "A_min": self.A_min,
            "A_max": self.A_max,
            "G_amin": self.G_amin,
            "alpha": self.alpha,
            "centers": list(self.centers),
        }


def summarize(design: Design, *, robots: int, dim: int = 2) -> DesignSummary:
    """Certify ``design`` (:func:`~fuzzynsb.bounds.farthest.certify_radius` and
    :func:`~fuzzynsb.bounds.farthest.check_certificate`, the path of ``fuzzynsb verify``) and
    collect the paper's constants and :math:`\\sigma`."""
    cert = certify_radius(design, robots=robots, dim=dim)
    checked = cert.status == "proved" and check_certificate(cert, design)
    c = derive_constants(design)
    pb = paper_bound(design, robots)
    sigma = pb.sigma if pb.status == "defined" and math.isfinite(pb.sigma) else None
    proved = cert.status == "proved" and checked
    return DesignSummary(
        status="proved" if proved else "not-proved",
        bound=cert.bound if proved else None,
        bound_exact=str(cert.bound_exact) if proved and cert.bound_exact is not None else None,
        checked=checked,
        sigma=sigma,
        A_min=c.A_min,
        A_max=c.A_max,
        G_amin=c.G_amin,
        alpha=c.alpha,
        centers=tuple(fraction_str(x) for x in design.spec.centers_exact),
        certificate=cert,
    )


# --------------------------------------------------------------------------- the result


@dataclass(frozen=True)
class OptimizeResult:
    """Result of :func:`optimize_design`.

    Attributes
    ----------
    status:
        ``"improved"`` (the certified objective fell), ``"input-kept"`` (no improvement, or
        the proposal could not be certified: the input is returned), ``"infeasible"`` (no
        design satisfies the constraints; see :attr:`conflict`) or ``"not-proved"`` (the
        input violates the constraints and no certified proposal was found).
    objective, robots, dim:
        What was optimised, for which :math:`N` and dimension.
    constraints:
        The resolved constraints.
    before, after:
        Certified summaries of the input and of the returned design (``after`` is ``None``
        when infeasible).
    spec, design, yaml:
        The returned design (the input's when kept), and the rules-file text to write.
    input_feasible:
        Whether the input satisfies the constraints (exact check).
    checks:
        Exact constraint checks of the returned design.
    conflict:
        For an infeasible problem: the constraint groups that cannot hold together.
    proposal_radius:
        The LP's own estimate of :math:`R` (corrected objective). *Not a bound*: the sampled
        LP is a heuristic; only :attr:`after` ``.bound`` is certified.
    lower_radius:
        Largest radius at which the sampled LP (no rounding headroom) was infeasible. The LP
        is a relaxation, so up to floating-point solver tolerances no admissible design
        (same input sets) has a certified :math:`R^*` below it (``docs/optimize.rst``); not
        certified itself.
    solver, solver_status, solver_time, solves:
        cvxpy solver, the last LP status, total solve time (s), number of LPs.
    elapsed:
        Wall time of the whole optimisation, certification included (s).
    message:
        One-paragraph human summary.
    """

    status: Status
    objective: Objective
    robots: int
    dim: int
    constraints: Constraints
    before: DesignSummary
    after: DesignSummary | None
    spec: RuleSpec | None
    design: Design | None
    yaml: str | None
    input_feasible: bool
    checks: tuple[ConstraintCheck, ...]
    conflict: tuple[str, ...]
    proposal_radius: float | None
    lower_radius: float | None
    solver: str
    solver_status: str
    solver_time: float
    solves: int
    elapsed: float
    message: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (``fuzzynsb optimize --json``)."""
        return {
            "status": self.status,
            "objective": self.objective,
            "robots": self.robots,
            "dim": self.dim,
            "constraints": self.constraints.to_dict(),
            "input_feasible": self.input_feasible,
            "before": self.before.to_dict(),
            "after": None if self.after is None else self.after.to_dict(),
            "checks": {c.name: {"holds": c.holds, "detail": c.detail} for c in self.checks},
            "conflict": [{"name": g, "text": CONSTRAINT_NAMES[g]} for g in self.conflict],
            "proposal_radius": self.proposal_radius,
            "lower_radius": self.lower_radius,
            "solver": {
                "name": self.solver,
                "status": self.solver_status,
                "time": self.solver_time,
                "solves": self.solves,
            },
            "elapsed": self.elapsed,
            "message": self.message,
        }


def _conflict_text(groups: Sequence[str], cons: Constraints, design: Design) -> str:
    parts = []
    for g in groups:
        text = CONSTRAINT_NAMES[g]
        if g == "max_force":
            text += f" (max_force = {cons.max_force:g})"
        elif g == "min_repulsion":
            text += f" (F({-design.distance / 2:g}) <= {-cons.min_repulsion:g})"
        elif g == "min_slope" and cons.min_slope is not None:
            text += f" (min_slope = {cons.min_slope:g})"
        elif g == "sign":
            text += f" (sign_margin = {cons.sign_margin:g})"
        parts.append(text)
    return "; ".join(parts)


def _better(objective: Objective, new: DesignSummary, old: DesignSummary) -> bool:
    if objective == "paper":
        return new.sigma is not None and (old.sigma is None or new.sigma < old.sigma)
    if new.bound is None:
        return False
    return old.bound is None or new.bound < old.bound


def _materialise(
    a: FloatArray, model: _Model, design: Design, cons: Constraints, digits: int | None = None
) -> tuple[RuleSpec, Design, str, tuple[ConstraintCheck, ...]]:
    """Round, write as rules-file text, parse it back as a file would be, check exactly."""
    centers = _round_centers(a, model, digits)
    opts = model.options
    note = f"optimised by fuzzynsb optimize: objective {opts.objective}, N = {opts.robots}"
    text = spec_to_yaml(with_centers(design.spec, centers, note=note))
    # re-parse the text exactly as `fuzzynsb verify FILE` parses the written file
    src = design.spec.source or Path("<optimized>")
    parsed = parse_rules(parse_yaml_text(text, src, error=RuleFileError))
    if parsed.centers_exact != tuple(centers):
        raise OptimizationError("the written centres do not parse back exactly")
    parsed_design = build_design(parsed)
    return parsed, parsed_design, text, check_constraints(parsed_design, cons)


_SNAP_TOL = 1e-6


def _snap(
    a: FloatArray,
    model: _Model,
    design: Design,
    cons: Constraints,
    cand: tuple[RuleSpec, Design, str, DesignSummary, tuple[ConstraintCheck, ...]],
) -> tuple[RuleSpec, Design, str, DesignSummary, tuple[ConstraintCheck, ...]]:
    """Shorter centres (3, 4, ... digits) if they keep every constraint and the objective.

    A shorter rounding is accepted when it passes the exact constraint checks and its
    *certified* objective is within a relative ``1e-6`` of the full-precision one.
    """
    opts = model.options
    best = cand[3]
    ref = best.bound if opts.objective == "corrected" else best.sigma
    if ref is None:
        return cand
    for digits in range(3, opts.digits):
        parsed, parsed_design, text, checks = _materialise(a, model, design, cons, digits)
        if not all(c.holds for c in checks):
            continue
        summ = summarize(parsed_design, robots=opts.robots, dim=opts.dim)
        val = summ.bound if opts.objective == "corrected" else summ.sigma
        if summ.status == "proved" and val is not None and val <= ref * (1 + _SNAP_TOL):
            return parsed, parsed_design, text, summ, checks
    return cand


def optimize_design(
    design: Design,
    *,
    options: OptimizeOptions | None = None,
    progress: Callable[[str], None] | None = None,
) -> OptimizeResult:
    """Optimise the output centres of ``design``; certify the result independently.

    Parameters
    ----------
    design:
        A centre-average design with piecewise-linear input sets (exact ``pieces``).
    options:
        See :class:`OptimizeOptions`.
    progress:
        Called with a short phase name (for a progress display); may be ``None``.

    Returns
    -------
    OptimizeResult
        Its :attr:`~OptimizeResult.after` summary is computed by ``certify_radius`` and
        ``check_certificate`` on the design parsed back from the rules-file text that is
        returned in :attr:`~OptimizeResult.yaml` -- never from the optimiser's own numbers.

    Raises
    ------
    RuleFileError
        If the design has no exact description (centroid or gaussian sets).
    OptimizationError
        On a solver failure (a status other than optimal/infeasible where one is expected),
        or if rounding broke a constraint.
    """
    opts = options or OptimizeOptions()
    if isinstance(opts.robots, bool) or not isinstance(opts.robots, int) or opts.robots < 2:
        raise OptimizationError(f"robots must be an integer >= 2, got {opts.robots!r}")
    if isinstance(opts.dim, bool) or not isinstance(opts.dim, int) or opts.dim < 1:
        raise OptimizationError(f"dim must be an integer >= 1, got {opts.dim!r}")
    if opts.objective not in OBJECTIVES:
        raise OptimizationError(f"objective must be one of {OBJECTIVES}, got {opts.objective!r}")
    t0 = time.perf_counter()
    step = progress or (lambda _msg: None)
    _check_optimisable(design)
    cons = resolve_constraints(design, opts)
    step("certify input")
    before = summarize(design, robots=opts.robots, dim=opts.dim)
    input_checks = check_constraints(design, cons)
    input_ok = all(c.holds for c in input_checks)
    model = _Model(design, cons, opts, slack=False)
    log = _SolveLog(solver=opts.solver)
    base: dict[str, Any] = {
        "objective": opts.objective,
        "robots": opts.robots,
        "dim": opts.dim,
        "constraints": cons,
        "before": before,
        "input_feasible": input_ok,
        "solver": opts.solver,
    }

    def finish(**kw: Any) -> OptimizeResult:
        return OptimizeResult(
            **base,
            solver_status=log.statuses[-1] if log.statuses else "not-run",
            solver_time=log.seconds,
            solves=log.solves,
            elapsed=time.perf_counter() - t0,
            **kw,
        )

    step("feasibility")
    if not _feasible(model, model.groups(), log):
        conflict = _conflict(model, log)
        return finish(
            status="infeasible",
            after=None,
            spec=None,
            design=None,
            yaml=None,
            checks=(),
            conflict=conflict,
            proposal_radius=None,
            lower_radius=None,
            message="infeasible: no design satisfies these constraints together: "
            + _conflict_text(conflict, cons, design),
        )
    step("optimise")
    cand: tuple[RuleSpec, Design, str, DesignSummary, tuple[ConstraintCheck, ...]] | None = None
    kept_reason = ""
    proposal: float | None = None
    lower: float | None = None
    built: tuple[RuleSpec, Design, str, tuple[ConstraintCheck, ...]] | None = None
    for m in (model, _Model(design, cons, opts, slack=True)):
        # first without rounding headroom (clean numbers); if rounding to `digits` broke an
        # exact constraint, once more with the constraints tightened by four quanta
        if opts.objective == "corrected":
            start = proposal if proposal is not None else (before.bound if input_ok else None)
            a, proposal, low = _corrected(m, start, log)
            if m is model:
                lower = low
        else:
            a = _paper(m, log)
        if a is None:
            kept_reason = "the sampled LP found no radius with a positive certificate margin"
            break
        built = _materialise(a, m, design, cons)
        if all(c.holds for c in built[3]):
            break
    if built is not None and not kept_reason:
        broken = [c.name for c in built[3] if not c.holds]
        if broken:
            raise OptimizationError(
                "rounding the optimiser's centres broke: "
                + ", ".join(CONSTRAINT_NAMES[b] for b in broken)
            )
        parsed, parsed_design, text, checks = built
        step("certify result")
        after = summarize(parsed_design, robots=opts.robots, dim=opts.dim)
        cand = (parsed, parsed_design, text, after, checks)
        if after.status == "proved" and a is not None:
            cand = _snap(a, m, design, cons, cand)
        if after.status != "proved":
            kept_reason = "the proposed design could not be certified"
        elif not _better(opts.objective, after, before):
            kept_reason = "the certified result is not better than the input"
    what = "R*" if opts.objective == "corrected" else "the paper's sigma"

    def returned(c: Any, status: str, message: str) -> OptimizeResult:
        parsed, parsed_design, text, after, checks = c
        return finish(
            status=status,
            after=after,
            spec=parsed,
            design=parsed_design,
            yaml=text,
            checks=checks,
            conflict=(),
            proposal_radius=proposal,
            lower_radius=lower,
            message=message,
        )

    if cand is not None and not kept_reason:
        old, new = _obj(before, opts.objective), _obj(cand[3], opts.objective)
        msg = f"improved: {what} {_fmt(old)} -> {_fmt(new)} (N = {opts.robots})"
        if not input_ok:
            msg += "; note: the input itself violates the constraints"
        return returned(cand, "improved", msg)
    if input_ok:
        kept = (design.spec, design, spec_to_yaml(design.spec), before, input_checks)
        msg = f"input kept: {kept_reason}; the input design is returned unchanged"
        return returned(kept, "input-kept", msg)
    if cand is not None and cand[3].status == "proved":
        msg = (
            f"the input violates the constraints, so the constrained optimum is returned "
            f"({kept_reason}: {what} {_fmt(_obj(before, opts.objective))} -> "
            f"{_fmt(_obj(cand[3], opts.objective))})"
        )
        return returned(cand, "improved", msg)
    return finish(
        status="not-proved",
        after=None if cand is None else cand[3],
        spec=None,
        design=None,
        yaml=None,
        checks=() if cand is None else cand[4],
        conflict=(),
        proposal_radius=proposal,
        lower_radius=lower,
        message=f"not proved: {kept_reason}, and the input violates the constraints",
    )


def _obj(s: DesignSummary, objective: Objective) -> float | None:
    return s.bound if objective == "corrected" else s.sigma


def _fmt(x: float | None) -> str:
    return "not proved" if x is None else f"{x:.6g}"
