"""Registry of the executable proof obligations (the modules in ``proofs/`` wrap these).

Each :class:`Lemma` has a statement, its assumptions, the status the documentation claims
(``"holds"`` or ``"fails"``) and a check. :func:`run_lemmas` runs all of them for a design and
a swarm size and returns :class:`LemmaResult` objects; ``fuzzynsb verify`` and
``tests/test_proofs.py`` both use it.

Statuses of a result:

* ``"holds"`` -- proved (an exact symbolic identity, or an exact certificate re-checked);
* ``"fails"`` -- false, with the counterexample that shows it;
* ``"not-falsified"`` -- a claim the engine could not refute in the budget (not a proof);
* ``"not-proved"`` -- a sound route that did not close for this input (the reason says why).
"""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from fractions import Fraction
from typing import Any, Literal

from fuzzynsb.bounds.certificate import ExactForce, RadiusCertificate
from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.recheck import CertificateRecheck, recheck_certificate
from fuzzynsb.bounds.vbound import vdot_sum_sq_bound
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.theory import symbolic
from fuzzynsb.theory.counts import DEFAULT_COUNTS, Counts
from fuzzynsb.theory.falsify import falsify_paper
from fuzzynsb.theory.paper import paper_constants
from fuzzynsb.theory.results import Counterexample, FalsificationResult, SearchBudget

__all__ = [
    "LEMMAS",
    "Lemma",
    "LemmaContext",
    "LemmaResult",
    "LemmaStatus",
    "get_lemma",
    "obligation",
    "obligation_main",
    "run_lemma",
    "run_lemmas",
]

#: What a proof obligation can conclude.
LemmaStatus = Literal["holds", "fails", "not-falsified", "not-proved"]

#: What a check returns: status, one line of evidence, the counterexample's numbers.
CheckResult = tuple[LemmaStatus, str, dict[str, object] | None]


@dataclass(frozen=True)
class LemmaContext:
    """Inputs of a check.

    Attributes
    ----------
    design:
        A :class:`fuzzynsb.fuzzy.design.Design`.
    robots, dim:
        ``N`` and ``n``.
    counts, seed, time_limit:
        For checks that search (the falsification engine): its count budget, its seed and an
        optional wall-clock cap in seconds (:class:`~fuzzynsb.theory.results.SearchBudget`).
    falsification:
        A precomputed :class:`fuzzynsb.theory.results.FalsificationResult` (else computed on
        demand).
    certificate:
        A precomputed :class:`fuzzynsb.bounds.certificate.RadiusCertificate` (else computed on
        demand).
    checked, recheck:
        The verdicts of :func:`fuzzynsb.bounds.check.check_certificate` and
        :func:`fuzzynsb.bounds.recheck.recheck_certificate` on ``certificate``, when the caller
        already has them (else computed on demand).
    force:
        What the certificates are built on when it is not ``design`` itself: a certified
        lower envelope of a centroid design (:func:`fuzzynsb.theory.verify.certified_force`).
    """

    design: Design
    robots: int = 30
    dim: int = 2
    seed: int = 0
    falsification: FalsificationResult | None = None
    certificate: RadiusCertificate | None = None
    checked: bool | None = None
    recheck: CertificateRecheck | None = None
    counts: Counts = DEFAULT_COUNTS
    time_limit: float | None = None
    force: ExactForce | None = None

    @property
    def exact(self) -> ExactForce:
        """The force the certificates use: ``force``, else ``design``."""
        return self.design if self.force is None else self.force


@dataclass(frozen=True)
class LemmaResult:
    """Outcome of one proof obligation.

    Attributes
    ----------
    name, statement, expected:
        From the :class:`Lemma`.
    status:
        One of ``holds``, ``fails``, ``not-falsified``, ``not-proved``.
    detail:
        One line of evidence (what was checked, or the counterexample in words).
    counterexample:
        JSON-ready numbers of the counterexample (``None`` unless ``fails``).
    """

    name: str
    statement: str
    expected: Literal["holds", "fails"]
    status: LemmaStatus
    detail: str
    counterexample: dict[str, object] | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready mapping of every field, in order."""
        return asdict(self)


@dataclass(frozen=True)
class Lemma:
    """A proof obligation.

    Attributes
    ----------
    name:
        Short identifier (``"centroid"``, ``"paper_eq18"``, ...).
    statement:
        The claim.
    assumptions:
        What the design must satisfy.
    expected:
        ``"holds"`` or ``"fails"``: what the documentation says about it.
    check:
        ``check(ctx) -> (status, detail, counterexample)``.
    per_robots:
        Whether the result depends on ``N`` (else it is computed once and cached).
    """

    name: str
    statement: str
    assumptions: str
    expected: Literal["holds", "fails"]
    check: Callable[[LemmaContext], CheckResult] = field(repr=False)
    per_robots: bool = True


# --------------------------------------------------------------------------- symbolic lemmas

_SYMBOLIC_SIZES = (2, 3, 4, 5)


@functools.cache
def _symbolic(which: str) -> CheckResult:
    fn = {
        "centroid": symbolic.centroid_invariance,
        "vdot": symbolic.vdot_identity,
        "sum_squares": symbolic.sum_squares_identity,
    }[which]
    results = [fn(n, 2) for n in _SYMBOLIC_SIZES]
    bad = [r for r in results if r.status != "holds"]
    if bad:
        r = bad[0]
        return "fails", f"residual {r.residual} at N = {r.robots}", {"robots": r.robots}
    return (
        "holds",
        "exact sympy simplification to 0 for N = 2..5, n = 2",
        None,
    )


def _check_centroid(ctx: LemmaContext) -> CheckResult:
    return _symbolic("centroid")


def _check_vdot(ctx: LemmaContext) -> CheckResult:
    return _symbolic("vdot")


def _check_sum_squares(ctx: LemmaContext) -> CheckResult:
    return _symbolic("sum_squares")


# --------------------------------------------------------------------------- the paper


def _force_exact(design: Design, u: Fraction) -> Fraction | None:
    if design.pieces is None:
        return None
    return Fraction(design.force_exact(u))


def _check_eq18(ctx: LemmaContext) -> CheckResult:
    """g(s) >= G_amin for s > d: look for an exact counterexample at a few distances."""
    design = ctx.design
    const = paper_constants(design)
    d = Fraction(design.distance_exact)
    beta_b = Fraction(repr(float(design.universe[1])))
    g_amin_q = const.exact["G_amin"] if const.exact is not None else None
    candidates = [d + d / 2, 2 * d, d + beta_b, 2 * (d + beta_b), 10 * (d + beta_b)]
    for s in candidates:
        f = _force_exact(design, s - d)
        if f is not None and g_amin_q is not None:
            g = f / s
            if g < g_amin_q:
                return (
                    "fails",
                    f"g({s}) = F({s - d})/{s} = {g} < G_amin = {g_amin_q} (exact)",
                    {"s": str(s), "g": str(g), "G_amin": str(g_amin_q), "exact": True},
                )
        else:
            gf = float(design.gain(float(s)))
            if gf < const.G_amin:
                return (
                    "fails",
                    f"g({float(s):g}) = {gf:.6g} < G_amin = {const.G_amin:.6g} (float)",
                    {"s": float(s), "g": gf, "G_amin": const.G_amin, "exact": False},
                )
    return "not-falsified", "g(s) >= G_amin at every distance tried", None


def _falsification(ctx: LemmaContext) -> FalsificationResult:
    if ctx.falsification is not None:
        return ctx.falsification
    search = SearchBudget(ctx.counts, ctx.seed, ctx.time_limit)
    return falsify_paper(ctx.design, ctx.robots, ctx.dim, budget=search)


def _check_paper_vdot(ctx: LemmaContext) -> CheckResult:
    res = _falsification(ctx)
    vs = res.vdot_search
    if vs.counterexample is not None:
        cx = vs.counterexample
        return (
            "fails",
            f"N = {ctx.robots}: sum|e|^2 = {cx.value:.6g} > sigma^2 = {cx.limit:.6g} "
            f"but V' = {cx.vdot:.6g} >= 0",
            cx.to_dict(),
        )
    return (
        "not-falsified",
        f"no configuration with V' >= 0 outside sigma found in {vs.evaluations} evaluations "
        f"(best V' = {vs.best_vdot:.6g})",
        None,
    )


def _check_paper_sigma(ctx: LemmaContext) -> CheckResult:
    res = _falsification(ctx)
    bad = [v.counterexample for v in res.readings.values() if v.counterexample is not None]
    sims = [cx for cx in bad if cx.kind == "simulation"]
    if sims:
        cx = max(sims, key=_ratio)
        names = ", ".join(x.reading for x in bad)
        return (
            "fails",
            f"N = {ctx.robots}: converged swarm ({cx.start} start) has {cx.reading} = "
            f"{cx.value:.6g} > {cx.limit:.6g}; readings falsified: {names}",
            cx.to_dict(),
        )
    return (
        "not-falsified",
        f"N = {ctx.robots}: no converged run violated sigma = {res.sigma:.6g} under any "
        f"reading ({len(res.observations)} runs)",
        None,
    )


# --------------------------------------------------------------------------- corrected bounds


def _ratio(cx: Counterexample) -> float:
    return cx.ratio


def _certificate(ctx: LemmaContext) -> RadiusCertificate:
    if ctx.certificate is not None:
        return ctx.certificate
    return certify_radius(ctx.exact, robots=ctx.robots, dim=ctx.dim)


def _check_farthest(ctx: LemmaContext) -> CheckResult:
    cert = _certificate(ctx)
    if cert.status != "proved":
        return "not-proved", f"N = {ctx.robots}: {cert.reason}", None
    # the caller's verdicts are only reused for the certificate they were computed on
    mine = ctx.certificate is not None
    second = ctx.checked if mine and ctx.checked is not None else None
    if second is None:
        second = check_certificate(cert, ctx.exact)
    third = ctx.recheck if mine and ctx.recheck is not None else None
    if third is None:
        third = recheck_certificate(cert, ctx.exact)
    if second and third.status == "holds":
        return (
            "holds",
            f"N = {ctx.robots}: R* = {_fmt(cert.bound)} ({_cells(len(cert.cells))}); "
            f"check_certificate and the sympy re-check ({third.inequalities} inequalities) agree",
            None,
        )
    why = "; ".join(third.failures) or "check_certificate rejected it"
    return "not-proved", f"N = {ctx.robots}: certificate did not re-check: {why}", None


def _fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.6g}"


def _cells(k: int) -> str:
    return f"{k} cell" if k == 1 else f"{k} cells"


def _check_vbound(ctx: LemmaContext) -> CheckResult:
    b = vdot_sum_sq_bound(ctx.exact, ctx.robots)
    if b.status != "proved" or b.bound_sum_sq is None:
        return "not-proved", f"N = {ctx.robots}: {b.reason}", None
    return (
        "holds",
        f"N = {ctx.robots}: V' < 0 whenever sum|e|^2 > {float(b.bound_sum_sq):.6g} "
        f"(RMS radius > {b.bound_rms:.4g}); exact rational constants c = {b.c}, k = {b.k1}",
        None,
    )


LEMMAS: tuple[Lemma, ...] = (
    Lemma(
        "centroid",
        "eq. (10): the centroid is invariant, sum_i p_i' = 0",
        "eq. (8) with any F; pairwise distances s_ij > 0",
        "holds",
        _check_centroid,
        per_robots=False,
    ),
    Lemma(
        "vdot_identity",
        "eq. (14): V' = -1/2 sum_i sum_{j!=i} F(s_ij - d) s_ij, V = 1/2 sum |e_i|^2",
        "eq. (8) with any F; s_ij > 0",
        "holds",
        _check_vdot,
        per_robots=False,
    ),
    Lemma(
        "sum_squares",
        "sum_{i<j} s_ij^2 = N sum_i |e_i|^2",
        "none (an algebraic identity)",
        "holds",
        _check_sum_squares,
        per_robots=False,
    ),
    Lemma(
        "paper_eq18",
        "the step to eq. (18): g(s) >= G_amin for every s > d",
        "eq. (4), slopes >= G_amin on the attraction side",
        "fails",
        _check_eq18,
        per_robots=False,
    ),
    Lemma(
        "paper_vdot",
        "the paper's conclusion: V' < 0 whenever sum|e_i|^2 > sigma^2",
        "eq. (4); sigma = sqrt(beta d / (2 N alpha))",
        "fails",
        _check_paper_vdot,
    ),
    Lemma(
        "paper_sigma",
        "the paper's theorem: the swarm ends inside sigma (any of the three readings)",
        "eq. (4); sigma = sqrt(beta d / (2 N alpha))",
        "fails",
        _check_paper_sigma,
    ),
    Lemma(
        "farthest_robot",
        "every farthest robot moves inward whenever max_i |e_i| >= R*(N)",
        "exact piecewise linear-fractional F; N >= 2; any dimension",
        "holds",
        _check_farthest,
    ),
    Lemma(
        "vdot_sum_squares",
        "V' < 0 whenever sum|e_i|^2 > B(N) (sound Lyapunov statement, grows like N^2)",
        "piecewise-linear F saturating at A_max > 0",
        "holds",
        _check_vbound,
    ),
)


def get_lemma(name: str) -> Lemma:
    """The registered lemma called ``name`` (``KeyError`` if none)."""
    for lem in LEMMAS:
        if lem.name == name:
            return lem
    raise KeyError(name)


def run_lemma(lemma: Lemma, ctx: LemmaContext) -> LemmaResult:
    """Run one obligation."""
    status, detail, cx = lemma.check(ctx)
    return LemmaResult(lemma.name, lemma.statement, lemma.expected, status, detail, cx)


def run_lemmas(ctx: LemmaContext, names: tuple[str, ...] | None = None) -> tuple[LemmaResult, ...]:
    """Run every registered obligation (or those in ``names``) for ``ctx``."""
    return tuple(run_lemma(lem, ctx) for lem in LEMMAS if names is None or lem.name in names)


def obligation(name: str) -> tuple[Lemma, Callable[..., LemmaResult]]:
    """The lemma ``name`` and a ``check(design, **context)`` that runs it.

    ``context`` holds further :class:`LemmaContext` fields (``robots``, ``dim``, ``seed``,
    ``counts``, ...), with that class's defaults. This is what each module in ``proofs/``
    exposes as ``LEMMA, check``.
    """
    lemma = get_lemma(name)

    def check(design: Design, **context: Any) -> LemmaResult:
        """Run the obligation for ``design``."""
        return run_lemma(lemma, LemmaContext(design, **context))

    return lemma, check


def obligation_main(name: str, argv: Sequence[str] | None = None) -> int:
    """Command line of a ``proofs/lemma_*.py`` file: ``[RULES.yaml] [N]``.

    Prints the status next to the documented one and returns 0 when they agree.
    """
    args = list(sys.argv[1:] if argv is None else argv)
    path = args[0] if args else "examples/paper.yaml"
    robots = int(args[1]) if len(args) > 1 else 30
    _, check = obligation(name)
    res = check(load_design(path), robots=robots)
    print(f"{res.name}: {res.status} (documented: {res.expected})\n  {res.detail}")
    return 0 if res.status == res.expected else 1
