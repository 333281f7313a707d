"""Resource limits: what a run will cost, estimated before anything is allocated.

Each function takes the sizes a command was asked for, estimates the memory and the work, and
raises :class:`~fuzzynsb.errors.LimitError` (exit 2) when an estimate passes its limit, with a
message that gives the estimate, the limit and how to go further. The functions are pure
arithmetic: the readers and the command line call them with the values they have read, and
the limits are documented (with the time and memory measured at each) in the docs' limits
page.

The limits are sized for a 2-core machine with a few GiB free: the work limits are counts of
operations (pair interactions, grid evaluations), not seconds, so a faster pair field moves the
time at a limit, not the limit.

>>> check_simulation(robots=1000, dim=2, steps=5000, frames=101)
>>> check_simulation(robots=1_000_000, dim=2, steps=2, frames=3)
Traceback (most recent call last):
...
fuzzynsb.errors.LimitError: robots.count: 2e+12 pair interactions (1000000 robots x 2 steps) ...
>>> check_document_size(4096)
>>> check_count(10**9, limit=MAX_OUTPUT_POINTS, key="output.points", what="points")
Traceback (most recent call last):
...
fuzzynsb.errors.LimitError: output.points: 1000000000 points is over the limit of 50000 ...
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Final

from fuzzynsb.errors import LimitError

__all__ = [
    "MAX_BAND_NODES",
    "MAX_CERTIFICATE_BYTES",
    "MAX_CERTIFICATE_ITEMS",
    "MAX_COUNTS",
    "MAX_DOCUMENT_BYTES",
    "MAX_DOCUMENT_DEPTH",
    "MAX_DOCUMENT_NODES",
    "MAX_INPUT_POINTS",
    "MAX_MAGNITUDE",
    "MAX_MEMORY_BYTES",
    "MAX_OUTPUT_POINTS",
    "MAX_PAIR_STEPS",
    "MAX_POINT_BYTES",
    "MAX_SAMPLES",
    "MAX_SEED",
    "MAX_SETS",
    "MAX_SUBSTEPS",
    "MAX_SWEEP_POINTS",
    "MAX_THREADS",
    "MAX_VERIFY_ROBOTS",
    "check_count",
    "check_document_size",
    "check_simulation",
    "check_verify_robots",
    "simulation_bytes",
]

#: Largest YAML document read, in bytes (a scenario with 100,000 explicit 3-D positions is ~7 MB).
MAX_DOCUMENT_BYTES: Final = 16 * 2**20
#: Largest certificate file read (``fuzzynsb check``): the bound over equilibria of a large swarm
#: keeps a matrix of up to 401 x 401 rationals per cell.
MAX_CERTIFICATE_BYTES: Final = 512 * 2**20
#: Longest list of a certificate file (cells, stages, parts, pieces, multipliers, envelope nodes):
#: what is checked stays bounded (the searches make at most a few hundred of each).
MAX_CERTIFICATE_ITEMS: Final = 100_000
#: Largest number of nodes of a YAML document, counting every alias at its expanded size.
MAX_DOCUMENT_NODES: Final = 1_000_000
#: Deepest nesting of a YAML document.
MAX_DOCUMENT_DEPTH: Final = 64
#: Largest number of ordered pair interactions of a simulation (robots * (robots - 1) * steps).
MAX_PAIR_STEPS: Final = 10**10
#: Largest estimated memory of one simulation (frames, per-step metrics, working arrays).
MAX_MEMORY_BYTES: Final = 4 * 2**30
#: Largest ``input.points`` (the discrete input universe handed to scikit-fuzzy).
MAX_INPUT_POINTS: Final = 1_000_000
#: Largest ``output.points`` (the discrete output universe; the centroid integrates over it).
MAX_OUTPUT_POINTS: Final = 50_000
#: Largest ``optimize --samples`` (LP grid points per piece of F).
MAX_SAMPLES: Final = 10_000
#: Largest ``verify --robots``: the falsification search evaluates all pairs of N robots (in O(N)
#: memory, with the compiled pair kernel).
MAX_VERIFY_ROBOTS: Final = 100_000
#: Largest magnitude of a number of a rules file (its powers in the certificates stay finite).
MAX_MAGNITUDE: Final = 10**15
#: Most nodes ``verify --band-nodes`` may give one exhaustive search in the banded model.
MAX_BAND_NODES: Final = 10**9
#: Largest random seed (numpy's seeds are 0 .. 2**32 - 1 for the legacy generator).
MAX_SEED: Final = 2**32 - 1
#: Largest count of each kind a falsification search may be given (``verify --evaluations``,
#: ``--runs``, ``--steps``, ``--continued``, a sweep's ``counts:``): a run of ``steps`` Euler
#: steps of N robots costs ``steps * N**2 / 2`` pair interactions.
MAX_COUNTS: Final[Mapping[str, int]] = MappingProxyType(
    {"evaluations": 10**7, "runs": 10**5, "steps": 10**8, "continued": 10**4}
)
#: Most fuzzy sets of one variable of a design (and rules): the exact pieces of F grow with the
#: square of it (``Nf`` up to 100; the paper's designs have 7 sets).
MAX_SETS: Final = 201
#: Largest ``time.max_substeps`` (sub-steps of one ``dt`` step of an adaptive simulation; each
#: evaluates the velocity, about 0.1 ms for a few robots). Sub-steps count against
#: :data:`MAX_PAIR_STEPS` too, as the run goes.
MAX_SUBSTEPS: Final = 100_000
#: Largest ``NUMBA_NUM_THREADS`` (numba crashes starting 100,000 threads; 4,096 run).
MAX_THREADS: Final = 1024

_GIB = 2**30


def _size(n: float) -> str:
    return f"{n / _GIB:.3g} GiB" if n >= _GIB / 10 else f"{n / 2**20:.3g} MiB"


def check_document_size(size: int, *, file: str | Path | None = None) -> None:
    """Refuse a document of ``size`` bytes over :data:`MAX_DOCUMENT_BYTES`."""
    if size > MAX_DOCUMENT_BYTES:
        raise LimitError(
            f"document larger than {MAX_DOCUMENT_BYTES} bytes",
            file=file,
            expected=f"a YAML file of at most {_size(MAX_DOCUMENT_BYTES)}",
        )


def check_count(
    value: int,
    *,
    limit: int,
    key: str,
    what: str,
    file: str | Path | None = None,
    line: int | None = None,
    hint: str | None = None,
) -> None:
    """Refuse a count ``value`` (points, samples, robots) over ``limit``."""
    if value > limit:
        raise LimitError(
            f"{value} {what} is over the limit of {limit}",
            file=file,
            line=line,
            key=key,
            expected=hint or f"at most {limit} {what}",
        )


def simulation_bytes(*, robots: int, dim: int, steps: int, frames: int) -> int:
    """Estimated peak memory of a simulation, in bytes.

    Saved frames (``frames * robots * dim`` doubles), about 16 working copies of the positions
    and velocities, nine per-step metric series, and the pair field's block of at most
    :math:`2^{17}` pair entries of ``dim + 4`` doubles each.
    """
    state = 8 * robots * dim * (frames + 16)
    series = 8 * 9 * (steps + 1)
    pairs = 8 * min(robots * robots, 2**17) * (dim + 4)
    return state + series + pairs


def check_simulation(
    *,
    robots: int,
    dim: int,
    steps: int,
    frames: int,
    file: str | Path | None = None,
) -> None:
    """Refuse a simulation over :data:`MAX_PAIR_STEPS` or :data:`MAX_MEMORY_BYTES`.

    Parameters
    ----------
    robots, dim, steps : int
        The swarm size, its dimension and the number of steps.
    frames : int
        The number of saved frames (``steps // save_every + 2`` at most).
    file : optional
        The scenario file, for the message.
    """
    work = robots * (robots - 1) * steps
    if work > MAX_PAIR_STEPS:
        raise LimitError(
            f"{work:.3g} pair interactions ({robots} robots x {steps} steps) is over the limit "
            f"of {MAX_PAIR_STEPS:.3g}",
            file=file,
            key="robots.count",
            expected="fewer robots or steps: the work grows like robots**2 x steps",
        )
    need = simulation_bytes(robots=robots, dim=dim, steps=steps, frames=frames)
    if need > MAX_MEMORY_BYTES:
        raise LimitError(
            f"about {_size(need)} of memory ({frames} saved frames of {robots} robots) is over "
            f"the limit of {_size(MAX_MEMORY_BYTES)}",
            file=file,
            key="time.save_every",
            expected="fewer saved frames (a larger time.save_every) or fewer robots",
        )


# ----------------------------------------------------------------- sweeps

#: Most points of one sweep: the product of its grid's axis lengths and ``repeat``, checked on
#: the spec before any point is expanded.
MAX_SWEEP_POINTS: Final = 100_000
#: Largest point file a sweep's store reads back (a row is a few KiB; a larger file is corrupt).
MAX_POINT_BYTES: Final = 2**20


def check_verify_robots(
    robots: int, *, key: str, file: str | Path | None = None, line: int | None = None
) -> None:
    """Refuse a ``verify`` swarm over :data:`MAX_VERIFY_ROBOTS` (``--robots``, ``grid.robots``).

    >>> check_verify_robots(10**9, key="grid.robots")
    Traceback (most recent call last):
    ...
    fuzzynsb.errors.LimitError: grid.robots: 1000000000 robots is over the limit of 100000 ...
    """
    check_count(
        robots,
        limit=MAX_VERIFY_ROBOTS,
        key=key,
        what="robots",
        file=file,
        line=line,
        hint=f"at most {MAX_VERIFY_ROBOTS} robots: the search evaluates every pair; "
        "simulate larger swarms with fuzzynsb simulate",
    )
