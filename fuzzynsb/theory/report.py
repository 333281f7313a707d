"""The result of ``fuzzynsb verify`` for one swarm size: :class:`VerifyReport`, its JSON.

:func:`fuzzynsb.theory.verify.verify_design` builds it; this module holds the record, what it
derives (the bracket, the observed radii), its one-line ``repr`` and notebook table, and the
JSON keys of ``verify --json`` (``docs/cli.rst``), with the constants the report names.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from fractions import Fraction
from typing import Literal

from fuzzynsb.bounds.certificate import RadiusCertificate
from fuzzynsb.bounds.cutbalance import CutBalanceCertificate
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.recheck import CertificateRecheck
from fuzzynsb.bounds.vbound import VdotBound
from fuzzynsb.fuzzy.envelope import LowerEnvelope
from fuzzynsb.io.html import html_table
from fuzzynsb.theory.equilibria import EquilibriumSearch
from fuzzynsb.theory.lemmas import LemmaResult
from fuzzynsb.theory.paper import Reading
from fuzzynsb.theory.results import FalsificationResult

__all__ = ["ENTRY_FACTOR", "EQUILIBRIA_CHAIN_MAX", "EQUILIBRIA_FULL_MAX", "VerifyReport"]

#: Largest N for which the equilibrium search runs in the full dimension.
EQUILIBRIA_FULL_MAX = 100
#: Largest N for which chains on a line are searched (above, no equilibrium search).
EQUILIBRIA_CHAIN_MAX = 300

#: The all-time bound's entry statement is made for the radius ``ENTRY_FACTOR * R*``: there
#: the certified inward speed is a usable number (at ``R*`` itself it is close to zero).
ENTRY_FACTOR = Fraction(21, 20)


@dataclass(frozen=True)
class VerifyReport:
    """Everything ``fuzzynsb verify`` found for one ``N``.

    Attributes
    ----------
    robots, dim:
        ``N`` and ``n``.
    status:
        ``"proved"`` if the corrected bound is proved (and re-checked), else ``"not-proved"``.
    lemmas:
        Results of the proof obligations.
    falsification:
        The falsification engine's result (paper's :math:`\\sigma`, readings, simulations).
    certificate:
        The :class:`fuzzynsb.bounds.certificate.RadiusCertificate`.
    entry:
        The farthest-robot certificate at :math:`1.05 R^*` (:data:`ENTRY_FACTOR`), checked, or
        ``None``: its inward speed :math:`\\mu` gives the entry time, a swarm with
        :math:`R(t_0) > 1.05R^*` has :math:`R(t) \\le 1.05R^*` from
        :math:`t_0 + (R(t_0) - 1.05R^*)/\\mu` on.
    certificate_checked:
        :func:`fuzzynsb.bounds.check.check_certificate`'s verdict.
    recheck:
        The sympy re-check (:class:`fuzzynsb.bounds.recheck.CertificateRecheck`).
    vbound:
        The V-based statement (:class:`fuzzynsb.bounds.vbound.VdotBound`).
    eventual:
        The certified eventual radius, a bound on :math:`\\limsup_t \\max_i\\lVert e_i\\rVert`
        (:class:`fuzzynsb.bounds.eventual.EventualCertificate`, ``docs/eventual.rst``).
    equilibria:
        The widest equilibrium found (:class:`fuzzynsb.theory.equilibria.EquilibriumSearch`):
        a measurement, the lower end of the bracket; ``None`` when ``N`` is too large for the
        search (:data:`EQUILIBRIA_CHAIN_MAX`).
    bound, theorem:
        The smallest *certified* radius bound and the theorem it comes from (``None``/``""``
        if nothing is proved).
    tightness:
        ``bound / observed max radius`` (``None`` without a bound or a converged run).
    consistent:
        ``False`` if some converged run ended outside a certified bound (the all-time one or
        the eventual one) by more than
        :math:`10^{-4} d` (converged means speed below :math:`10^{-6} d`, not exactly at rest;
        a larger excess would mean a bug somewhere).
    elapsed:
        Seconds.
    cut_balance:
        The certified bound over equilibria (:class:`fuzzynsb.bounds.cutbalance.
        CutBalanceCertificate`, ``docs/eventual.rst``), or ``None`` when not asked for.
    envelope:
        For a centroid design, the certified lower envelope :math:`F_\\ell \\le F`
        (:class:`fuzzynsb.fuzzy.envelope.LowerEnvelope`) that every certificate above was
        built and checked on (they hold for :math:`F` by Lemma M of ``docs/eventual.rst``);
        ``None`` when the certificates use :math:`F`'s exact pieces.
    """

    robots: int
    dim: int
    status: Literal["proved", "not-proved"]
    lemmas: tuple[LemmaResult, ...]
    falsification: FalsificationResult
    certificate: RadiusCertificate
    certificate_checked: bool
    entry: RadiusCertificate | None
    recheck: CertificateRecheck
    vbound: VdotBound
    eventual: EventualCertificate
    equilibria: EquilibriumSearch | None
    bound: float | None
    theorem: str
    tightness: float | None
    consistent: bool
    elapsed: float
    cut_balance: CutBalanceCertificate | None = None
    envelope: LowerEnvelope | None = None

    @property
    def sigma(self) -> float:
        """The paper's :math:`\\sigma` for this ``N``."""
        return float(self.falsification.sigma)

    @property
    def bracket(self) -> float | None:
        """``eventual.bound / equilibria.worst_radius``: how far the certified eventual radius
        is from the widest equilibrium found (``None`` when either is missing)."""
        ev, eq = self.eventual.bound, self.equilibria
        if ev is None or eq is None or eq.status != "found" or not eq.worst_radius > 0:
            return None
        return float(ev) / eq.worst_radius

    @property
    def bracket_equilibria(self) -> float | None:
        """``cut_balance.bound / equilibria.worst_radius``: both ends of the bracket on the
        equilibria themselves (``None`` when either is missing)."""
        cb, eq = self.cut_balance, self.equilibria
        if cb is None or cb.bound is None or eq is None or eq.status != "found":
            return None
        return float(cb.bound) / eq.worst_radius if eq.worst_radius > 0 else None

    @property
    def observed(self) -> dict[Reading, float]:
        """Largest final ``max_radius``, ``sum_sq``, ``diameter`` over converged runs."""
        return dict(self.falsification.observed)

    def _summary(self) -> list[tuple[str, object]]:
        def num(x: float | Fraction | None) -> str:
            return "not proved" if x is None else f"{float(x):.6g}"

        fal = self.falsification
        bad = [name for name, v in fal.readings.items() if v.status == "falsified"]
        eq = self.equilibria
        rows: list[tuple[str, object]] = [
            ("N, n", f"{self.robots}, {self.dim}"),
            ("R* (all time, proved)", num(self.bound)),
            ("eventual radius (proved)", num(self.eventual.bound)),
        ]
        if self.cut_balance is not None:
            rows.append(("bound over equilibria (proved)", num(self.cut_balance.bound)))
        widest = f"{eq.worst_radius:.6g}" if eq is not None and eq.status == "found" else "-"
        rows.append(("widest equilibrium found", widest))
        rows.append(
            (
                f"paper's sigma = {fal.sigma:.6g}",
                "falsified: " + ", ".join(bad) if bad else "not falsified",
            )
        )
        return rows

    def __repr__(self) -> str:
        """One line: the proved radii, the widest equilibrium and the paper's verdict."""
        return "VerifyReport(" + "; ".join(f"{k}: {v}" for k, v in self._summary()) + ")"

    def _repr_html_(self) -> str:
        """The notebook view: a short table (``to_dict()`` has everything)."""
        return html_table("fuzzynsb verify", self._summary())

    def to_dict(self) -> dict[str, object]:
        """The JSON keys of ``fuzzynsb verify --json`` (``docs/cli.rst``).

        ``robots, dim, lemmas, paper: {sigma, readings: {sum_sq, max_radius, diameter}:
        {status, counterexample}}, corrected: {bound, status, theorem, certificate},
        eventual: {bound, status, theorem, assumptions, certificate, reason},
        equilibria: {worst_radius, stable, found, ...}, bracket,
        equilibrium_bound: {bound, status, theorem, statement, assumptions, certificate} or
        null, bracket_equilibria,
        observed: {max_radius, sum_sq, diameter}, tightness``.
        """
        fal = self.falsification
        cert = self.certificate
        cert_dict = dict(cert.to_dict())
        cert_dict["check_certificate"] = self.certificate_checked
        cert_dict["sympy_recheck"] = {
            "status": self.recheck.status,
            "inequalities": self.recheck.inequalities,
            "failures": list(self.recheck.failures),
        }
        vb = self.vbound
        return {
            "robots": self.robots,
            "dim": self.dim,
            "lemmas": [r.to_dict() for r in self.lemmas],
            "paper": {
                "sigma": fal.sigma,
                "readings": {name: v.to_dict() for name, v in fal.readings.items()},
                "vdot_search": {
                    "status": fal.vdot_search.status,
                    "best_vdot": _finite(fal.vdot_search.best_vdot),
                    "evaluations": fal.vdot_search.evaluations,
                },
                "simulations": len(fal.observations),
                "converged": sum(1 for o in fal.observations if o.converged),
                "search": _search_dict(fal),
            },
            "corrected": {
                "bound": self.bound,
                "status": self.status,
                "theorem": self.theorem,
                "certificate": cert_dict,
                "farthest_robot_bound": cert.bound if cert.status == "proved" else None,
                "entry": _entry_dict(self.entry),
                "vdot_sum_sq_bound": (None if vb.bound_sum_sq is None else float(vb.bound_sum_sq)),
                "vdot_sum_sq_bound_exact": (
                    None if vb.bound_sum_sq is None else str(vb.bound_sum_sq)
                ),
            },
            "eventual": self.eventual.summary(),
            "force": _force_dict(self.envelope),
            "equilibria": (
                self.equilibria.as_dict()
                if self.equilibria is not None
                else {
                    "status": "not-searched",
                    "worst_radius": None,
                    "stable": None,
                    "found": 0,
                    "reason": f"N > {EQUILIBRIA_CHAIN_MAX}: the search is not run",
                }
            ),
            "bracket": self.bracket,
            "equilibrium_bound": (None if self.cut_balance is None else self.cut_balance.summary()),
            "bracket_equilibria": self.bracket_equilibria,
            "observed": {k: _finite(v) for k, v in fal.observed.items()},
            "tightness": self.tightness,
            "consistent": self.consistent,
            "elapsed": self.elapsed,
        }


def _search_dict(fal: FalsificationResult) -> dict[str, object]:
    """What the falsification search was given and what ended it."""
    return {
        "counts": asdict(fal.counts),
        "seed": fal.seed,
        "time_limit": fal.time_limit,
        "stopped": fal.stopped,
    }


def _force_dict(env: LowerEnvelope | None) -> dict[str, object]:
    if env is None:
        return {"kind": "exact", "pieces": None}
    return {
        "kind": "lower-envelope",
        "pieces": len(env.pieces),
        "intervals": len(env.floors),
        "statement": "every certificate is built and checked on a continuous piecewise-linear"
        " F_l <= F (Lemma E, checked exactly); each holds for F since it uses F only through"
        " lower bounds (Lemma M, docs/eventual.rst)",
    }


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _entry_dict(at: RadiusCertificate | None) -> dict[str, object] | None:
    if at is None or at.bound_exact is None or at.inward_speed is None:
        return None
    return {
        "radius": float(at.bound_exact),
        "inward_speed": float(at.inward_speed),
        "statement": "R(t0) > radius implies R(t) <= radius for t >= t0 + (R(t0) - radius)"
        " / inward_speed",
    }
