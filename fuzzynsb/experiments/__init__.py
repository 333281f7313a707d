"""The paper's experiments re-run: Table 1 and the data behind Figures 5–7 (no I/O, no plots).

May import: everything below it (up to :mod:`fuzzynsb.optimize`), numpy.
"""

from __future__ import annotations

from fuzzynsb.experiments.data import (
    FIELD_GOAL,
    FIELD_OBSTACLES,
    FIELD_START_BOX,
    PAPER_BREAKPOINTS,
    PAPER_CENTERS,
    PAPER_DISTANCE,
    PAPER_TABLE1,
    READING_NAMES,
    TABLE1_DISTANCES,
    TABLE1_ROBOTS,
    PrintedRow,
    paper_design,
    printed_row,
)
from fuzzynsb.experiments.figures import (
    Fig5Data,
    Fig6Data,
    Fig7Data,
    GainRun,
    figures_dict,
    run_fig5,
    run_fig6,
    run_fig7,
    time_to_goal,
)
from fuzzynsb.experiments.options import ReproduceOptions, default_options, plan_size
from fuzzynsb.experiments.reproduce import ReproduceResult, reproduce
from fuzzynsb.experiments.scenarios import make_scenario
from fuzzynsb.experiments.table1 import (
    TABLE1_COLUMNS,
    RowCertificate,
    SeedRun,
    Stat,
    Table1,
    Table1Row,
    certify_row,
    display_table,
    markdown_table,
    run_table1,
    table1_csv_rows,
)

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
    "RowCertificate",
    "SeedRun",
    "Stat",
    "Table1",
    "Table1Row",
    "certify_row",
    "default_options",
    "display_table",
    "figures_dict",
    "make_scenario",
    "markdown_table",
    "paper_design",
    "plan_size",
    "printed_row",
    "reproduce",
    "run_fig5",
    "run_fig6",
    "run_fig7",
    "run_table1",
    "table1_csv_rows",
    "time_to_goal",
]
