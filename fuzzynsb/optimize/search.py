r"""Search output centres that minimise the certified radius :math:`R^*(N)` (``fuzzynsb optimize``).

The decision variables are the output centres :math:`a_k` (the input sets, hence the peaks
:math:`u_k`, stay fixed). For a centre-average design

.. math::

    F(u) = \sum_k a_k\, w_k(u), \qquad w_k(u) = \frac{\mu_{B_k}(u)}{\sum_j \mu_{B_j}(u)},

so :math:`F(u)` is *linear* in :math:`a` for every fixed :math:`u` (the weights do not depend
on :math:`a`), and so is :math:`g(s) = F(s-d)/s` for every fixed :math:`s`.

``objective="corrected"``. For a fixed radius :math:`R` the conditions of the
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
:func:`fuzzynsb.bounds.check.check_certificate`. Only that certified number is reported as
:math:`R^*`; if it is not below the input's certified :math:`R^*` (and the input satisfies
the constraints), the input design is returned unchanged.

``objective="eventual"`` minimises the certified eventual radius
(:mod:`fuzzynsb.bounds.eventual`) over a family of designs: the R* optimum above and the
margin-maximising designs of the same programme at :data:`EVENTUAL_RADII` times its radius;
each is written, parsed back, checked and certified (R* and the eventual radius) like the
result. It is a search over that family, not a global minimum of the eventual radius.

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

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from fuzzynsb.errors import OptimizationError, RuleFileError
from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.spec import RuleSpec, spec_to_yaml
from fuzzynsb.fuzzy.transforms import with_centers
from fuzzynsb.io.validate import integer, robot_count
from fuzzynsb.io.yamldoc import parse_yaml_text
from fuzzynsb.optimize.constraints import (
    ConstraintCheck,
    Constraints,
    check_constraints,
    check_optimisable,
    conflict_text,
    resolve_constraints,
)
from fuzzynsb.optimize.lp import (
    SolveLog,
    designs_at,
    feasible,
    find_conflict,
    minimise_paper_sigma,
    minimise_radius,
)
from fuzzynsb.optimize.model import FloatArray, LinearModel, round_centers
from fuzzynsb.optimize.options import CONSTRAINT_NAMES, OBJECTIVES, Objective, OptimizeOptions
from fuzzynsb.optimize.results import DesignSummary, OptimizeResult, Status, summarize

__all__ = ["EVENTUAL_RADII", "optimize_design"]


@dataclass(frozen=True)
class _Candidate:
    """A design written as rules-file text, parsed back, checked exactly and certified."""

    spec: RuleSpec
    design: Design
    yaml: str
    summary: DesignSummary
    checks: tuple[ConstraintCheck, ...]


@dataclass(frozen=True)
class _Outcome:
    """What :func:`optimize_design` decided (``returned``: the candidate is handed back)."""

    status: Status
    message: str
    candidate: _Candidate | None = None
    returned: bool = False
    conflict: tuple[str, ...] = ()
    proposal_radius: float | None = None
    lower_radius: float | None = None


def _objective(s: DesignSummary, objective: Objective) -> float | None:
    return {"corrected": s.bound, "eventual": s.eventual, "paper": s.sigma}[objective]


#: With ``objective="eventual"``: the radii (times the smallest certified R*) at which the R*
#: programme's margin-maximising designs are also tried, the smallest eventual radius kept.
EVENTUAL_RADII: tuple[float, ...] = (1.0, 1.1, 1.25, 1.5, 2.0)


def _fmt(x: float | None) -> str:
    return "not proved" if x is None else f"{x:.6g}"


def _better(objective: Objective, new: DesignSummary, old: DesignSummary) -> bool:
    a, b = _objective(new, objective), _objective(old, objective)
    return a is not None and (b is None or a < b)


def _materialise(
    a: FloatArray, model: LinearModel, design: Design, digits: int | None = None
) -> tuple[RuleSpec, Design, str, tuple[ConstraintCheck, ...]]:
    """Round, write as rules-file text, parse it back as a file would be, check exactly."""
    centers = round_centers(a, model, digits)
    opts = model.options
    note = f"optimised by fuzzynsb optimize: objective {opts.objective}, N = {opts.robots}"
    text = spec_to_yaml(with_centers(design.spec, centers, note=note))
    # re-parse the text exactly as `fuzzynsb verify FILE` parses the written file
    src = design.spec.source or Path("<optimized>")
    parsed = parse_rules(parse_yaml_text(text, src, error=RuleFileError))
    if parsed.centers_exact != tuple(centers):
        raise OptimizationError("the written centres do not parse back exactly")
    parsed_design = build_design(parsed)
    return parsed, parsed_design, text, check_constraints(parsed_design, model.cons)


_SNAP_TOL = 1e-6


def _snap(a: FloatArray, model: LinearModel, design: Design, cand: _Candidate) -> _Candidate:
    """Shorter centres (3, 4, ... digits) if they keep every constraint and the objective.

    A shorter rounding is accepted when it passes the exact constraint checks and its
    *certified* objective is within a relative ``1e-6`` of the full-precision one.
    """
    opts = model.options
    ref = _objective(cand.summary, opts.objective)
    if ref is None:
        return cand
    for digits in range(3, opts.digits):
        parsed, parsed_design, text, checks = _materialise(a, model, design, digits)
        if not all(c.holds for c in checks):
            continue
        summ = _summary(parsed_design, opts)
        val = _objective(summ, opts.objective)
        if summ.status == "proved" and val is not None and val <= ref * (1 + _SNAP_TOL):
            return _Candidate(parsed, parsed_design, text, summ, checks)
    return cand


def _summary(design: Design, opts: OptimizeOptions) -> DesignSummary:
    return summarize(
        design, robots=opts.robots, dim=opts.dim, eventual=opts.objective == "eventual"
    )


def _widest_choice(
    model: LinearModel, design: Design, best: _Candidate, radius: float, log: SolveLog
) -> _Candidate:
    """Among ``best`` and the R* programme's designs at :data:`EVENTUAL_RADII` times
    ``radius``, the one with the smallest certified eventual radius (every candidate written,
    parsed back, checked against the constraints and certified like the result)."""
    for _, a in designs_at(model, tuple(f * radius for f in EVENTUAL_RADII), log):
        parsed, parsed_design, text, checks = _materialise(a, model, design)
        if not all(c.holds for c in checks):
            continue
        summ = _summary(parsed_design, model.options)
        if summ.status == "proved" and _better("eventual", summ, best.summary):
            best = _Candidate(parsed, parsed_design, text, summ, checks)
    return best


def _propose(
    model: LinearModel,
    before: DesignSummary,
    input_ok: bool,
    log: SolveLog,
    step: Callable[[str], None],
) -> tuple[_Candidate | None, str, float | None, float | None]:
    """Solve, round, write and certify a proposal.

    Returns the certified candidate (``None`` when the LP found none), why the input is kept
    (empty when the candidate improves on it), the LP's radius and its infeasible radius.
    """
    design, cons, opts = model.design, model.cons, model.options
    proposal: float | None = None
    lower: float | None = None
    a: FloatArray | None = None
    built: tuple[RuleSpec, Design, str, tuple[ConstraintCheck, ...]] | None = None
    m = model
    for m in (model, LinearModel(design, cons, opts, slack=True)):
        # first without rounding headroom (clean numbers); if rounding to `digits` broke an
        # exact constraint, once more with the constraints tightened by four quanta
        if opts.objective in ("corrected", "eventual"):
            start = proposal if proposal is not None else (before.bound if input_ok else None)
            a, proposal, low = minimise_radius(m, start, log)
            if m is model:
                lower = low
        else:
            a = minimise_paper_sigma(m, log)
        if a is None:
            return (
                None,
                "the sampled LP found no radius with a positive certificate margin",
                proposal,
                lower,
            )
        built = _materialise(a, m, design)
        if all(c.holds for c in built[3]):
            break
    if built is None or a is None:  # pragma: no cover - the loop runs at least once
        raise OptimizationError("no proposal was built")
    broken = [c.name for c in built[3] if not c.holds]
    if broken:
        raise OptimizationError(
            "rounding the optimiser's centres broke: "
            + ", ".join(CONSTRAINT_NAMES[b] for b in broken)
        )
    parsed, parsed_design, text, checks = built
    step("certify result")
    after = _summary(parsed_design, opts)
    cand = _Candidate(parsed, parsed_design, text, after, checks)
    if after.status != "proved":
        return cand, "the proposed design could not be certified", proposal, lower
    cand = _snap(a, m, design, cand)
    if opts.objective == "eventual" and proposal is not None:
        step("eventual radius")
        cand = _widest_choice(m, design, cand, proposal, log)
    after = cand.summary
    if not _better(opts.objective, after, before):
        return cand, "the certified result is not better than the input", proposal, lower
    return cand, "", proposal, lower


def _decide(
    design: Design,
    opts: OptimizeOptions,
    before: DesignSummary,
    input_checks: tuple[ConstraintCheck, ...],
    proposed: tuple[_Candidate | None, str, float | None, float | None],
) -> _Outcome:
    """Improved, input kept or not proved, with the message that explains it."""
    cand, kept_reason, proposal, lower = proposed
    input_ok = all(c.holds for c in input_checks)
    what = {"corrected": "R*", "eventual": "the eventual radius", "paper": "the paper's sigma"}[
        opts.objective
    ]
    if cand is not None and (not kept_reason or (not input_ok and cand.summary.status == "proved")):
        old, new = _objective(before, opts.objective), _objective(cand.summary, opts.objective)
        if not kept_reason:
            msg = f"improved: {what} {_fmt(old)} -> {_fmt(new)} (N = {opts.robots})"
            if not input_ok:
                msg += "; note: the input itself violates the constraints"
        else:
            msg = (
                f"the input violates the constraints, so the constrained optimum is returned "
                f"({kept_reason}: {what} {_fmt(old)} -> {_fmt(new)})"
            )
        return _Outcome("improved", msg, cand, True, proposal_radius=proposal, lower_radius=lower)
    if input_ok:
        kept = _Candidate(design.spec, design, spec_to_yaml(design.spec), before, input_checks)
        msg = f"input kept: {kept_reason}; the input design is returned unchanged"
        return _Outcome("input-kept", msg, kept, True, proposal_radius=proposal, lower_radius=lower)
    msg = f"not proved: {kept_reason}, and the input violates the constraints"
    return _Outcome("not-proved", msg, cand, False, proposal_radius=proposal, lower_radius=lower)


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
        See :class:`~fuzzynsb.optimize.options.OptimizeOptions`.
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
    InputError
        If ``robots`` is not an integer >= 2 or ``dim`` not an integer >= 1.
    RuleFileError
        If the design has no exact description (centroid or gaussian sets).
    OptimizationError
        On a solver failure (a status other than optimal/infeasible where one is expected),
        on an unknown objective, or if rounding broke a constraint.
    """
    opts = options or OptimizeOptions()
    robot_count(opts.robots)
    integer(opts.dim, key="dim", minimum=1)
    if opts.objective not in OBJECTIVES:
        raise OptimizationError(f"objective must be one of {OBJECTIVES}, got {opts.objective!r}")
    t0 = time.perf_counter()
    step = progress or (lambda _msg: None)
    check_optimisable(design)
    cons: Constraints = resolve_constraints(design, opts)
    step("certify input")
    before = _summary(design, opts)
    input_checks = check_constraints(design, cons)
    model = LinearModel(design, cons, opts, slack=False)
    log = SolveLog(solver=opts.solver)
    step("feasibility")
    if not feasible(model, model.groups(), log):
        conflict = find_conflict(model, log)
        outcome = _Outcome(
            "infeasible",
            "infeasible: no design satisfies these constraints together: "
            + conflict_text(conflict, cons, design),
            conflict=conflict,
        )
    else:
        step("optimise")
        input_ok = all(c.holds for c in input_checks)
        proposed = _propose(model, before, input_ok, log, step)
        outcome = _decide(design, opts, before, input_checks, proposed)
    cand = outcome.candidate
    given = cand if outcome.returned else None
    return OptimizeResult(
        status=outcome.status,
        objective=opts.objective,
        robots=opts.robots,
        dim=opts.dim,
        constraints=cons,
        before=before,
        after=None if cand is None else cand.summary,
        spec=None if given is None else given.spec,
        design=None if given is None else given.design,
        yaml=None if given is None else given.yaml,
        input_feasible=all(c.holds for c in input_checks),
        checks=() if cand is None else cand.checks,
        conflict=outcome.conflict,
        proposal_radius=outcome.proposal_radius,
        lower_radius=outcome.lower_radius,
        solver=opts.solver,
        solver_status=log.statuses[-1] if log.statuses else "not-run",
        solver_time=log.seconds,
        solves=log.solves,
        elapsed=time.perf_counter() - t0,
        message=outcome.message,
    )
