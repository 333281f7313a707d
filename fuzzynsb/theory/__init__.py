"""The convergence theorem: the paper's bound, its falsification, and verification.

Holds the paper's :math:`\\sigma` and its three readings (:mod:`~fuzzynsb.theory.paper`), the
sympy identities of the Lyapunov argument (:mod:`~fuzzynsb.theory.symbolic`), the search for
counterexamples (:mod:`~fuzzynsb.theory.falsify` with its two searches
:mod:`~fuzzynsb.theory.lyapunov` and :mod:`~fuzzynsb.theory.simulation`, and its result types
:mod:`~fuzzynsb.theory.results`), the registry of proof obligations
(:mod:`~fuzzynsb.theory.lemmas`) and the orchestration of ``fuzzynsb verify``
(:mod:`~fuzzynsb.theory.verify`).

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, :mod:`fuzzynsb.fuzzy`,
:mod:`fuzzynsb.bounds`, :mod:`fuzzynsb.swarm`, numpy, scipy, sympy.
"""

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports (``import X as X``) for type checkers and IDEs; at run time the names are
# loaded on first use (:pep:`562`), so importing one light module of this package (e.g.
# :mod:`~fuzzynsb.theory.counts`) does not import the search engines, scipy or sympy.
if TYPE_CHECKING:
    from fuzzynsb.theory.counts import Counts as Counts
    from fuzzynsb.theory.equilibria import EquilibriumSearch as EquilibriumSearch
    from fuzzynsb.theory.equilibria import find_equilibria as find_equilibria
    from fuzzynsb.theory.falsify import falsify_paper as falsify_paper
    from fuzzynsb.theory.lemmas import LEMMAS as LEMMAS
    from fuzzynsb.theory.lemmas import Lemma as Lemma
    from fuzzynsb.theory.lemmas import LemmaContext as LemmaContext
    from fuzzynsb.theory.lemmas import LemmaResult as LemmaResult
    from fuzzynsb.theory.lemmas import run_lemmas as run_lemmas
    from fuzzynsb.theory.lyapunov import search_vdot as search_vdot
    from fuzzynsb.theory.paper import READINGS as READINGS
    from fuzzynsb.theory.paper import PaperBound as PaperBound
    from fuzzynsb.theory.paper import Reading as Reading
    from fuzzynsb.theory.paper import paper_bound as paper_bound
    from fuzzynsb.theory.paper import paper_sigma as paper_sigma
    from fuzzynsb.theory.paper import reading_values as reading_values
    from fuzzynsb.theory.paper import vdot as vdot
    from fuzzynsb.theory.report import VerifyReport as VerifyReport
    from fuzzynsb.theory.results import Counterexample as Counterexample
    from fuzzynsb.theory.results import FalsificationResult as FalsificationResult
    from fuzzynsb.theory.results import SearchBudget as SearchBudget
    from fuzzynsb.theory.results import counterexample_scenario as counterexample_scenario
    from fuzzynsb.theory.simulation import simulate_starts as simulate_starts
    from fuzzynsb.theory.simulation import simulation_dt as simulation_dt
    from fuzzynsb.theory.verify import verify_design as verify_design
    from fuzzynsb.theory.verify import verify_sizes as verify_sizes

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "EquilibriumSearch": "fuzzynsb.theory.equilibria",
    "find_equilibria": "fuzzynsb.theory.equilibria",
    "falsify_paper": "fuzzynsb.theory.falsify",
    "LEMMAS": "fuzzynsb.theory.lemmas",
    "Lemma": "fuzzynsb.theory.lemmas",
    "LemmaContext": "fuzzynsb.theory.lemmas",
    "LemmaResult": "fuzzynsb.theory.lemmas",
    "run_lemmas": "fuzzynsb.theory.lemmas",
    "search_vdot": "fuzzynsb.theory.lyapunov",
    "READINGS": "fuzzynsb.theory.paper",
    "PaperBound": "fuzzynsb.theory.paper",
    "Reading": "fuzzynsb.theory.paper",
    "paper_bound": "fuzzynsb.theory.paper",
    "paper_sigma": "fuzzynsb.theory.paper",
    "reading_values": "fuzzynsb.theory.paper",
    "vdot": "fuzzynsb.theory.paper",
    "Counterexample": "fuzzynsb.theory.results",
    "Counts": "fuzzynsb.theory.counts",
    "FalsificationResult": "fuzzynsb.theory.results",
    "SearchBudget": "fuzzynsb.theory.results",
    "counterexample_scenario": "fuzzynsb.theory.results",
    "simulate_starts": "fuzzynsb.theory.simulation",
    "simulation_dt": "fuzzynsb.theory.simulation",
    "VerifyReport": "fuzzynsb.theory.report",
    "verify_design": "fuzzynsb.theory.verify",
    "verify_sizes": "fuzzynsb.theory.verify",
}

# The names are documented on their own modules' pages, so there is no ``__all__`` here to
# list them a second time.
__getattr__, __dir__ = lazy_exports("fuzzynsb.theory", _EXPORTS, globals(), list(_EXPORTS))
