"""Orchestration of ``fuzzynsb verify``: lemmas, the paper's verdicts, the certified bound.

For one swarm size :func:`verify_design` runs, in order,

1. :func:`fuzzynsb.bounds.farthest.certify_radius`, then
   :func:`~fuzzynsb.bounds.check.check_certificate` and the independent sympy re-check
   (:func:`fuzzynsb.bounds.recheck.recheck_certificate`) on its certificate;
2. the falsification engine (:func:`fuzzynsb.theory.falsify.falsify_paper`) against the paper's
   :math:`\\sigma` under the three readings, within its count budget
   (:class:`~fuzzynsb.theory.results.Counts`; an optional wall-clock cap may end it sooner,
   and the report then says so);
3. the V-based statement (:func:`fuzzynsb.bounds.vbound.vdot_sum_sq_bound`);
4. the eventual radius (:func:`fuzzynsb.bounds.eventual_search.certify_eventual`), started
   from the checked :math:`R^*`, or from the V-based statement where :math:`R^*` fails;
5. the search for the widest equilibrium (:func:`fuzzynsb.theory.equilibria.find_equilibria`):
   the lower end of the bracket on where swarms end up, whose upper end is 4 — in the full
   dimension up to :data:`EQUILIBRIA_FULL_MAX` robots, on the line only (chains, the widest
   equilibria found at every smaller size) up to :data:`EQUILIBRIA_CHAIN_MAX`, not at all
   beyond (its least-squares solves grow like :math:`N^3`);
6. the proof obligations of :mod:`fuzzynsb.theory.lemmas` (symbolic identities once, the rest per
   N), handed the results of 1-4 so that nothing is computed twice;

and reports the worst radius observed in converged simulations and the tightness
:math:`R^*/\\text{observed}`. :func:`verify_sizes` does this for several sizes, each with the
same counts.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Iterator, Mapping, Sequence
from fractions import Fraction

from fuzzynsb.bounds.certificate import ExactForce, RadiusCertificate
from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.cutbalance_search import (
    BAND_NODES,
    CELL_RATIO,
    MAX_WINDOWS,
    MIN_RATIO,
    WINDOW_WIDTH,
    certify_cut_balance,
    valid_max_windows,
    valid_window_width,
)
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.eventual_search import certify_eventual
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.recheck import recheck_certificate
from fuzzynsb.bounds.vbound import VdotBound, vdot_sum_sq_bound
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.fuzzy.envelope import LowerEnvelope, envelope_failures, lower_envelope
from fuzzynsb.io.limits import MAX_BAND_NODES
from fuzzynsb.io.validate import dimension, integer, number, positive_number, robot_count
from fuzzynsb.theory.counts import Counts, counts_for
from fuzzynsb.theory.equilibria import EquilibriumSearch, find_equilibria
from fuzzynsb.theory.falsify import falsify_paper
from fuzzynsb.theory.lemmas import LemmaContext, run_lemmas
from fuzzynsb.theory.report import (
    ENTRY_FACTOR,
    EQUILIBRIA_CHAIN_MAX,
    EQUILIBRIA_FULL_MAX,
    VerifyReport,
)
from fuzzynsb.theory.results import SearchBudget

__all__ = [
    "DEFAULT_ROBOTS",
    "ENTRY_FACTOR",
    "EQUILIBRIA_CHAIN_MAX",
    "EQUILIBRIA_FULL_MAX",
    "VerifyReport",
    "certified_force",
    "verify_design",
    "verify_sizes",
]

#: The table of ``fuzzynsb verify`` without ``--robots``.
DEFAULT_ROBOTS: tuple[int, ...] = (2, 5, 10, 20, 30, 50, 100)


@functools.lru_cache(maxsize=32)
def certified_force(design: Design) -> tuple[ExactForce, LowerEnvelope | None]:
    """What the certificates of ``design`` are built on: its exact pieces, or, for a
    ``defuzzify: centroid`` design, its certified lower envelope
    (:func:`fuzzynsb.fuzzy.envelope.lower_envelope`, checked here).

    Kept for the process (equal designs give equal, immutable results), so verifying one
    centroid design at several sizes, or again, builds and checks its envelope once.

    A design with neither (a center-average design with Gaussian sets, or a centroid design
    whose envelope cannot be certified: an output set narrower than its grid) is returned as
    it is, and its certificates say why they are not proved.
    """
    if design.pieces is not None or design.spec.defuzzify != "centroid":
        return design, None
    try:
        env = lower_envelope(design)
    except ValueError:  # an interval without a certified floor: certify nothing
        return design, None
    failed = envelope_failures(env, design)
    if failed:  # pragma: no cover - the construction checks every interval it keeps
        raise RuntimeError(f"lower envelope failed its check: {sorted(failed)}")
    return env, env


def _sqrt_up(x: Fraction) -> float:
    """The smallest float whose square is at least ``x`` (exact outward rounding).

    >>> _sqrt_up(Fraction(2)) ** 2 >= 2, _sqrt_up(Fraction(9, 4))
    (True, 1.5)
    """
    r = math.sqrt(float(x))
    while Fraction(r) ** 2 < x:
        r = math.nextafter(r, math.inf)
    while r > 0 and Fraction(math.nextafter(r, 0.0)) ** 2 >= x:
        r = math.nextafter(r, 0.0)
    return r


def verify_design(
    design: Design,
    robots: int,
    dim: int = 2,
    *,
    counts: Counts | Mapping[str, int] | None = None,
    seed: int = 0,
    time_limit: float | None = None,
    equilibrium_starts: int = 8,
    equilibrium_bound: bool = False,
    min_cell_ratio: float = MIN_RATIO,
    band_nodes: int = BAND_NODES,
    window_width: float = WINDOW_WIDTH,
    max_windows: int = MAX_WINDOWS,
    force: tuple[ExactForce, LowerEnvelope | None] | None = None,
) -> VerifyReport:
    """Verify the paper's theorem and certify the corrected bound for one ``N``.

    Parameters
    ----------
    design:
        A :class:`fuzzynsb.fuzzy.design.Design`.
    robots:
        ``N >= 2``.
    dim:
        ``n`` in 1..3.
    counts:
        The falsification search's count budget (:class:`fuzzynsb.theory.counts.Counts`; the
        same counts give the same report on any machine), or a mapping of the fields that
        differ from :func:`~fuzzynsb.theory.counts.default_counts` of ``robots``, or ``None``
        for those defaults (:func:`~fuzzynsb.theory.counts.counts_for`).
    seed:
        Random seed of the search.
    time_limit:
        An optional wall-clock cap on the falsification search, in seconds (``None``: none).
        When it ends the search before the counts, ``falsification.stopped`` is
        ``"time-limit"`` and the verdicts depend on the machine.
    equilibrium_starts:
        Random starts of the equilibrium search (on top of its structured seeds).
    equilibrium_bound:
        Also certify the cut-balance bound over equilibria
        (:func:`fuzzynsb.bounds.cutbalance_search.certify_cut_balance`; seconds to minutes).
        With ``dim == 1`` it uses the exact pair terms of robots on a line (lower, for the line
        only).
    min_cell_ratio:
        The narrowest cell that search tries, as a ratio :math:`R_b/R_a > 1` (its
        ``min_ratio``): smaller is tighter and slower.
    band_nodes:
        Node budget of each cell that search tries in the banded model (its ``band_nodes``;
        a count; 0 turns the banded model off).
    window_width:
        Smallest window width of that search, in units of ``d`` (its ``min_width``): smaller
        is tighter and slower for swarms a few ``d`` across.
    max_windows:
        Largest window count of that search (its ``max_windows``, from
        :data:`~fuzzynsb.bounds.cutbalance_search.MAX_WINDOWS` to ``WINDOW_LIMIT``): larger
        is tighter and slower for swarms many ``d`` across.
    force:
        :func:`certified_force` of ``design``, when the caller has it (it is computed
        otherwise; for a centroid design that takes seconds).

    Returns
    -------
    VerifyReport
    """
    robot_count(robots)
    dimension(dim)
    if time_limit is not None:
        positive_number(time_limit, key="time_limit")
    counts = counts_for(robots, counts)
    number(min_cell_ratio, key="min_cell_ratio", above=1, below=CELL_RATIO)
    integer(band_nodes, key="band_nodes", minimum=0, maximum=MAX_BAND_NODES)
    valid_window_width(window_width, key="window_width")
    valid_max_windows(max_windows)
    t0 = time.perf_counter()
    exact, envelope = certified_force(design) if force is None else force
    cert = certify_radius(exact, robots=robots, dim=dim)
    checked = bool(check_certificate(cert, exact)) if cert.status == "proved" else False
    entry = _entry(exact, cert, robots, dim) if checked else None
    recheck = recheck_certificate(cert, exact)
    fal = falsify_paper(design, robots, dim, budget=SearchBudget(counts, seed, time_limit))
    vb = vdot_sum_sq_bound(exact, robots)
    eventual = _eventual(exact, cert if checked else None, vb)
    equilibria = _equilibria(design, robots, dim, starts=equilibrium_starts, seed=seed)
    cut_balance = (
        certify_cut_balance(
            exact,
            eventual,
            line=dim == 1,
            min_ratio=min_cell_ratio,
            band_nodes=band_nodes,
            min_width=window_width,
            max_windows=max_windows,
        )
        if equilibrium_bound
        else None
    )
    ctx = LemmaContext(
        design=design,
        robots=robots,
        dim=dim,
        seed=seed,
        falsification=fal,
        certificate=cert,
        checked=checked,
        recheck=recheck,
        counts=counts,
        time_limit=time_limit,
        force=envelope,
    )
    lemmas = run_lemmas(ctx)
    candidates: list[tuple[float, str]] = []
    if cert.status == "proved" and checked and recheck.status == "holds" and cert.bound is not None:
        candidates.append((float(cert.bound), str(cert.theorem)))
    if vb.status == "proved" and vb.bound_sum_sq is not None:
        # max_i |e_i|^2 <= sum |e_i|^2 and sum |e_i|^2 <= B eventually (docs/paper.rst), so
        # sqrt(B), rounded up exactly, is also an eventual radius bound
        candidates.append(
            (
                _sqrt_up(Fraction(vb.bound_sum_sq)),
                "V-based: V' < 0 outside sum|e|^2 <= B(N), so eventually max|e_i| <= sqrt(B)"
                " (docs/paper.rst)",
            )
        )
    bound, theorem = min(candidates) if candidates else (None, "")
    worst = fal.observed["max_radius"]
    tight = bound / worst if bound is not None and math.isfinite(worst) and worst > 0 else None
    # a run "converged" when its largest speed fell below 1e-6 d, so it may still sit a
    # hair outside an equilibrium: allow that slack before calling it a contradiction
    slack = 1e-4 * float(design.distance)
    limits = [b for b in (bound, eventual.bound) if b is not None]
    consistent = not math.isfinite(worst) or all(worst <= float(b) + slack for b in limits)
    return VerifyReport(
        robots=robots,
        dim=dim,
        status="proved" if bound is not None else "not-proved",
        lemmas=lemmas,
        falsification=fal,
        certificate=cert,
        certificate_checked=checked,
        entry=entry,
        recheck=recheck,
        vbound=vb,
        eventual=eventual,
        equilibria=equilibria,
        bound=bound,
        theorem=theorem,
        tightness=tight,
        consistent=consistent,
        elapsed=time.perf_counter() - t0,
        cut_balance=cut_balance,
        envelope=envelope,
    )


def _entry(
    design: ExactForce, cert: RadiusCertificate, robots: int, dim: int
) -> RadiusCertificate | None:
    """The certificate at ``ENTRY_FACTOR * R*`` (``None`` unless proved and checked)."""
    if cert.bound_exact is None:
        return None
    at = certify_radius(design, robots=robots, dim=dim, r0=float(cert.bound_exact * ENTRY_FACTOR))
    ok = at.status == "proved" and at.inward_speed is not None and at.inward_speed > 0
    return at if ok and check_certificate(at, design) else None


def _equilibria(
    design: Design, robots: int, dim: int, *, starts: int, seed: int
) -> EquilibriumSearch | None:
    """The equilibrium search, in the full dimension or on the line only, by size."""
    if robots <= EQUILIBRIA_FULL_MAX:
        return find_equilibria(design, robots=robots, dim=dim, starts=starts, seed=seed)
    if robots <= EQUILIBRIA_CHAIN_MAX:
        return find_equilibria(design, robots=robots, dim=1, starts=0, seed=seed)
    return None


def _eventual(
    design: ExactForce, cert: RadiusCertificate | None, vb: VdotBound
) -> EventualCertificate:
    """The eventual radius, started from the checked :math:`R^*` (``cert``), or from the
    V-based statement where :math:`R^*` is not available."""
    return certify_eventual(design, cert if cert is not None else vb)


def verify_sizes(
    design: Design,
    robots: Sequence[int],
    dim: int = 2,
    *,
    counts: Counts | Mapping[str, int] | None = None,
    seed: int = 0,
    time_limit: float | None = None,
    equilibrium_bound: bool = False,
    min_cell_ratio: float = MIN_RATIO,
    band_nodes: int = BAND_NODES,
    window_width: float = WINDOW_WIDTH,
    max_windows: int = MAX_WINDOWS,
) -> Iterator[VerifyReport]:
    """:func:`verify_design` for each swarm size in turn, as each finishes.

    Parameters
    ----------
    design, dim, counts, seed, time_limit, equilibrium_bound, min_cell_ratio, band_nodes:
        As for :func:`verify_design`, for each size (a mapping of ``counts`` is applied to
        each size's default counts).
    window_width, max_windows:
        As for :func:`verify_design`.
    robots:
        The swarm sizes.

    Yields
    ------
    VerifyReport
        One per size, in order.
    """
    sizes = tuple(robot_count(n) for n in robots)
    force = certified_force(design)
    for n in sizes:
        yield verify_design(
            design,
            n,
            dim,
            counts=counts,
            seed=seed,
            time_limit=time_limit,
            equilibrium_bound=equilibrium_bound,
            min_cell_ratio=min_cell_ratio,
            band_nodes=band_nodes,
            window_width=window_width,
            max_windows=max_windows,
            force=force,
        )
