"""The paper's experiments re-run: Table 1 and the data behind Figures 5–7 (no I/O, no plots).

The main entry points are re-exported here, except :func:`fuzzynsb.experiments.reproduce.reproduce`
(a package attribute of that name would hide its module); the modules hold the rest:
:mod:`~fuzzynsb.experiments.data` (the bundled design, the paper's printed values),
:mod:`~fuzzynsb.experiments.options`, :mod:`~fuzzynsb.experiments.scenarios`,
:mod:`~fuzzynsb.experiments.table1`, :mod:`~fuzzynsb.experiments.figures` and
:mod:`~fuzzynsb.experiments.reproduce`.

May import: everything below it (up to :mod:`fuzzynsb.sweep`), numpy.
"""

from __future__ import annotations

from fuzzynsb.experiments.data import FIELD_GOAL, FIELD_OBSTACLES, PAPER_TABLE1, paper_design
from fuzzynsb.experiments.figures import Fig5Data, Fig6Data, Fig7Data, GainRun, figures_dict
from fuzzynsb.experiments.options import ReproduceOptions, default_options, plan_size
from fuzzynsb.experiments.reproduce import ReproduceResult
from fuzzynsb.experiments.scenarios import make_scenario
from fuzzynsb.experiments.table1 import Table1, display_table, markdown_table, table1_csv_rows

__all__ = [
    "FIELD_GOAL",
    "FIELD_OBSTACLES",
    "PAPER_TABLE1",
    "Fig5Data",
    "Fig6Data",
    "Fig7Data",
    "GainRun",
    "ReproduceOptions",
    "ReproduceResult",
    "Table1",
    "default_options",
    "display_table",
    "figures_dict",
    "make_scenario",
    "markdown_table",
    "paper_design",
    "plan_size",
    "table1_csv_rows",
]
