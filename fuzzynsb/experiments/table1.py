r"""Table 1 re-run: rows over seeds, the paper's verdicts, the certified radius, renderings.

For :math:`N \in \{10, 20, 30\}` and :math:`\sigma_s^* \in \{10, 30\}` the base design is
*scaled to the distance* (:func:`fuzzynsb.fuzzy.transforms.scale_design`, see
``docs/reproduce.rst``). Each row reports, over a few seeds (robots uniform in a square of
side ``box_factor`` :math:`\cdot\,\sigma_s^*`, run to convergence), the median and range of

* ``R``: the paper's radius, the distance from the *nearest* robot to the centroid;
* the *farthest* robot's distance to the centroid, :math:`\max_i \lVert e_i \rVert`, which is
  what a radius bound must dominate;

next to the paper's :math:`\sigma = \sqrt{\beta\sigma_s^*/(2N\alpha)}` with
:math:`\beta = |A_{\min}|\sigma_s^*` (:mod:`fuzzynsb.theory.paper`), its verdict under each of
the three readings (:math:`\sum_i\lVert e_i\rVert^2 \le \sigma^2`,
:math:`\max_i\lVert e_i\rVert \le \sigma`, :math:`\max_{i,j}\lVert p_i - p_j\rVert \le \sigma`),
the certified radius :math:`R^*` of :func:`fuzzynsb.bounds.farthest.certify_radius`
(``"not proved"`` when it is not: never a measured number in its place) and the values the
paper prints (:data:`~fuzzynsb.experiments.data.PAPER_TABLE1`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from fractions import Fraction
from typing import Any, Literal

import numpy as np

from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.experiments.data import READING_NAMES, PrintedRow, printed_row
from fuzzynsb.experiments.options import ReproduceOptions
from fuzzynsb.experiments.scenarios import make_scenario
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.fuzzy.transforms import scale_design
from fuzzynsb.swarm.dynamics import swarm_shape
from fuzzynsb.swarm.simulate import SimulationResult, simulate
from fuzzynsb.sweep.points import content_hash
from fuzzynsb.sweep.runner import run_jobs
from fuzzynsb.theory.paper import paper_bound, reading_values

__all__ = [
    "TABLE1_COLUMNS",
    "RowCertificate",
    "SeedRun",
    "Stat",
    "Table1",
    "Table1Row",
    "certify_row",
    "display_table",
    "markdown_table",
    "run_table1",
    "table1_csv_rows",
]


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
        """JSON-ready copy: every attribute, in order."""
        return {f.name: getattr(self, f.name) for f in fields(self)} | {"holds": dict(self.holds)}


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
        From :class:`fuzzynsb.bounds.certificate.RadiusCertificate`.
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
        Whether the output centres were scaled with the distance
        (:func:`~fuzzynsb.fuzzy.transforms.scale_design`).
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


@dataclass(frozen=True)
class RowCertificate:
    """The certified radius of one design and swarm size, as a Table 1 row reports it.

    Attributes
    ----------
    bound, bound_exact:
        :math:`R^*` (rounded up) and as a rational; both ``None`` unless proved.
    status, theorem, reason:
        From :class:`fuzzynsb.bounds.certificate.RadiusCertificate`.
    """

    bound: float | None
    bound_exact: Fraction | None
    status: str
    theorem: str
    reason: str


def certify_row(design: Design, robots: int) -> RowCertificate:
    """Certify :math:`R^*` of ``design`` for ``robots`` robots in the plane."""
    cert = certify_radius(design, robots=robots, dim=2)
    if cert.status != "proved" or cert.bound is None:
        return RowCertificate(None, None, "not-proved", cert.theorem, cert.reason)
    return RowCertificate(
        float(cert.bound), cert.bound_exact, cert.status, cert.theorem, cert.reason
    )


def _seed_run(result: SimulationResult, seed: int, sigma: float) -> SeedRun:
    p = result.final_positions
    shape = swarm_shape(p)
    values = reading_values(p, sigma)
    holds = {name: ok for name, (_, _, ok) in values.items()}
    return SeedRun(
        seed=seed,
        steps=result.steps,
        converged=result.converged,
        nearest_radius=shape.nearest_radius,
        max_radius=shape.max_radius,
        sum_sq=shape.sum_sq,
        diameter=values["diameter"][0],
        holds=holds,
    )


@dataclass(frozen=True)
class _Point:
    """One computation of a Table 1 row: a seed's simulation, or (``seed`` ``None``) the
    row's certificate; the unit :func:`fuzzynsb.sweep.runner.run_jobs` runs."""

    key: str
    design: Design = field(compare=False, repr=False)
    robots: int
    seed: int | None
    options: ReproduceOptions
    sigma: float


def _compute(point: _Point) -> dict[str, Any]:
    """The row of ``point``: ``{"key", "status", "result"}`` with a SeedRun or a certificate."""
    des, opt = point.design, point.options
    if point.seed is None:
        return {"key": point.key, "status": "ok", "result": certify_row(des, point.robots)}
    side = opt.box_factor * des.distance
    sc = make_scenario(
        des,
        robots=point.robots,
        seed=point.seed,
        box=((0.0, 0.0), (side, side)),
        dt=opt.dt,
        steps=opt.table_steps,
        tol=opt.tol,
        save_every=max(opt.table_steps, 1),
    )
    return {
        "key": point.key,
        "status": "ok",
        "result": _seed_run(simulate(sc), point.seed, point.sigma),
    }


def run_table1(
    design: Design,
    options: ReproduceOptions,
    *,
    scale_output: bool = True,
    progress: Callable[[int], None] | None = None,
) -> Table1:
    """Run every Table 1 row (see the module docstring) and certify its :math:`R^*`.

    The simulations and certificates are the points of a sweep
    (:func:`fuzzynsb.sweep.runner.run_jobs`), run in this process in the order of the rows.

    Parameters
    ----------
    design:
        The base design, scaled to each distance with
        :func:`~fuzzynsb.fuzzy.transforms.scale_design`.
    options:
        Sizes (:func:`~fuzzynsb.experiments.options.default_options`).
    scale_output:
        Passed to :func:`~fuzzynsb.fuzzy.transforms.scale_design`.
    progress:
        Called with ``1`` after each simulation.
    """
    cells = []
    points: list[_Point] = []
    for n in options.robots:
        for dist in options.distances:
            des = scale_design(design, dist, scale_output=scale_output)
            bound = paper_bound(des, n)
            cells.append((n, des, bound))
            for seed in (*options.seeds, None):
                key = content_hash({"cell": [n, dist, seed], "options": options.to_dict()})
                points.append(_Point(key, des, n, seed, options, bound.sigma))

    def advance(row: Mapping[str, Any], _now: bool) -> None:
        if progress is not None and isinstance(row["result"], SeedRun):
            progress(1)

    done = run_jobs(points, _compute, on_row=advance).rows
    per_cell = len(options.seeds) + 1
    rows: list[Table1Row] = []
    for k, (n, des, bound) in enumerate(cells):
        results = [r["result"] for r in done[k * per_cell : (k + 1) * per_cell] if r is not None]
        runs, cert = results[:-1], results[-1]
        c = bound.constants
        ex = c.exact
        rows.append(
            Table1Row(
                robots=n,
                distance=des.distance,
                alpha=float(ex["alpha"]) if ex else c.alpha,
                beta=float(ex["beta"]) if ex else c.beta,
                sigma=bound.sigma,
                alpha_exact=ex["alpha"] if ex else None,
                beta_exact=ex["beta"] if ex else None,
                sigma_sq_exact=bound.sigma_sq_exact,
                runs=tuple(runs),
                certified=cert.bound,
                certified_exact=cert.bound_exact,
                certificate_status=cert.status,
                certificate_theorem=cert.theorem,
                certificate_reason=cert.reason,
                printed=printed_row(n, des.distance),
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
