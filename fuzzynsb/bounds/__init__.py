"""Certified bounds on the swarm's size, in exact rational arithmetic.

Holds the exact polynomial tools (:mod:`~fuzzynsb.bounds.polynomial`: Sturm sequences,
Bernstein subdivision), the farthest-robot certificate :math:`R^*(N)`: its data and the
validation of the force (:mod:`~fuzzynsb.bounds.certificate`), its search
(:mod:`~fuzzynsb.bounds.farthest`), its independent exact check
(:mod:`~fuzzynsb.bounds.check`) and its sympy re-check (:mod:`~fuzzynsb.bounds.recheck`),
the V-based bound (:mod:`~fuzzynsb.bounds.vbound`), and the eventual radius: its certificate
and exact checker (:mod:`~fuzzynsb.bounds.eventual`) and its search
(:mod:`~fuzzynsb.bounds.eventual_search`), and the cut-balance bound over equilibria: its
window model (:mod:`~fuzzynsb.bounds.cutmodel`), proofs of cells by exhaustion
(:mod:`~fuzzynsb.bounds.exhaustion`), certificates and exact checker
(:mod:`~fuzzynsb.bounds.cutbalance`) and its search
(:mod:`~fuzzynsb.bounds.cutbalance_search`, linear and semidefinite programmes in cvxpy).
Nothing here is reported as proved unless an exact check has passed.

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, :mod:`fuzzynsb.fuzzy`, numpy, scipy and
cvxpy (the searches only), sympy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.bounds.certificate import THEOREM as THEOREM
    from fuzzynsb.bounds.certificate import CertCell as CertCell
    from fuzzynsb.bounds.certificate import ExactForce as ExactForce
    from fuzzynsb.bounds.certificate import PieceLike as PieceLike
    from fuzzynsb.bounds.certificate import RadiusCertificate as RadiusCertificate
    from fuzzynsb.bounds.certificate import usable_pieces as usable_pieces
    from fuzzynsb.bounds.check import check_certificate as check_certificate
    from fuzzynsb.bounds.cutbalance import CutBalanceCertificate as CutBalanceCertificate
    from fuzzynsb.bounds.cutbalance import check_cut_balance as check_cut_balance
    from fuzzynsb.bounds.cutbalance_search import certify_cut_balance as certify_cut_balance
    from fuzzynsb.bounds.eventual import EventualCertificate as EventualCertificate
    from fuzzynsb.bounds.eventual import check_eventual as check_eventual
    from fuzzynsb.bounds.eventual import explain_eventual as explain_eventual
    from fuzzynsb.bounds.eventual_search import certify_eventual as certify_eventual
    from fuzzynsb.bounds.farthest import certify_radius as certify_radius
    from fuzzynsb.bounds.farthest import closed_form_tail_radius as closed_form_tail_radius
    from fuzzynsb.bounds.recheck import CertificateRecheck as CertificateRecheck
    from fuzzynsb.bounds.recheck import recheck_certificate as recheck_certificate
    from fuzzynsb.bounds.vbound import VdotBound as VdotBound
    from fuzzynsb.bounds.vbound import vdot_sum_sq_bound as vdot_sum_sq_bound

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "THEOREM": "fuzzynsb.bounds.certificate",
    "CertCell": "fuzzynsb.bounds.certificate",
    "ExactForce": "fuzzynsb.bounds.certificate",
    "PieceLike": "fuzzynsb.bounds.certificate",
    "RadiusCertificate": "fuzzynsb.bounds.certificate",
    "usable_pieces": "fuzzynsb.bounds.certificate",
    "check_certificate": "fuzzynsb.bounds.check",
    "CutBalanceCertificate": "fuzzynsb.bounds.cutbalance",
    "check_cut_balance": "fuzzynsb.bounds.cutbalance",
    "certify_cut_balance": "fuzzynsb.bounds.cutbalance_search",
    "EventualCertificate": "fuzzynsb.bounds.eventual",
    "check_eventual": "fuzzynsb.bounds.eventual",
    "explain_eventual": "fuzzynsb.bounds.eventual",
    "certify_eventual": "fuzzynsb.bounds.eventual_search",
    "certify_radius": "fuzzynsb.bounds.farthest",
    "closed_form_tail_radius": "fuzzynsb.bounds.farthest",
    "CertificateRecheck": "fuzzynsb.bounds.recheck",
    "recheck_certificate": "fuzzynsb.bounds.recheck",
    "VdotBound": "fuzzynsb.bounds.vbound",
    "vdot_sum_sq_bound": "fuzzynsb.bounds.vbound",
}

# The names are documented on their own modules' pages, so there is no ``__all__`` here to
# list them a second time.
__getattr__, __dir__ = lazy_exports("fuzzynsb.bounds", _EXPORTS, globals(), list(_EXPORTS))
