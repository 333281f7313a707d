r"""Re-run the paper's experiments: Table 1 and Figures 5–7 (no I/O here).

:func:`reproduce` runs everything and returns a :class:`ReproduceResult`;
:mod:`fuzzynsb.cli.reproduce` writes it to disk (``fuzzynsb reproduce``). The pieces:
:mod:`~fuzzynsb.experiments.data` (the bundled design and the paper's printed values),
:mod:`~fuzzynsb.experiments.options` (sizes), :mod:`~fuzzynsb.experiments.table1` and
:mod:`~fuzzynsb.experiments.figures`; the figures are drawn by :mod:`fuzzynsb.plotting.paper`.

Table 1 scales the bundled design to each distance (:func:`fuzzynsb.fuzzy.transforms.scale_design`):
with :math:`c = \sigma_s^*/10`, every input breakpoint **and** every output centre is multiplied
by :math:`c`, so the force law is :math:`F_c(u) = c\,F(u/c)`. This is the geometrically similar
design: the segment slopes, hence :math:`\alpha = G_{a\min} = 0.02`, are those the paper prints
for both distances, and a swarm of the scaled design is exactly the original swarm magnified by
:math:`c`.

The other choice, scaling only the breakpoints (keeping the output centres,
``scale_output=False``), gives the vector field :math:`F(u/c) = F_c(u)/c`: the same field divided
by the constant :math:`c`. Its trajectories are the same curves traversed :math:`c` times more
slowly, so the final radii, the paper's :math:`\sigma` and the certified :math:`R^*` are all
identical; only :math:`\alpha = G_{a\min}/c` and :math:`\beta` as printed change (and the run
takes :math:`c` times more steps).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from fuzzynsb.experiments.data import paper_design
from fuzzynsb.experiments.figures import Fig5Data, Fig6Data, Fig7Data, run_fig5, run_fig6, run_fig7
from fuzzynsb.experiments.options import ReproduceOptions, default_options
from fuzzynsb.experiments.table1 import Table1, run_table1
from fuzzynsb.fuzzy.design import Design

__all__ = ["ReproduceResult", "reproduce"]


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
        The data behind the figures (drawn by :func:`fuzzynsb.plotting.paper.figure5`,
        :func:`~fuzzynsb.plotting.paper.figure6` and :func:`~fuzzynsb.plotting.paper.figure7`).
    status:
        :attr:`~fuzzynsb.experiments.table1.Table1.status`.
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
        Use :func:`~fuzzynsb.experiments.options.default_options` ``(quick=True)``
        (ignored when ``options`` is given).
    design:
        Base design (default :func:`~fuzzynsb.experiments.data.paper_design`); Table 1
        scales it to each distance, the figures use it as it is.
    options:
        Explicit sizes.
    scale_output:
        Passed to :func:`~fuzzynsb.fuzzy.transforms.scale_design`.
    progress:
        Called with ``1`` after each of the
        :func:`~fuzzynsb.experiments.options.plan_size` simulations.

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
