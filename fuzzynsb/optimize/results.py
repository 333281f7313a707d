r"""What the optimiser reports: certified summaries of a design and the result record."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Literal

from fuzzynsb.bounds.certificate import RadiusCertificate
from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.eventual_search import certify_eventual
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.fuzzy.constants import derive_constants, fraction_str
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.fuzzy.spec import RuleSpec
from fuzzynsb.optimize.constraints import ConstraintCheck, Constraints
from fuzzynsb.optimize.options import CONSTRAINT_NAMES, Objective
from fuzzynsb.theory.paper import paper_bound

__all__ = ["DesignSummary", "OptimizeResult", "Status", "certified_bound", "summarize"]

Status = Literal["improved", "input-kept", "infeasible", "not-proved"]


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
        Whether :func:`fuzzynsb.bounds.check.check_certificate` passed on this design.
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
    eventual:
        The certified eventual radius (:mod:`fuzzynsb.bounds.eventual`), computed only when
        asked for (``objective="eventual"``); ``None`` otherwise or when not proved.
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
    eventual: float | None = None

    @property
    def degenerate(self) -> tuple[str, ...]:
        """Why the design is degenerate, if it is: output centres that repeat (F is flat
        between their input peaks, so the attraction stops growing there) or the paper's
        :math:`\\sigma` undefined (:math:`\\alpha \\le 0`). Empty for a sound design."""
        out: list[str] = []
        centres = [Fraction(c) for c in self.centers]
        same = [k + 1 for k in range(len(centres) - 1) if centres[k] == centres[k + 1]]
        if same:
            ks = ", ".join(f"a_{k} = a_{k + 1}" for k in same)
            out.append(f"equal output centres ({ks}): F is flat between those input peaks")
        if self.sigma is None:
            out.append("the paper's sigma is undefined (alpha <= 0)")
        return tuple(out)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (the certificate summarised by status, theorem and reason)."""
        return {
            "degenerate": list(self.degenerate),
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
            "eventual": self.eventual,
        }


def certified_bound(design: Design, *, robots: int, dim: int = 2) -> float | None:
    """The certified :math:`R^*` of ``design`` (``None`` unless proved and re-checked).

    >>> from fuzzynsb.fuzzy.design import build_design
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> d = build_design(partition_spec([-10, -5, 0, 10, 50], [-1, -0.5, 0, 0.2, 1], distance=10))
    >>> certified_bound(d, robots=10) is not None
    True
    """
    cert = certify_radius(design, robots=robots, dim=dim)
    if cert.status != "proved" or cert.bound is None or not check_certificate(cert, design):
        return None
    return float(cert.bound)


def summarize(
    design: Design, *, robots: int, dim: int = 2, eventual: bool = False
) -> DesignSummary:
    """Certify ``design`` (:func:`~fuzzynsb.bounds.farthest.certify_radius` and
    :func:`~fuzzynsb.bounds.check.check_certificate`, the path of ``fuzzynsb verify``) and
    collect the paper's constants and :math:`\\sigma`; with ``eventual``, also the certified
    eventual radius (:func:`~fuzzynsb.bounds.eventual_search.certify_eventual`, started from
    the checked :math:`R^*`)."""
    cert = certify_radius(design, robots=robots, dim=dim)
    checked = cert.status == "proved" and check_certificate(cert, design)
    c = derive_constants(design)
    pb = paper_bound(design, robots)
    sigma = pb.sigma if pb.status == "defined" and math.isfinite(pb.sigma) else None
    proved = cert.status == "proved" and checked
    ev = certify_eventual(design, cert) if eventual and proved else None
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
        eventual=None if ev is None or ev.bound is None else float(ev.bound),
    )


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
