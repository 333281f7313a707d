"""Result types of the falsification engine (:mod:`fuzzynsb.theory.falsify`) and its budget.

* :class:`Counterexample` -- a configuration or a run that contradicts the paper's bound,
  and :func:`counterexample_scenario`, the scenario that ``fuzzynsb simulate`` replays;
* :class:`VdotSearch` -- the Lyapunov search's result, :class:`Observation` -- one
  simulation, :class:`SimulationSearch` -- the simulation search's result,
  :class:`ReadingVerdict` -- the verdict on one reading,
  :class:`FalsificationResult` -- all of it for one swarm size;
* :class:`SearchBudget` -- the counts (:class:`~fuzzynsb.theory.counts.Counts`), the seed and an
  optional wall-clock cap one search is given, and :data:`StopReason`, which of them ended it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError
from fuzzynsb.io.validate import positive_number, type_name
from fuzzynsb.theory.counts import DEFAULT_COUNTS, Counts
from fuzzynsb.theory.paper import Reading

__all__ = [
    "Counterexample",
    "FalsificationResult",
    "FalsifyStatus",
    "Observation",
    "ReadingVerdict",
    "SearchBudget",
    "SimulationSearch",
    "StopReason",
    "VdotSearch",
    "counterexample_scenario",
    "positions_tuple",
    "replay_scenario",
]

#: What a search can conclude (never "proved").
FalsifyStatus = Literal["falsified", "not-falsified"]


#: Why a search stopped: its counts ran out (the normal end), or the optional wall-clock cap
#: cut it short first (then its answer depends on the machine's speed and load).
StopReason = Literal["counts", "time-limit"]


@dataclass(frozen=True)
class SearchBudget:
    """What one search may spend, and where its random numbers start.

    Attributes
    ----------
    counts:
        The budget in counts (:class:`Counts`): a search stops when they run out, so its
        answer does not depend on the machine's speed or load.
    seed:
        Random seed.
    seconds:
        An optional wall-clock cap (``None``: none). A search checks it between runs and
        configurations and, when it stops the search before the counts run out, says so
        (``stopped == "time-limit"``): the answer then depends on the machine.
    """

    counts: Counts = DEFAULT_COUNTS
    seed: int = 0
    seconds: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.counts, Counts):
            raise InputError(
                f"got {type_name(self.counts)}", key="counts", expected="a Counts budget"
            )
        if self.seconds is not None:
            positive_number(self.seconds, key="seconds")

    def deadline(self, start: float) -> float:
        """The :func:`time.perf_counter` reading at which the cap is reached (``inf``: none)."""
        return math.inf if self.seconds is None else start + self.seconds


def positions_tuple(p: NDArray[np.float64]) -> tuple[tuple[float, ...], ...]:
    """Positions as a tuple of float tuples (hashable, JSON-ready).

    >>> positions_tuple(np.array([[0.0, 1.0], [2.0, 3.0]]))
    ((0.0, 1.0), (2.0, 3.0))
    """
    return tuple(tuple(float(x) for x in row) for row in p)


@dataclass(frozen=True)
class Counterexample:
    """A configuration or a run that contradicts the paper's bound.

    Attributes
    ----------
    kind:
        ``"vdot"`` (a configuration with :math:`\\sum\\lVert e\\rVert^2 > \\sigma^2` and
        :math:`\\dot V \\ge 0`) or ``"simulation"`` (a run whose converged final state violates
        the reading).
    reading:
        ``"sum_sq"``, ``"max_radius"`` or ``"diameter"``.
    robots, dim:
        ``N`` and ``n``.
    sigma:
        The paper's :math:`\\sigma` for this ``N``.
    value, limit:
        The reading's value and its limit (:math:`\\sigma^2` for ``sum_sq``, else :math:`\\sigma`)
        at the configuration (``vdot``) or the final state (``simulation``).
    vdot:
        :math:`\\dot V` at the configuration (``vdot``) or at the start (``simulation``).
    start:
        Label of the start shape (``"ring"``, ``"line"``, ...).
    positions:
        The configuration (``vdot``) or the start positions (``simulation``).
    final_positions:
        Final positions of a simulation, else ``None``.
    dt, steps, converged, max_speed:
        The run's time step, steps taken, convergence flag and final largest speed
        (``vdot``: ``dt`` is the suggested replay step, ``steps`` 0).
    final:
        All three readings at the final state (or at the configuration).
    """

    kind: Literal["vdot", "simulation"]
    reading: Reading
    robots: int
    dim: int
    sigma: float
    value: float
    limit: float
    vdot: float
    start: str
    positions: tuple[tuple[float, ...], ...]
    final_positions: tuple[tuple[float, ...], ...] | None
    dt: float
    steps: int
    converged: bool
    max_speed: float
    final: dict[Reading, float] = field(default_factory=dict)

    @property
    def ratio(self) -> float:
        """``value / limit`` (> 1 means the reading is violated)."""
        return self.value / self.limit if self.limit > 0 else math.inf

    def to_dict(self, *, include_positions: bool = False) -> dict[str, object]:
        """JSON-ready summary (positions only on request: they can be long)."""
        out: dict[str, object] = {
            "kind": self.kind,
            "reading": self.reading,
            "robots": self.robots,
            "dim": self.dim,
            "sigma": self.sigma,
            "value": self.value,
            "limit": self.limit,
            "ratio": self.ratio,
            "vdot": self.vdot,
            "start": self.start,
            "dt": self.dt,
            "steps": self.steps,
            "converged": self.converged,
            "max_speed": self.max_speed,
            "final": dict(self.final),
        }
        if include_positions:
            out["positions"] = [list(p) for p in self.positions]
            if self.final_positions is not None:
                out["final_positions"] = [list(p) for p in self.final_positions]
        return out


@dataclass(frozen=True)
class ReadingVerdict:
    """Verdict on one reading of the paper's bound.

    Attributes
    ----------
    reading:
        ``"sum_sq"``, ``"max_radius"`` or ``"diameter"``.
    status:
        ``"falsified"`` or ``"not-falsified"``.
    counterexample:
        The strongest counterexample found (largest ``value/limit``), if any.
    worst:
        Largest value of the reading over all converged final states (``nan`` if none).
    limit:
        :math:`\\sigma^2` (``sum_sq``) or :math:`\\sigma`.
    """

    reading: Reading
    status: FalsifyStatus
    counterexample: Counterexample | None
    worst: float
    limit: float

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: ``{status, counterexample, worst, limit}``."""
        return {
            "status": self.status,
            "counterexample": None
            if self.counterexample is None
            else self.counterexample.to_dict(),
            "worst": self.worst,
            "limit": self.limit,
        }


@dataclass(frozen=True)
class VdotSearch:
    """Result of the Lyapunov search (a).

    Attributes
    ----------
    status:
        ``"falsified"`` if a configuration with :math:`\\sum\\lVert e\\rVert^2 > \\sigma^2` and
        :math:`\\dot V \\ge 0` was found, else ``"not-falsified"``.
    counterexample:
        That configuration (the one with the largest :math:`\\dot V`).
    best_vdot:
        Largest :math:`\\dot V` seen subject to the constraint.
    evaluations:
        Number of :math:`\\dot V` evaluations.
    elapsed:
        Seconds used.
    stopped:
        ``"counts"``, or ``"time-limit"`` when the optional wall-clock cap ended it first.
    """

    status: FalsifyStatus
    counterexample: Counterexample | None
    best_vdot: float
    evaluations: int
    elapsed: float
    stopped: StopReason = "counts"


@dataclass(frozen=True)
class Observation:
    """One simulation from one start.

    Attributes
    ----------
    start:
        Label of the start shape.
    positions, final_positions:
        Start and final positions.
    dt, steps, converged, max_speed, status:
        From :class:`fuzzynsb.swarm.dynamics.AggregationRun` (``status`` ``"error"`` if the run
        raised).
    final:
        ``{"sum_sq", "max_radius", "diameter"}`` at the final state.
    vdot0:
        :math:`\\dot V` at the start.
    """

    start: str
    positions: NDArray[np.float64]
    final_positions: NDArray[np.float64]
    dt: float
    steps: int
    converged: bool
    max_speed: float
    status: str
    final: dict[Reading, float]
    vdot0: float


@dataclass(frozen=True)
class SimulationSearch:
    """Result of the simulation search (b).

    Attributes
    ----------
    observations:
        Every simulation run (converged or not), in the order the starts were tried.
    stopped:
        ``"counts"``, or ``"time-limit"`` when the optional wall-clock cap ended it first.
    """

    observations: tuple[Observation, ...]
    stopped: StopReason = "counts"


@dataclass(frozen=True)
class FalsificationResult:
    """Everything the engine found for one ``N`` and ``n``.

    Attributes
    ----------
    robots, dim, sigma, seed:
        The problem and the random seed.
    status:
        ``"falsified"`` if any reading is falsified, else ``"not-falsified"``.
    readings:
        ``{"sum_sq": ReadingVerdict, "max_radius": ..., "diameter": ...}``.
    vdot_search:
        The Lyapunov search's result.
    observations:
        Every simulation run (converged or not).
    observed:
        Largest value of each reading over the *converged* runs (``nan`` if none converged).
    elapsed:
        Seconds used.
    counts, time_limit:
        The count budget and the optional wall-clock cap (seconds, ``None``: none).
    stopped:
        ``"counts"`` when both searches ran to their counts, ``"time-limit"`` when the cap cut
        either short (then the verdicts rest on fewer configurations and runs than the counts
        allow, and depend on the machine).
    """

    robots: int
    dim: int
    sigma: float
    seed: int
    status: FalsifyStatus
    readings: dict[Reading, ReadingVerdict]
    vdot_search: VdotSearch
    observations: tuple[Observation, ...]
    observed: dict[Reading, float]
    elapsed: float
    counts: Counts
    time_limit: float | None = None
    stopped: StopReason = "counts"


def counterexample_scenario(
    cx: Counterexample, *, rules: str, steps: int | None = None, seed: int = 1
) -> dict[str, object]:
    """A scenario dict (the schema of ``docs/scenario.rst``) that ``fuzzynsb simulate`` replays.

    Parameters
    ----------
    cx:
        The counterexample.
    rules:
        The ``rules:`` entry, relative to where the scenario file will be written.
    steps:
        Steps to simulate (default: the counterexample's own steps, at least 1000 for a
        ``vdot`` configuration so the replay shows :math:`V` growing first).
    seed:
        ``robots.seed`` (unused with explicit positions, required by the schema).

    Returns
    -------
    dict
        ``{"rules", "robots": {"count", "dim", "init": {"positions"}, "seed"},
        "time": {"dt", "steps"}}``; no obstacles and no goal, so pure aggregation.

    Examples
    --------
    >>> cx = Counterexample("vdot", "sum_sq", 2, 1, 1.0, 2.0, 1.0, 0.1, "x",
    ...                     ((0.0,), (2.0,)), None, 0.05, 0, False, float("nan"))
    >>> counterexample_scenario(cx, rules="paper.yaml")["robots"]["init"]
    {'positions': [[0.0], [2.0]]}
    """
    n_steps = steps if steps is not None else (cx.steps if cx.steps > 0 else 1000)
    return replay_scenario(cx.positions, rules=rules, dt=cx.dt, steps=n_steps, seed=seed)


def replay_scenario(
    positions: Sequence[Sequence[float]], *, rules: str, dt: float, steps: int, seed: int = 1
) -> dict[str, object]:
    """A pure-aggregation scenario dict that starts at ``positions`` (``docs/scenario.rst``).

    >>> replay_scenario(((0.0,), (2.0,)), rules="r.yaml", dt=0.1, steps=5)["time"]
    {'dt': 0.1, 'steps': 5}
    """
    return {
        "rules": rules,
        "robots": {
            "count": len(positions),
            "dim": len(positions[0]),
            "init": {"positions": [list(p) for p in positions]},
            "seed": seed,
        },
        "time": {"dt": dt, "steps": int(steps)},
    }
