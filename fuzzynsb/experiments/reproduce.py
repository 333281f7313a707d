r"""Re-run the paper's experiments: Table 1 and Figures 5–7 (no I/O here).

:func:`reproduce` runs everything and returns a :class:`ReproduceResult`;
:mod:`fuzzynsb.cli.reproduce` writes it to disk (``fuzzynsb reproduce``).

Table 1
-------
For :math:`N \in \{10, 20, 30\}` and :math:`\sigma_s^* \in \{10, 30\}` the bundled design
(:func:`paper_design`, the design of ``examples/paper.yaml``) is *scaled to the distance*
(:func:`scale_design`): with :math:`c = \sigma_s^*/10`, every input breakpoint **and** every
output centre is multiplied by :math:`c`, so the force law is
:math:`F_c(u) = c\,F(u/c)`. This is the geometrically similar design: the segment slopes, hence
:math:`\alpha = G_{a\min} = 0.02`, are those the paper prints for both distances, and a swarm of
the scaled design is exactly the original swarm magnified by :math:`c`.

The other choice, scaling only the breakpoints (keeping the output centres, ``scale_output=False``),
gives the vector field :math:`F(u/c) = F_c(u)/c`: the same field divided by the constant
:math:`c`. Its trajectories are the same curves traversed :math:`c` times more slowly, so the
final radii, the paper's :math:`\sigma` and the certified :math:`R^*` are all identical; only
:math:`\alpha = G_{a\min}/c` and :math:`\beta` as printed change (and the run takes :math:`c`
times more steps).

Each row reports, over a few seeds (robots uniform in a square of side
:math:`50\,\sigma_s^*`, the paper's :math:`[0, 500]^2` field at :math:`\sigma_s^* = 10`, run to
convergence), the median and range of

* ``R``: the paper's radius, the distance from the *nearest* robot to the centroid;
* the *farthest* robot's distance to the centroid, :math:`\max_i \lVert e_i \rVert`, which is
  what a radius bound must dominate;

next to the paper's :math:`\sigma = \sqrt{\beta\sigma_s^*/(2N\alpha)}` with
:math:`\beta = |A_{\min}|\sigma_s^*` (:mod:`fuzzynsb.theory.paper`), its verdict under each of the
three
readings (:math:`\sum_i\lVert e_i\rVert^2 \le \sigma^2`, :math:`\max_i\lVert e_i\rVert \le \sigma`,
:math:`\max_{i,j}\lVert p_i - p_j\rVert \le \sigma`), the certified radius :math:`R^*` of
:func:`fuzzynsb.bounds.farthest.certify_radius` (``"not proved"`` when it is not: never a measured
number in its place) and the values the paper prints (:data:`PAPER_TABLE1`).

Figures
-------
* Fig. 5: aggregation without obstacles (paths; radii against time with :math:`\sigma` and
  :math:`R^*`).
* Fig. 6: NSB multitasking, a swarm reaching a goal through the obstacle field of
  ``examples/obstacles.yaml``, for two swarm sizes.
* Fig. 7: the effect of :math:`k_{vo}` and :math:`k_{vg}`: centroid paths, the time until every
  robot is within the goal tolerance, and the smallest obstacle clearance of the run.

Examples
--------
>>> d30 = scale_design(paper_design(), 30)
>>> d30.distance, d30.peaks[-1], d30.centers[0]
(30.0, 150.0, -3.0)
>>> row = PAPER_TABLE1[4]
>>> (row.robots, row.distance, row.sigma, round(row.sigma_from_formula, 2))
(30, 10.0, 8.77, 8.28)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError, ScenarioError
from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import parse_rules, partition_spec
from fuzzynsb.fuzzy.spec import RuleSpec, Variable
from fuzzynsb.swarm.dynamics import swarm_shape
from fuzzynsb.swarm.scenario import Gains, Goal, Obstacle, Robots, Scenario, TimeGrid
from fuzzynsb.swarm.simulate import SimulationResult, obstacle_clearance, simulate
from fuzzynsb.theory.paper import diameter, paper_bound, reading_values

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "FIELD_GOAL",
    "FIELD_OBSTACLES",
    "FIELD_START_BOX",
    "PAPER_BREAKPOINTS",
    "PAPER_CENTERS",
    "PAPER_DISTANCE",
    "PAPER_TABLE1",
    "READING_NAMES",
    "TABLE1_COLUMNS",
    "TABLE1_DISTANCES",
    "TABLE1_ROBOTS",
    "Fig5Data",
    "Fig6Data",
    "Fig7Data",
    "GainRun",
    "PrintedRow",
    "ReproduceOptions",
    "ReproduceResult",
    "SeedRun",
    "Stat",
    "Table1",
    "Table1Row",
    "default_options",
    "display_table",
    "figure5",
    "figure6",
    "figure7",
    "figures_dict",
    "make_scenario",
    "markdown_table",
    "paper_design",
    "plan_size",
    "reproduce",
    "run_fig5",
    "run_fig6",
    "run_fig7",
    "run_table1",
    "scale_design",
    "table1_csv_rows",
    "time_to_goal",
]

# --------------------------------------------------------------------------- constants

#: Desired distance of the bundled design (``examples/paper.yaml``).
PAPER_DISTANCE = Fraction(10)
#: Input peaks :math:`u_k` of the bundled design (a partition of unity of triangles).
PAPER_BREAKPOINTS: tuple[Fraction, ...] = tuple(
    Fraction(x) for x in ("-10", "-6", "-3", "0", "10", "25", "50")
)
#: Output centres :math:`a_k` of the bundled design.
PAPER_CENTERS: tuple[Fraction, ...] = tuple(
    Fraction(x) for x in ("-1", "-0.6", "-0.3", "0", "0.2", "0.5", "1")
)
#: Swarm sizes of Table 1.
TABLE1_ROBOTS: tuple[int, ...] = (10, 20, 30)
#: Desired distances :math:`\sigma_s^*` of Table 1.
TABLE1_DISTANCES: tuple[int, ...] = (10, 30)
#: The three readings of the paper's "restricted area" (see :mod:`fuzzynsb.theory.paper`).
READING_NAMES: tuple[str, ...] = ("sum_sq", "max_radius", "diameter")

#: Obstacles of the Fig. 6/7 field, ``(centre, safe distance)``: those of
#: ``examples/obstacles.yaml``, on the paper's :math:`[0, 500]^2` field.
FIELD_OBSTACLES: tuple[tuple[tuple[float, float], float], ...] = (
    ((160.0, 190.0), 25.0),
    ((230.0, 140.0), 20.0),
    ((250.0, 260.0), 30.0),
    ((330.0, 310.0), 20.0),
    ((380.0, 420.0), 15.0),
    ((120.0, 320.0), 25.0),
)
#: Goal ``(point, tolerance)`` of the Fig. 6/7 field.
FIELD_GOAL: tuple[tuple[float, float], float] = ((450.0, 450.0), 25.0)
#: Initial box of the Fig. 6/7 swarm (lower-left corner of the field).
FIELD_START_BOX: tuple[tuple[float, float], tuple[float, float]] = ((0.0, 0.0), (100.0, 100.0))


@dataclass(frozen=True)
class PrintedRow:
    r"""One row of Table 1 as the paper prints it.

    Recovered from the extracted text (``N σs α β σ R`` run together, e.g.
    ``10100.029.7415.616.18``), two decimals per value.

    Attributes
    ----------
    robots, distance, alpha, beta, sigma, nearest_radius:
        :math:`N`, :math:`\sigma_s^*`, :math:`\alpha`, :math:`\beta`, :math:`\sigma` and the
        measured ``R`` (nearest robot to the centre), as printed.
    """

    robots: int
    distance: float
    alpha: float
    beta: float
    sigma: float
    nearest_radius: float

    @property
    def sigma_from_formula(self) -> float:
        r""":math:`\sqrt{\beta\sigma_s^*/(2N\alpha)}` from the printed :math:`\alpha, \beta`."""
        return math.sqrt(self.beta * self.distance / (2 * self.robots * self.alpha))


#: Table 1 of the paper, as printed. Four rows satisfy the printed formula to the printed
#: precision; the two ``N = 30`` rows do not (8.77 printed, 8.28 from the formula; 25.23 printed,
#: 25.12 from it).
PAPER_TABLE1: tuple[PrintedRow, ...] = (
    PrintedRow(10, 10.0, 0.02, 9.74, 15.61, 6.18),
    PrintedRow(10, 30.0, 0.02, 25.37, 43.62, 17.06),
    PrintedRow(20, 10.0, 0.02, 8.40, 10.25, 4.10),
    PrintedRow(20, 30.0, 0.02, 25.33, 30.82, 15.18),
    PrintedRow(30, 10.0, 0.02, 8.23, 8.77, 3.91),
    PrintedRow(30, 30.0, 0.02, 25.25, 25.23, 15.04),
)


def _printed(robots: int, distance: float) -> PrintedRow | None:
    for row in PAPER_TABLE1:
        if row.robots == robots and row.distance == distance:
            return row
    return None


# --------------------------------------------------------------------------- designs


def paper_design() -> Design:
    """The bundled design: ``examples/paper.yaml`` (notes §3), built in memory.

    Triangular input sets forming a partition of unity with peaks :data:`PAPER_BREAKPOINTS`,
    centre-average defuzzification, centres :data:`PAPER_CENTERS`, :math:`d = 10`. The force
    is the piecewise-linear interpolation through :math:`(u_k, a_k)`, the same function as the
    file's (the output sets' widths do not enter the centre-average formula).

    >>> float(paper_design().force(20.0))
    0.4
    """
    spec = partition_spec(PAPER_BREAKPOINTS, PAPER_CENTERS, distance=PAPER_DISTANCE)
    return build_design(spec)


def _fraction(x: float | int | Fraction | str) -> Fraction:
    if isinstance(x, Fraction):
        return x
    if isinstance(x, float):
        if not math.isfinite(x):
            raise InputError(f"distance must be finite, got {x!r}", key="distance")
        return Fraction(repr(x))
    return Fraction(x)


def _scaled_variable(var: Variable, c: Fraction) -> dict[str, Any]:
    return {
        "universe": [x * c for x in var.universe_exact],
        "points": var.points,
        "terms": {t.name: [t.shape, *(x * c for x in t.exact)] for t in var.terms},
    }


def _scaled_spec(spec: RuleSpec, c: Fraction, scale_output: bool) -> dict[str, Any]:
    oc = c if scale_output else Fraction(1)
    out: dict[str, Any] = {
        "distance": spec.distance_exact * c,
        "defuzzify": spec.defuzzify,
    }
    if spec.description is not None:
        out["description"] = spec.description
    if spec.form == "partition" and spec.partition is not None:
        u, a = spec.partition
        out["partition"] = {
            "u": [x * c for x in u],
            "a": [x * oc for x in a],
            "input_points": spec.input.points,
            "output_points": spec.output.points,
        }
    else:
        out["input"] = _scaled_variable(spec.input, c)
        out["output"] = _scaled_variable(spec.output, oc)
        out["rules"] = [list(r) for r in spec.rules]
    return out


def scale_design(
    design: Design, distance: float | int | Fraction | str, *, scale_output: bool = True
) -> Design:
    r"""The design scaled to the desired distance ``distance``.

    With :math:`c = \text{distance}/d`, every input number (universe, set parameters) is
    multiplied by :math:`c`; with ``scale_output`` (the default) every output number too, so
    :math:`F_c(u) = c\,F(u/c)` (the geometrically similar design, same slopes). With
    ``scale_output=False``, :math:`F_c(u) = F(u/c)` (same force range, slopes divided by
    :math:`c`). Both give the same trajectories up to a time scale (module docstring).

    Parameters
    ----------
    design:
        Any design (:func:`fuzzynsb.fuzzy.design.load_design`).
    distance:
        The new :math:`\sigma_s^* > 0`.
    scale_output:
        Scale the output sets as well.

    Returns
    -------
    Design

    Examples
    --------
    >>> d = scale_design(paper_design(), 30, scale_output=False)
    >>> float(d.force(60.0)), float(paper_design().force(20.0))
    (0.4, 0.4)
    """
    target = _fraction(distance)
    if target <= 0:
        raise InputError(f"distance must be positive, got {distance!r}", key="distance")
    c = target / design.spec.distance_exact
    if c == 1:
        return design
    return build_design(parse_rules(_scaled_spec(design.spec, c, scale_output)))


# --------------------------------------------------------------------------- options


@dataclass(frozen=True)
class ReproduceOptions:
    """Sizes of every experiment (:func:`default_options` gives the full and quick sets).

    Attributes
    ----------
    quick:
        Whether this is the reduced run.
    robots, distances:
        Table 1's :math:`N` and :math:`\\sigma_s^*` values.
    seeds:
        Seeds of the initial positions, per Table 1 row.
    box_factor:
        Table 1 robots start uniformly in :math:`[0, \\text{box\\_factor}\\cdot\\sigma_s^*]^2`.
    dt, tol:
        Euler step and convergence threshold (largest speed below ``tol * d``).
    table_steps:
        Step cap of the Table 1 runs.
    fig5_robots, fig5_steps:
        Fig. 5 swarm size and step cap (same field as Table 1 at :math:`\\sigma_s^* = 10`).
    fig6_robots, fig6_steps:
        The two swarm sizes of Fig. 6 and the step count.
    fig7_robots, fig7_steps, k_vo, k_vg:
        Fig. 7 swarm size, step count and the gain grid.
    save_every:
        Frame interval of the NSB runs (time resolution of the time to goal).
    """

    quick: bool
    robots: tuple[int, ...] = TABLE1_ROBOTS
    distances: tuple[int, ...] = TABLE1_DISTANCES
    seeds: tuple[int, ...] = (1, 2, 3, 4, 5)
    box_factor: float = 50.0
    dt: float = 0.05
    tol: float = 1e-4
    table_steps: int = 30000
    fig5_robots: int = 20
    fig5_steps: int = 30000
    fig6_robots: tuple[int, ...] = (10, 40)
    fig6_steps: int = 6000
    fig7_robots: int = 20
    fig7_steps: int = 9000
    k_vo: tuple[float, ...] = (-0.5, -1.0, -2.0)
    k_vg: tuple[float, ...] = (0.01, 0.02, 0.05)
    save_every: int = 5

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready copy."""
        return {
            "quick": self.quick,
            "robots": list(self.robots),
            "distances": list(self.distances),
            "seeds": list(self.seeds),
            "box_factor": self.box_factor,
            "dt": self.dt,
            "tol": self.tol,
            "table_steps": self.table_steps,
            "fig5_robots": self.fig5_robots,
            "fig5_steps": self.fig5_steps,
            "fig6_robots": list(self.fig6_robots),
            "fig6_steps": self.fig6_steps,
            "fig7_robots": self.fig7_robots,
            "fig7_steps": self.fig7_steps,
            "k_vo": list(self.k_vo),
            "k_vg": list(self.k_vg),
            "save_every": self.save_every,
        }


def default_options(*, quick: bool = False) -> ReproduceOptions:
    """The full run (5 seeds, runs to convergence) or the quick one (``--quick``).

    The quick run uses two seeds, a smaller initial field (side :math:`10\\,\\sigma_s^*`, so
    the swarms still converge in few steps), smaller swarms and a 2 x 2 gain grid.

    >>> default_options(quick=True).seeds
    (1, 2)
    """
    if not quick:
        return ReproduceOptions(quick=False)
    return ReproduceOptions(
        quick=True,
        seeds=(1, 2),
        box_factor=10.0,
        table_steps=10000,
        fig5_robots=10,
        fig5_steps=4000,
        fig6_robots=(5, 10),
        fig6_steps=1500,
        fig7_robots=8,
        fig7_steps=1500,
        k_vo=(-0.5, -2.0),
        k_vg=(0.05, 0.1),
        save_every=5,
    )


def plan_size(options: ReproduceOptions) -> int:
    """Number of simulations :func:`reproduce` runs (units of its ``progress`` callback)."""
    table = len(options.robots) * len(options.distances) * len(options.seeds)
    return table + 1 + len(options.fig6_robots) + len(options.k_vo) * len(options.k_vg)


# --------------------------------------------------------------------------- scenarios


def make_scenario(
    design: Design,
    *,
    robots: int,
    seed: int,
    box: tuple[Sequence[float], Sequence[float]],
    dt: float,
    steps: int,
    tol: float = 0.0,
    save_every: int | None = None,
    obstacles: Sequence[tuple[Sequence[float], float]] = (),
    goal: tuple[Sequence[float], float] | None = None,
    k_vo: float = -1.0,
    k_vg: float = 0.02,
) -> Scenario:
    """Build a 2-D (or n-D) :class:`~fuzzynsb.swarm.scenario.Scenario` in memory.

    The same checks as a ``scenario.yaml`` that matter here are applied: at least one robot,
    ``dt > 0``, ``k_vo < 0 <= k_vg`` and both gains stable for ``dt``, and no robot starting
    inside an obstacle's safe distance.

    Raises
    ------
    ScenarioError
        On any of the problems above.

    Examples
    --------
    >>> sc = make_scenario(paper_design(), robots=3, seed=1, box=([0, 0], [50, 50]),
    ...                    dt=0.05, steps=10)
    >>> sc.initial_positions().shape
    (3, 2)
    """
    lo = tuple(float(x) for x in box[0])
    hi = tuple(float(x) for x in box[1])
    dim = len(lo)
    if robots < 1:
        raise ScenarioError(f"got {robots} robots", key="robots.count", expected="at least 1")
    if not (dt > 0 and math.isfinite(dt)):
        raise ScenarioError(f"got dt = {dt!r}", key="time.dt", expected="a number > 0")
    if not (k_vo < 0 and k_vo * dt > -2):
        raise ScenarioError(
            f"got k_vo = {k_vo!r}", key="gains.k_vo", expected="k_vo < 0 with k_vo * dt > -2"
        )
    if not (k_vg >= 0 and k_vg * dt < 2):
        raise ScenarioError(
            f"got k_vg = {k_vg!r}", key="gains.k_vg", expected="k_vg >= 0 with k_vg * dt < 2"
        )
    obs = tuple(
        Obstacle(at=tuple(float(x) for x in c), safe_distance=float(r)) for c, r in obstacles
    )
    gl = (
        None
        if goal is None
        else Goal(at=tuple(float(x) for x in goal[0]), tolerance=float(goal[1]))
    )
    every = max(1, steps // 200) if save_every is None else save_every
    grid = TimeGrid(dt=dt, steps=steps, save_every=every, tol=tol, max_travel=design.distance)
    rob = Robots(count=robots, dim=dim, seed=seed, box=(lo, hi))
    data: dict[str, Any] = {
        "rules": "<in-memory design>",
        "robots": {"count": robots, "dim": dim, "seed": seed, "init": {"box": [lo, hi]}},
        "obstacles": [{"at": list(o.at), "safe_distance": o.safe_distance} for o in obs],
        "goal": None if gl is None else {"at": list(gl.at), "tolerance": gl.tolerance},
        "gains": {"k_vo": k_vo, "k_vg": k_vg},
        "time": {"dt": dt, "steps": steps, "save_every": every, "tol": tol},
    }
    sc = Scenario(
        path=None,
        rules=design.spec.source or Path("<in-memory design>"),
        design=design,
        robots=rob,
        obstacles=obs,
        goal=gl,
        gains=Gains(k_vo=k_vo, k_vg=k_vg),
        time=grid,
        data=data,
    )
    if (
        obs
        and obstacle_clearance(sc.initial_positions(), sc.obstacle_centers, sc.safe_distances) < 0
    ):
        raise ScenarioError(
            "a robot starts inside an obstacle's safe distance",
            key="robots.init.box",
            expected="every robot outside every obstacle's safe distance at the start",
        )
    return sc


# --------------------------------------------------------------------------- Table 1


@dataclass(frozen=True)
class Stat:
    """Median and range of one quantity over the seeds of a row."""

    median: float
    low: float
    high: float

    @classmethod
    def of(cls, values: Sequence[float]) -> Stat:
        """Median, minimum and maximum of ``values`` (non-empty)."""
        arr = np.asarray(values, dtype=np.float64)
        return cls(float(np.median(arr)), float(arr.min()), float(arr.max()))

    def to_dict(self) -> dict[str, float]:
        """``{"median", "min", "max"}``."""
        return {"median": self.median, "min": self.low, "max": self.high}


@dataclass(frozen=True)
class SeedRun:
    """One converged (or capped) aggregation run of a Table 1 row.

    Attributes
    ----------
    seed, steps, converged:
        Initial-position seed, Euler steps taken, whether the speed fell below the threshold.
    nearest_radius:
        The paper's ``R``: :math:`\\min_i \\lVert e_i \\rVert` at the end.
    max_radius:
        :math:`\\max_i \\lVert e_i \\rVert` at the end (farthest robot).
    sum_sq, diameter:
        :math:`\\sum_i \\lVert e_i\\rVert^2` and
        :math:`\\max_{i,j}\\lVert p_i - p_j\\rVert` at the end.
    holds:
        The paper's verdict per reading for this run (``True``: within :math:`\\sigma`).
    """

    seed: int
    steps: int
    converged: bool
    nearest_radius: float
    max_radius: float
    sum_sq: float
    diameter: float
    holds: Mapping[str, bool]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready copy."""
        return {
            "seed": self.seed,
            "steps": self.steps,
            "converged": self.converged,
            "nearest_radius": self.nearest_radius,
            "max_radius": self.max_radius,
            "sum_sq": self.sum_sq,
            "diameter": self.diameter,
            "holds": dict(self.holds),
        }


@dataclass(frozen=True)
class Table1Row:
    """One ``(N, σ_s*)`` row of the reproduced Table 1.

    Attributes
    ----------
    robots, distance:
        :math:`N` and :math:`\\sigma_s^*`.
    alpha, beta, sigma:
        The paper's constants and radius for the scaled design (floats).
    alpha_exact, beta_exact, sigma_sq_exact:
        The same, exact (``None`` when the design has no exact constants).
    runs:
        One :class:`SeedRun` per seed.
    certified:
        The certified :math:`R^*` (rounded up), ``None`` unless proved.
    certified_exact:
        :math:`R^*` as a rational, ``None`` unless proved.
    certificate_status, certificate_theorem, certificate_reason:
        From :class:`fuzzynsb.bounds.farthest.RadiusCertificate`.
    printed:
        The paper's own row, or ``None``.
    """

    robots: int
    distance: float
    alpha: float
    beta: float
    sigma: float
    alpha_exact: Fraction | None
    beta_exact: Fraction | None
    sigma_sq_exact: Fraction | None
    runs: tuple[SeedRun, ...]
    certified: float | None
    certified_exact: Fraction | None
    certificate_status: str
    certificate_theorem: str
    certificate_reason: str
    printed: PrintedRow | None

    @property
    def nearest(self) -> Stat:
        """The paper's ``R`` over the seeds."""
        return Stat.of([r.nearest_radius for r in self.runs])

    @property
    def farthest(self) -> Stat:
        """The farthest robot's radius over the seeds."""
        return Stat.of([r.max_radius for r in self.runs])

    @property
    def sum_sq(self) -> Stat:
        """:math:`\\sum_i\\lVert e_i\\rVert^2` over the seeds."""
        return Stat.of([r.sum_sq for r in self.runs])

    @property
    def diameter(self) -> Stat:
        """The diameter over the seeds."""
        return Stat.of([r.diameter for r in self.runs])

    def holds(self, reading: str) -> int:
        """How many seeds satisfy the paper's bound under ``reading``."""
        return sum(bool(r.holds[reading]) for r in self.runs)

    def verdict(self, reading: str) -> str:
        """``"holds"`` (every seed), ``"fails"`` (every seed) or ``"mixed"``."""
        k = self.holds(reading)
        if k == len(self.runs):
            return "holds"
        return "fails" if k == 0 else "mixed"

    @property
    def dominated(self) -> bool | None:
        """Whether the certified :math:`R^*` is at least every observed farthest radius
        (``None`` when :math:`R^*` is not proved)."""
        if self.certified is None:
            return None
        return all(r.max_radius <= self.certified for r in self.runs)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready copy (exact values as strings such as ``"1/50"``)."""

        def q(x: Fraction | None) -> str | None:
            return None if x is None else str(x)

        printed = None
        if self.printed is not None:
            p = self.printed
            printed = {
                "alpha": p.alpha,
                "beta": p.beta,
                "sigma": p.sigma,
                "R": p.nearest_radius,
                "sigma_from_formula": p.sigma_from_formula,
            }
        return {
            "N": self.robots,
            "sigma_s": self.distance,
            "alpha": self.alpha,
            "alpha_exact": q(self.alpha_exact),
            "beta": self.beta,
            "beta_exact": q(self.beta_exact),
            "sigma": self.sigma,
            "sigma_sq_exact": q(self.sigma_sq_exact),
            "R_nearest": self.nearest.to_dict(),
            "max_radius": self.farthest.to_dict(),
            "sum_sq": self.sum_sq.to_dict(),
            "diameter": self.diameter.to_dict(),
            "R_star": self.certified,
            "R_star_exact": q(self.certified_exact),
            "R_star_status": self.certificate_status,
            "R_star_theorem": self.certificate_theorem,
            "R_star_reason": self.certificate_reason,
            "R_star_dominates": self.dominated,
            "verdicts": {
                name: {"verdict": self.verdict(name), "holds": self.holds(name)}
                for name in READING_NAMES
            },
            "seeds": len(self.runs),
            "converged": sum(r.converged for r in self.runs),
            "runs": [r.to_dict() for r in self.runs],
            "paper": printed,
        }


@dataclass(frozen=True)
class Table1:
    """The reproduced Table 1.

    Attributes
    ----------
    rows:
        One :class:`Table1Row` per ``(N, σ_s*)``, ``N`` outer.
    scale_output:
        Whether the output centres were scaled with the distance (:func:`scale_design`).
    design:
        Description of the base design.
    status:
        ``"ok"``: every :math:`R^*` proved and at least every observed farthest radius;
        ``"not-proved"``: some :math:`R^*` not proved; ``"violated"``: an observed farthest
        radius exceeds a proved :math:`R^*` (a bug, or a run that had not converged).
    """

    rows: tuple[Table1Row, ...]
    scale_output: bool
    design: str
    status: Literal["ok", "not-proved", "violated"]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready copy (``table1.json``)."""
        return {
            "status": self.status,
            "design": self.design,
            "scaling": (
                "input breakpoints and output centres scaled by sigma_s*/d"
                if self.scale_output
                else "input breakpoints scaled by sigma_s*/d, output centres kept"
            ),
            "columns": list(TABLE1_COLUMNS),
            "rows": [r.to_dict() for r in self.rows],
        }


def _certify(design: Design, robots: int) -> tuple[float | None, Fraction | None, str, str, str]:
    try:
        from fuzzynsb.bounds.farthest import certify_radius
    except ImportError as exc:  # pragma: no cover - the module exists in this tree
        return None, None, "not-proved", "", f"fuzzynsb.bounds.farthest unavailable: {exc}"
    cert = certify_radius(design, robots=robots, dim=2)
    if cert.status != "proved" or cert.bound is None:
        return None, None, "not-proved", cert.theorem, cert.reason
    return float(cert.bound), cert.bound_exact, cert.status, cert.theorem, cert.reason


def _seed_run(result: SimulationResult, seed: int, sigma: float) -> SeedRun:
    p = result.final_positions
    shape = swarm_shape(p)
    diam = diameter(p)
    holds = {name: ok for name, (_, _, ok) in reading_values(p, sigma).items()}
    return SeedRun(
        seed=seed,
        steps=result.steps,
        converged=result.converged,
        nearest_radius=shape.nearest_radius,
        max_radius=shape.max_radius,
        sum_sq=shape.sum_sq,
        diameter=diam,
        holds=holds,
    )


def run_table1(
    design: Design,
    options: ReproduceOptions,
    *,
    scale_output: bool = True,
    progress: Callable[[int], None] | None = None,
) -> Table1:
    """Run every Table 1 row (see the module docstring) and certify its :math:`R^*`.

    Parameters
    ----------
    design:
        The base design, scaled to each distance with :func:`scale_design`.
    options:
        Sizes (:func:`default_options`).
    scale_output:
        Passed to :func:`scale_design`.
    progress:
        Called with ``1`` after each simulation.
    """
    rows: list[Table1Row] = []
    for n in options.robots:
        for dist in options.distances:
            des = scale_design(design, dist, scale_output=scale_output)
            bound = paper_bound(des, n)
            c = bound.constants
            ex = c.exact
            sigma = bound.sigma
            side = options.box_factor * des.distance
            runs = []
            for seed in options.seeds:
                sc = make_scenario(
                    des,
                    robots=n,
                    seed=seed,
                    box=((0.0, 0.0), (side, side)),
                    dt=options.dt,
                    steps=options.table_steps,
                    tol=options.tol,
                    save_every=max(options.table_steps, 1),
                )
                runs.append(_seed_run(simulate(sc), seed, sigma))
                if progress is not None:
                    progress(1)
            cert_bound, cert_exact, status, theorem, reason = _certify(des, n)
            rows.append(
                Table1Row(
                    robots=n,
                    distance=des.distance,
                    alpha=float(ex["alpha"]) if ex else c.alpha,
                    beta=float(ex["beta"]) if ex else c.beta,
                    sigma=sigma,
                    alpha_exact=ex["alpha"] if ex else None,
                    beta_exact=ex["beta"] if ex else None,
                    sigma_sq_exact=bound.sigma_sq_exact,
                    runs=tuple(runs),
                    certified=cert_bound,
                    certified_exact=cert_exact,
                    certificate_status=status,
                    certificate_theorem=theorem,
                    certificate_reason=reason,
                    printed=_printed(n, des.distance),
                )
            )
    table_status: Literal["ok", "not-proved", "violated"] = "ok"
    if any(r.dominated is False for r in rows):
        table_status = "violated"
    elif any(r.certified is None for r in rows):
        table_status = "not-proved"
    return Table1(
        rows=tuple(rows),
        scale_output=scale_output,
        design=design.spec.description or "bundled paper design",
        status=table_status,
    )


#: Columns of ``table1.csv``, in order.
TABLE1_COLUMNS: tuple[str, ...] = (
    "N",
    "sigma_s",
    "alpha",
    "beta",
    "sigma_paper",
    "R_nearest_median",
    "R_nearest_min",
    "R_nearest_max",
    "max_radius_median",
    "max_radius_min",
    "max_radius_max",
    "R_star",
    "R_star_status",
    "sum_sq_median",
    "diameter_median",
    "verdict_sum_sq",
    "holds_sum_sq",
    "verdict_max_radius",
    "holds_max_radius",
    "verdict_diameter",
    "holds_diameter",
    "seeds",
    "converged",
    "paper_alpha",
    "paper_beta",
    "paper_sigma",
    "paper_sigma_from_formula",
    "paper_R",
)


def _g(x: float | None, digits: int = 10) -> str:
    return "" if x is None else f"{x:.{digits}g}"


def table1_csv_rows(table: Table1) -> list[list[str]]:
    """``table1.csv`` as rows of strings, the header first (:data:`TABLE1_COLUMNS`).

    ``R_star`` is the text ``not proved`` when the certificate is not proved.
    """
    out: list[list[str]] = [list(TABLE1_COLUMNS)]
    for r in table.rows:
        p = r.printed
        cells = {
            "N": str(r.robots),
            "sigma_s": _g(r.distance),
            "alpha": _g(r.alpha),
            "beta": _g(r.beta),
            "sigma_paper": _g(r.sigma),
            "R_nearest_median": _g(r.nearest.median),
            "R_nearest_min": _g(r.nearest.low),
            "R_nearest_max": _g(r.nearest.high),
            "max_radius_median": _g(r.farthest.median),
            "max_radius_min": _g(r.farthest.low),
            "max_radius_max": _g(r.farthest.high),
            "R_star": "not proved" if r.certified is None else _g(r.certified),
            "R_star_status": r.certificate_status,
            "sum_sq_median": _g(r.sum_sq.median),
            "diameter_median": _g(r.diameter.median),
            "seeds": str(len(r.runs)),
            "converged": str(sum(x.converged for x in r.runs)),
            "paper_alpha": "" if p is None else _g(p.alpha),
            "paper_beta": "" if p is None else _g(p.beta),
            "paper_sigma": "" if p is None else _g(p.sigma),
            "paper_sigma_from_formula": "" if p is None else f"{p.sigma_from_formula:.4f}",
            "paper_R": "" if p is None else _g(p.nearest_radius),
        }
        for name in READING_NAMES:
            cells[f"verdict_{name}"] = r.verdict(name)
            cells[f"holds_{name}"] = str(r.holds(name))
        out.append([cells[c] for c in TABLE1_COLUMNS])
    return out


def _rng(stat: Mapping[str, float]) -> str:
    return f"{stat['median']:.2f} [{stat['min']:.2f}, {stat['max']:.2f}]"


def display_table(table: Mapping[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Compact header and cells of Table 1 from its JSON form (``table1.json``).

    Used for ``table1.md`` and by the docs (the ``reproduce-table`` directive), so both show
    the same numbers. Radii are ``median [min, max]`` over the seeds; a verdict cell reads
    ``fails 0/5`` (seeds within the bound / seeds).

    >>> head, _ = display_table({"rows": []})
    >>> head[:3]
    ['N', 'σ_s*', 'α']
    """
    head = [
        "N",
        "σ_s*",
        "α",
        "β",
        "σ (paper's formula)",
        "R nearest (paper's R)",
        "farthest radius",
        "certified R*",
        "Σ‖e‖² ≤ σ²",
        "max radius ≤ σ",
        "diameter ≤ σ",
        "paper: α, β, σ, R (printed)",
        "paper: σ from its α, β",
    ]
    rows: list[list[str]] = []
    for r in table["rows"]:
        seeds = r["seeds"]
        verdicts = [
            f"{r['verdicts'][n]['verdict']} {r['verdicts'][n]['holds']}/{seeds}"
            for n in READING_NAMES
        ]
        rstar = "not proved" if r["R_star"] is None else f"{r['R_star']:.2f}"
        p = r.get("paper")
        printed = (
            "—" if p is None else f"{p['alpha']:g}, {p['beta']:.2f}, {p['sigma']:.2f}, {p['R']:.2f}"
        )
        formula = "—" if p is None else f"{p['sigma_from_formula']:.2f}"
        rows.append(
            [
                str(r["N"]),
                f"{r['sigma_s']:g}",
                f"{r['alpha']:.4g}",
                f"{r['beta']:.4g}",
                f"{r['sigma']:.2f}",
                _rng(r["R_nearest"]),
                _rng(r["max_radius"]),
                rstar,
                *verdicts,
                printed,
                formula,
            ]
        )
    return head, rows


def markdown_table(table: Mapping[str, Any]) -> str:
    """``table1.md``: :func:`display_table` as a GitHub-flavoured Markdown table."""

    def esc(s: str) -> str:
        return s.replace("|", "\\|")

    head, rows = display_table(table)
    lines = ["| " + " | ".join(esc(h) for h in head) + " |"]
    lines.append("|" + "|".join(" --- " for _ in head) + "|")
    lines.extend("| " + " | ".join(esc(c) for c in row) + " |" for row in rows)
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- figures 5-7


@dataclass(frozen=True)
class Fig5Data:
    """Fig. 5: one aggregation run and the two radii to compare it with."""

    result: SimulationResult = field(repr=False)
    sigma: float
    certified: float | None


@dataclass(frozen=True)
class Fig6Data:
    """Fig. 6: one NSB run per swarm size."""

    results: tuple[SimulationResult, ...] = field(repr=False)


@dataclass(frozen=True)
class GainRun:
    """One Fig. 7 run.

    Attributes
    ----------
    k_vo, k_vg:
        The gains.
    result:
        The simulation.
    time_to_goal:
        First saved time at which every robot is within the goal tolerance (``None``: never
        within the run).
    min_clearance:
        Smallest obstacle clearance over the run (negative: some robot inside a safe circle).
    reached:
        Fraction of robots within the goal tolerance at the end.
    """

    k_vo: float
    k_vg: float
    result: SimulationResult = field(repr=False)
    time_to_goal: float | None
    min_clearance: float
    reached: float


@dataclass(frozen=True)
class Fig7Data:
    """Fig. 7: the gain grid, ``k_vo`` outer."""

    runs: tuple[GainRun, ...]
    k_vo: tuple[float, ...]
    k_vg: tuple[float, ...]

    def run(self, k_vo: float, k_vg: float) -> GainRun:
        """The run with these gains."""
        for r in self.runs:
            if r.k_vo == k_vo and r.k_vg == k_vg:
                return r
        raise KeyError((k_vo, k_vg))


def time_to_goal(result: SimulationResult) -> float | None:
    """First saved time at which every robot is within the goal tolerance (``None``: never).

    >>> sc = make_scenario(paper_design(), robots=2, seed=1, box=([0, 0], [5, 5]), dt=0.05,
    ...                    steps=10, goal=([1.0, 1.0], 100.0))
    >>> time_to_goal(simulate(sc))
    0.0
    """
    goal = result.scenario.goal
    if goal is None:
        return None
    dist = np.linalg.norm(result.frames - np.asarray(goal.at, dtype=np.float64), axis=2)
    inside = np.flatnonzero(np.all(dist <= goal.tolerance, axis=1))
    return float(result.frame_times[inside[0]]) if inside.size else None


def run_fig5(
    design: Design, options: ReproduceOptions, *, progress: Callable[[int], None] | None = None
) -> Fig5Data:
    """Aggregation without obstacles (Fig. 5), on Table 1's field at the design's distance."""
    side = options.box_factor * design.distance
    sc = make_scenario(
        design,
        robots=options.fig5_robots,
        seed=1,
        box=((0.0, 0.0), (side, side)),
        dt=options.dt,
        steps=options.fig5_steps,
        tol=options.tol,
    )
    result = simulate(sc)
    if progress is not None:
        progress(1)
    cert = _certify(design, options.fig5_robots)[0]
    return Fig5Data(
        result=result, sigma=paper_bound(design, options.fig5_robots).sigma, certified=cert
    )


def _field_scenario(
    design: Design, *, robots: int, steps: int, options: ReproduceOptions, k_vo: float, k_vg: float
) -> Scenario:
    return make_scenario(
        design,
        robots=robots,
        seed=1,
        box=FIELD_START_BOX,
        dt=options.dt,
        steps=steps,
        tol=0.0,
        save_every=options.save_every,
        obstacles=FIELD_OBSTACLES,
        goal=FIELD_GOAL,
        k_vo=k_vo,
        k_vg=k_vg,
    )


def run_fig6(
    design: Design, options: ReproduceOptions, *, progress: Callable[[int], None] | None = None
) -> Fig6Data:
    """NSB runs to the goal through the obstacle field, one per swarm size (Fig. 6)."""
    results = []
    for n in options.fig6_robots:
        sc = _field_scenario(
            design, robots=n, steps=options.fig6_steps, options=options, k_vo=-1.0, k_vg=0.02
        )
        results.append(simulate(sc))
        if progress is not None:
            progress(1)
    return Fig6Data(results=tuple(results))


def run_fig7(
    design: Design, options: ReproduceOptions, *, progress: Callable[[int], None] | None = None
) -> Fig7Data:
    """NSB runs over the ``k_vo`` x ``k_vg`` grid (Fig. 7)."""
    runs = []
    for k_vo in options.k_vo:
        for k_vg in options.k_vg:
            sc = _field_scenario(
                design,
                robots=options.fig7_robots,
                steps=options.fig7_steps,
                options=options,
                k_vo=k_vo,
                k_vg=k_vg,
            )
            res = simulate(sc)
            final = res.final_positions
            goal = np.asarray(FIELD_GOAL[0])
            reached = float(np.mean(np.linalg.norm(final - goal, axis=1) <= FIELD_GOAL[1]))
            runs.append(
                GainRun(
                    k_vo=k_vo,
                    k_vg=k_vg,
                    result=res,
                    time_to_goal=time_to_goal(res),
                    min_clearance=float(res.min_clearance.min()),
                    reached=reached,
                )
            )
            if progress is not None:
                progress(1)
    return Fig7Data(runs=tuple(runs), k_vo=tuple(options.k_vo), k_vg=tuple(options.k_vg))


def _draw_field(ax: Any) -> None:
    from matplotlib.patches import Circle

    for (x, y), r in FIELD_OBSTACLES:
        ax.add_patch(Circle((x, y), r, fill=False, ls="--", color="tab:red"))
        ax.plot(x, y, "x", color="tab:red", ms=6)
    (gx, gy), tol = FIELD_GOAL
    ax.add_patch(Circle((gx, gy), tol, fill=False, color="tab:green"))
    ax.plot(gx, gy, "*", color="tab:green", ms=12, label="goal")
    ax.set_xlim(-10, 510)
    ax.set_ylim(-10, 510)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def _paths(ax: Any, frames: NDArray[np.float64]) -> None:
    for i in range(frames.shape[1]):
        ax.plot(frames[:, i, 0], frames[:, i, 1], lw=0.6, alpha=0.7)
    ax.scatter(
        frames[0, :, 0], frames[0, :, 1], facecolors="none", edgecolors="k", s=12, label="start"
    )
    ax.scatter(frames[-1, :, 0], frames[-1, :, 1], color="tab:blue", s=8, label="end", zorder=3)


def figure5(data: Fig5Data) -> Figure:
    """Fig. 5: paths of the aggregating swarm, and its radii against time."""
    from matplotlib.figure import Figure

    res = data.result
    fig = Figure(figsize=(11.0, 4.8))
    ax1, ax2 = fig.subplots(1, 2, width_ratios=[1.0, 1.25])
    _paths(ax1, res.frames)
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_xlabel("x")
    ax1.set_ylabel("y")
    ax1.set_title(f"aggregation, N = {res.scenario.robots.count}, no obstacles")
    ax1.legend(loc="best", fontsize="small")
    t = res.times
    ax2.plot(t, res.max_radius, label="farthest robot to centroid")
    ax2.plot(t, res.rms_radius, label="RMS radius")
    nearest = np.array([swarm_shape(f).nearest_radius for f in res.frames])
    ax2.plot(res.frame_times, nearest, ".", ms=3, label="nearest robot (paper's R)")
    ax2.axhline(data.sigma, color="tab:red", ls="--", label=f"paper's σ = {data.sigma:.2f}")
    if data.certified is not None:
        ax2.axhline(
            data.certified, color="tab:green", ls="-.", label=f"certified R* = {data.certified:.2f}"
        )
    ax2.set_yscale("log")
    ax2.set_xlabel("time")
    ax2.set_ylabel("distance to centroid")
    ax2.set_title(f"{res.steps} steps ({res.status})")
    ax2.legend(loc="best", fontsize="small")
    fig.tight_layout()
    return fig


def figure6(data: Fig6Data) -> Figure:
    """Fig. 6: the swarm reaches the goal through the obstacles, one panel per swarm size."""
    from matplotlib.figure import Figure

    k = len(data.results)
    fig = Figure(figsize=(5.2 * k, 5.2))
    axes = np.atleast_1d(fig.subplots(1, k))
    for ax, res in zip(axes, data.results, strict=True):
        _draw_field(ax)
        _paths(ax, res.frames)
        m = res.metrics()
        ax.set_title(
            f"N = {res.scenario.robots.count}: {m['reached_goal']:.0%} at goal, "
            f"min clearance {m['min_obstacle_clearance']:.2f}",
            fontsize="medium",
        )
        ax.legend(loc="lower right", fontsize="small")
    fig.tight_layout()
    return fig


def figure7(data: Fig7Data) -> Figure:
    """Fig. 7: centroid paths for varying ``k_vg`` and ``k_vo``, time to goal, clearance."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11.0, 10.0))
    (a, b), (c, d) = fig.subplots(2, 2)
    ref_vo = data.k_vo[len(data.k_vo) // 2]
    ref_vg = data.k_vg[len(data.k_vg) // 2]
    for ax, fixed, label in ((a, "k_vo", ref_vo), (b, "k_vg", ref_vg)):
        _draw_field(ax)
        for r in data.runs:
            if (fixed == "k_vo" and r.k_vo != label) or (fixed == "k_vg" and r.k_vg != label):
                continue
            cen = r.result.frames.mean(axis=1)
            tag = f"k_vg = {r.k_vg:g}" if fixed == "k_vo" else f"k_vo = {r.k_vo:g}"
            (line,) = ax.plot(cen[:, 0], cen[:, 1], lw=1.5, label=tag)
            fin = r.result.final_positions
            ax.scatter(fin[:, 0], fin[:, 1], s=5, color=line.get_color())
        ax.set_title(f"centroid paths, {fixed} = {label:g}", fontsize="medium")
        ax.legend(loc="lower right", fontsize="small")
    for k_vo in data.k_vo:
        xs = list(data.k_vg)
        tg = [data.run(k_vo, k).time_to_goal for k in xs]
        c.plot(xs, [np.nan if v is None else v for v in tg], "o-", label=f"k_vo = {k_vo:g}")
        d.plot(xs, [data.run(k_vo, k).min_clearance for k in xs], "o-", label=f"k_vo = {k_vo:g}")
    horizon = data.runs[0].result.scenario.time.steps * data.runs[0].result.scenario.time.dt
    c.set_xscale("log")
    c.set_xlabel("k_vg")
    c.set_ylabel("time until every robot is within the goal tolerance")
    c.set_title(f"time to goal (missing point: not within t = {horizon:g})", fontsize="medium")
    c.legend(loc="best", fontsize="small")
    d.axhline(0.0, color="k", lw=0.8)
    d.set_xscale("log")
    d.set_xlabel("k_vg")
    d.set_ylabel("smallest obstacle clearance over the run")
    d.set_title("clearance (< 0: inside a safe circle)", fontsize="medium")
    d.legend(loc="best", fontsize="small")
    fig.tight_layout()
    return fig


def _fin(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def figures_dict(fig5: Fig5Data, fig6: Fig6Data, fig7: Fig7Data) -> dict[str, Any]:
    """The numbers behind Figs. 5–7 (``figures.json``)."""
    return {
        "fig5": {
            **{k: v for k, v in fig5.result.metrics().items() if k != "final_centroid"},
            "sigma_paper": fig5.sigma,
            "R_star": fig5.certified,
        },
        "fig6": [
            {k: v for k, v in r.metrics().items() if k != "final_centroid"} for r in fig6.results
        ],
        "fig7": [
            {
                "k_vo": r.k_vo,
                "k_vg": r.k_vg,
                "time_to_goal": r.time_to_goal,
                "min_clearance": _fin(r.min_clearance),
                "reached_goal": r.reached,
                "steps": r.result.steps,
                "obstacle_switches": r.result.obstacle_switches,
            }
            for r in fig7.runs
        ],
    }


# --------------------------------------------------------------------------- everything


@dataclass(frozen=True)
class ReproduceResult:
    """Everything :func:`reproduce` computed.

    Attributes
    ----------
    options:
        The sizes used.
    table:
        Table 1.
    fig5, fig6, fig7:
        The data behind the figures (draw with :func:`figure5`, :func:`figure6`,
        :func:`figure7`).
    status:
        :attr:`Table1.status`.
    """

    options: ReproduceOptions
    table: Table1
    fig5: Fig5Data
    fig6: Fig6Data
    fig7: Fig7Data
    status: str


def reproduce(
    *,
    quick: bool = False,
    design: Design | None = None,
    options: ReproduceOptions | None = None,
    scale_output: bool = True,
    progress: Callable[[int], None] | None = None,
) -> ReproduceResult:
    """Run Table 1 and the simulations of Figs. 5–7.

    Parameters
    ----------
    quick:
        Use :func:`default_options` ``(quick=True)`` (ignored when ``options`` is given).
    design:
        Base design (default :func:`paper_design`); Table 1 scales it to each distance, the
        figures use it as it is.
    options:
        Explicit sizes.
    scale_output:
        Passed to :func:`scale_design`.
    progress:
        Called with ``1`` after each of the :func:`plan_size` simulations.

    Returns
    -------
    ReproduceResult
    """
    opts = options if options is not None else default_options(quick=quick)
    des = design if design is not None else paper_design()
    table = run_table1(des, opts, scale_output=scale_output, progress=progress)
    f5 = run_fig5(des, opts, progress=progress)
    f6 = run_fig6(des, opts, progress=progress)
    f7 = run_fig7(des, opts, progress=progress)
    return ReproduceResult(
        options=opts, table=table, fig5=f5, fig6=f6, fig7=f7, status=table.status
    )
