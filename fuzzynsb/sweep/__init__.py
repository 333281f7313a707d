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

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.sweep.points import PointJob as PointJob
    from fuzzynsb.sweep.points import expand as expand
    from fuzzynsb.sweep.runner import RunSummary as RunSummary
    from fuzzynsb.sweep.runner import run_jobs as run_jobs
    from fuzzynsb.sweep.spec import SweepSpec as SweepSpec
    from fuzzynsb.sweep.spec import load_sweep as load_sweep
    from fuzzynsb.sweep.spec import parse_sweep as parse_sweep
    from fuzzynsb.sweep.store import PointStore as PointStore
    from fuzzynsb.sweep.study import SweepResult as SweepResult
    from fuzzynsb.sweep.study import run_sweep as run_sweep
    from fuzzynsb.sweep.tasks import run_point as run_point

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "PointJob": "fuzzynsb.sweep.points",
    "expand": "fuzzynsb.sweep.points",
    "RunSummary": "fuzzynsb.sweep.runner",
    "run_jobs": "fuzzynsb.sweep.runner",
    "SweepSpec": "fuzzynsb.sweep.spec",
    "load_sweep": "fuzzynsb.sweep.spec",
    "parse_sweep": "fuzzynsb.sweep.spec",
    "PointStore": "fuzzynsb.sweep.store",
    "SweepResult": "fuzzynsb.sweep.study",
    "run_sweep": "fuzzynsb.sweep.study",
    "run_point": "fuzzynsb.sweep.tasks",
}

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

__getattr__, __dir__ = lazy_exports("fuzzynsb.sweep", _EXPORTS, globals(), __all__)
