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

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.experiments.data import FIELD_GOAL as FIELD_GOAL
    from fuzzynsb.experiments.data import FIELD_OBSTACLES as FIELD_OBSTACLES
    from fuzzynsb.experiments.data import PAPER_TABLE1 as PAPER_TABLE1
    from fuzzynsb.experiments.data import paper_design as paper_design
    from fuzzynsb.experiments.figures import Fig5Data as Fig5Data
    from fuzzynsb.experiments.figures import Fig6Data as Fig6Data
    from fuzzynsb.experiments.figures import Fig7Data as Fig7Data
    from fuzzynsb.experiments.figures import GainRun as GainRun
    from fuzzynsb.experiments.figures import figures_dict as figures_dict
    from fuzzynsb.experiments.options import ReproduceOptions as ReproduceOptions
    from fuzzynsb.experiments.options import default_options as default_options
    from fuzzynsb.experiments.options import plan_size as plan_size
    from fuzzynsb.experiments.reproduce import ReproduceResult as ReproduceResult
    from fuzzynsb.experiments.scenarios import make_scenario as make_scenario
    from fuzzynsb.experiments.table1 import Table1 as Table1
    from fuzzynsb.experiments.table1 import display_table as display_table
    from fuzzynsb.experiments.table1 import markdown_table as markdown_table
    from fuzzynsb.experiments.table1 import table1_csv_rows as table1_csv_rows

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "FIELD_GOAL": "fuzzynsb.experiments.data",
    "FIELD_OBSTACLES": "fuzzynsb.experiments.data",
    "PAPER_TABLE1": "fuzzynsb.experiments.data",
    "paper_design": "fuzzynsb.experiments.data",
    "Fig5Data": "fuzzynsb.experiments.figures",
    "Fig6Data": "fuzzynsb.experiments.figures",
    "Fig7Data": "fuzzynsb.experiments.figures",
    "GainRun": "fuzzynsb.experiments.figures",
    "figures_dict": "fuzzynsb.experiments.figures",
    "ReproduceOptions": "fuzzynsb.experiments.options",
    "default_options": "fuzzynsb.experiments.options",
    "plan_size": "fuzzynsb.experiments.options",
    "ReproduceResult": "fuzzynsb.experiments.reproduce",
    "make_scenario": "fuzzynsb.experiments.scenarios",
    "Table1": "fuzzynsb.experiments.table1",
    "display_table": "fuzzynsb.experiments.table1",
    "markdown_table": "fuzzynsb.experiments.table1",
    "table1_csv_rows": "fuzzynsb.experiments.table1",
}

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

__getattr__, __dir__ = lazy_exports("fuzzynsb.experiments", _EXPORTS, globals(), __all__)
