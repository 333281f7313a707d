r"""The paper's printed values and the bundled design the experiments start from.

Holds the bundled design (:func:`paper_design`, the design of ``examples/paper.yaml``), the
sizes of Table 1, the obstacle field of Figs. 6 and 7 and Table 1 as the paper prints it
(:data:`PAPER_TABLE1`).

Examples
--------
>>> row = PAPER_TABLE1[4]
>>> (row.robots, row.distance, row.sigma, round(row.sigma_from_formula, 2))
(30, 10.0, 8.77, 8.28)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import partition_spec

__all__ = [
    "FIELD_GOAL",
    "FIELD_OBSTACLES",
    "FIELD_START_BOX",
    "PAPER_BREAKPOINTS",
    "PAPER_CENTERS",
    "PAPER_DISTANCE",
    "PAPER_TABLE1",
    "READING_NAMES",
    "TABLE1_DISTANCES",
    "TABLE1_ROBOTS",
    "PrintedRow",
    "paper_design",
    "printed_row",
]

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


def printed_row(robots: int, distance: float) -> PrintedRow | None:
    """The paper's printed row for ``(robots, distance)``, ``None`` when it prints none.

    >>> printed_row(20, 10.0).sigma, printed_row(40, 10.0)
    (10.25, None)
    """
    for row in PAPER_TABLE1:
        if row.robots == robots and row.distance == distance:
            return row
    return None


def paper_design() -> Design:
    """The bundled design: ``examples/paper.yaml``, built in memory.

    Triangular input sets forming a partition of unity with peaks :data:`PAPER_BREAKPOINTS`,
    centre-average defuzzification, centres :data:`PAPER_CENTERS`, :math:`d = 10`. The force
    is the piecewise-linear interpolation through :math:`(u_k, a_k)`, the same function as the
    file's (the output sets' widths do not enter the centre-average formula).

    >>> float(paper_design().force(20.0))
    0.4
    """
    spec = partition_spec(PAPER_BREAKPOINTS, PAPER_CENTERS, distance=PAPER_DISTANCE)
    return build_design(spec)
