"""Parameter studies: ``fuzzynsb sweep`` over a grid of sizes, dimensions and designs.

A ``SWEEP.yaml`` (:mod:`~fuzzynsb.sweep.spec`) names a base design or scenario, a task and a
grid; its points (:mod:`~fuzzynsb.sweep.points`, each named by a content hash) are computed
(:mod:`~fuzzynsb.sweep.tasks`) in this process, in local processes or on a Dask cluster
(:mod:`~fuzzynsb.sweep.runner`), each stored as it finishes (:mod:`~fuzzynsb.sweep.store`), and
tabulated (:mod:`~fuzzynsb.sweep.results`, :mod:`~fuzzynsb.sweep.study`). See ``docs/sweep.rst``.

May import: everything below it (up to :mod:`fuzzynsb.optimize`), numpy, and
``dask.distributed`` (only when a scheduler is given).
"""

from __future__ import annotations

from fuzzynsb.sweep.points import PointJob, expand
from fuzzynsb.sweep.runner import RunSummary, run_jobs
from fuzzynsb.sweep.spec import SweepSpec, load_sweep, parse_sweep
from fuzzynsb.sweep.store import PointStore
from fuzzynsb.sweep.study import SweepResult, run_sweep
from fuzzynsb.sweep.tasks import run_point

__all__ = [
    "PointJob",
    "PointStore",
    "RunSummary",
    "SweepResult",
    "SweepSpec",
    "expand",
    "load_sweep",
    "parse_sweep",
    "run_jobs",
    "run_point",
    "run_sweep",
]
