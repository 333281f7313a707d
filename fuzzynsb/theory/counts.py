"""The count budget of the falsification searches: the same answer on any machine.

:class:`Counts` says how many :math:`\\dot V` evaluations, simulations and Euler steps the
searches of :mod:`fuzzynsb.theory.falsify` may spend; a search stops when they run out, never
on the clock. This module is light (no numpy), so the command line can show the defaults
without loading the engines.

>>> Counts().runs, DEFAULT_COUNTS == Counts(), default_counts(30) == DEFAULT_COUNTS
(12, True, True)
>>> default_counts(1000)
Counts(evaluations=6, runs=12, steps=200, continued=10)
>>> Counts(runs=0)
Traceback (most recent call last):
...
fuzzynsb.errors.InputError: runs: runs must be an integer from 1 to 100000, got 0
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

from fuzzynsb.errors import InputError
from fuzzynsb.io.limits import MAX_COUNTS
from fuzzynsb.io.validate import integer, robot_count

__all__ = ["DEFAULT_COUNTS", "DEFAULT_COUNTS_UP_TO", "Counts", "counts_for", "default_counts"]


@dataclass(frozen=True)
class Counts:
    """A search budget in counts: the same answer on any machine, however loaded.

    Each count is an integer from 1 to its entry of :data:`fuzzynsb.io.limits.MAX_COUNTS`.

    Attributes
    ----------
    evaluations:
        :math:`\\dot V` evaluations of the Lyapunov search (random phase and local
        optimisation together).
    runs:
        Simulations of the simulation search; the adversarial starts always run, so this
        caps the random ones after them (a continued start counts once).
    steps:
        Euler steps of one simulation piece; an adversarial start that has not converged is
        continued from where it stopped, up to ``continued`` pieces in all.
    continued:
        Pieces one adversarial start may take.
    """

    evaluations: int = 400
    runs: int = 12
    steps: int = 20_000
    continued: int = 10

    def __post_init__(self) -> None:
        for name, limit in MAX_COUNTS.items():
            integer(getattr(self, name), key=name, minimum=1, maximum=limit)


#: The count budget every search gets unless told otherwise (``verify``'s defaults).
DEFAULT_COUNTS = Counts()

#: Up to this many robots the default counts are :data:`DEFAULT_COUNTS`.
DEFAULT_COUNTS_UP_TO = 100

#: Below this many steps per piece a default budget runs each fixed start once, and no more.
_FEW_STEPS = 100


def default_counts(robots: int) -> Counts:
    """The default count budget of the searches for ``robots`` robots.

    Up to :data:`DEFAULT_COUNTS_UP_TO` robots it is :data:`DEFAULT_COUNTS`. Above, one step
    or evaluation costs :math:`N^2/2` pair interactions, so the steps and evaluations shrink
    by :math:`f = (100/N)^2` and the search's pair work stays about that of :math:`N = 100`:

    .. math::

        \\text{steps} = \\max(1, \\lfloor 20000 f \\rfloor), \\qquad
        \\text{evaluations} = \\max(6, \\lfloor 400 f \\rfloor),

    and once a piece has fewer than 100 steps (:math:`N > 1414`) each adversarial start runs
    once (``continued = 1``) and no random start follows (``runs = 1``). The budget depends on
    ``N`` alone, never on the machine.

    >>> default_counts(10_000)
    Counts(evaluations=6, runs=1, steps=2, continued=1)
    """
    n = robot_count(robots)
    if n <= DEFAULT_COUNTS_UP_TO:
        return DEFAULT_COUNTS
    d = DEFAULT_COUNTS
    scale = (DEFAULT_COUNTS_UP_TO / n) ** 2
    steps = max(1, int(d.steps * scale))
    few = steps < _FEW_STEPS
    return Counts(
        evaluations=max(6, int(d.evaluations * scale)),
        runs=1 if few else d.runs,
        steps=steps,
        continued=1 if few else d.continued,
    )


def counts_for(robots: int, given: Counts | Mapping[str, int] | None = None) -> Counts:
    """The counts one size's search gets: ``given`` itself when it is a :class:`Counts`, else
    :func:`default_counts` with the fields in ``given`` (a mapping) replaced.

    >>> counts_for(1000, {"runs": 3})
    Counts(evaluations=6, runs=3, steps=200, continued=10)
    """
    if isinstance(given, Counts):
        return given
    base = default_counts(robots)
    if not given:
        return base
    unknown = sorted(set(given) - set(MAX_COUNTS))
    if unknown:
        raise InputError(
            f"unknown count {unknown[0]!r}", key="counts", expected=", ".join(MAX_COUNTS)
        )
    return replace(base, **given)
