r"""The linear programmes of the optimiser, solved with cvxpy.

:func:`feasible` and :func:`find_conflict` decide whether the design constraints can hold
together; :func:`minimise_radius` bisects over :math:`R` for the smallest radius with a positive
certificate margin (the corrected objective); :func:`minimise_paper_sigma` minimises the paper's
:math:`\sigma` by the Charnes--Cooper transformation. Every result is a *proposal*: it is
certified afterwards on the written design (:mod:`fuzzynsb.optimize.search`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzynsb.errors import OptimizationError
from fuzzynsb.optimize.model import FloatArray, LinearModel, force_weights

__all__ = [
    "SolveLog",
    "designs_at",
    "feasible",
    "find_conflict",
    "minimise_paper_sigma",
    "minimise_radius",
]


@dataclass
class SolveLog:
    """Solver name, and the number, total time and statuses of the LPs solved so far."""

    solver: str
    solves: int = 0
    seconds: float = 0.0
    statuses: list[str] = field(default_factory=list)


def _solve(problem: Any, log: SolveLog) -> str:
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


def feasible(model: LinearModel, groups: Sequence[str], log: SolveLog) -> bool:
    import cvxpy as cp

    a = cp.Variable(model.K)
    prob = cp.Problem(cp.Minimize(0), model.constraints(a, groups))
    status = _solve(prob, log)
    if status in _OK:
        return True
    if status in _INFEASIBLE:
        return False
    raise OptimizationError(f"solver {log.solver} returned status {status!r} (feasibility LP)")


def find_conflict(model: LinearModel, log: SolveLog) -> tuple[str, ...]:
    """An irreducible infeasible set of constraint groups (deletion filter)."""
    keep = list(model.groups())
    for g in list(keep):
        trial = [x for x in keep if x != g]
        if trial and not feasible(model, trial, log):
            keep = trial
    return tuple(keep)


def _l1_to_input(model: LinearModel, a: Any) -> tuple[Any, list[Any]]:
    """``sum |a - a_input| / scale`` as a linear objective with auxiliary variables."""
    import cvxpy as cp

    a0 = np.array(model.design.centers)
    t = cp.Variable(model.K)
    return (np.ones(model.K) @ t) / model.scale, [t >= a - a0, t >= a0 - a]


def _margin_lp(
    model: LinearModel, radius: float, log: SolveLog, *, keep: float | None = None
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
    # cvxpy's stubs type the comparison of an expression as a numpy array: the list is Any
    cons: list[Any] = [*model.constraints(a), w @ a - ca * alpha - cs * kappa >= 0]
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


def minimise_radius(
    model: LinearModel, r_start: float | None, log: SolveLog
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


def designs_at(
    model: LinearModel, radii: tuple[float, ...], log: SolveLog
) -> list[tuple[float, FloatArray]]:
    """The margin-maximising centres at each radius where the sampled margin is positive."""
    out = []
    for r in radii:
        mu, a = _margin_lp(model, r, log)
        if mu > 1e-9:
            out.append((r, a))
    return out


def minimise_paper_sigma(model: LinearModel, log: SolveLog) -> FloatArray:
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
