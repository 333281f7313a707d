"""Design plots: input sets, output sets, the force ``F(u)`` and the pair gain ``g(s)``.

Uses matplotlib's object API (:class:`matplotlib.figure.Figure`), so no global ``pyplot``
state is touched and no display is needed.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from fuzzynsb.fuzzy.design import Design, membership

__all__ = ["design_figure"]


def design_figure(design: Design) -> Figure:
    """A 2x2 figure: input sets (paper Fig. 1), output sets (Fig. 2), ``F(u)``, ``g(s)``."""
    spec = design.spec
    fig = Figure(figsize=(11, 8), layout="constrained")
    axes = fig.subplots(2, 2)
    lo, hi = design.universe
    span = hi - lo
    u = np.linspace(lo - 0.05 * span, hi + 0.05 * span, 2001)
    ax = axes[0, 0]
    for t in spec.input.terms:
        ax.plot(u, membership(t, np.clip(u, lo, hi)), label=t.name)
    ax.set(title="Input sets B_k (u = s - d)", xlabel="u", ylabel="membership")
    ax.legend(fontsize="small", ncol=2)
    olo, ohi = spec.output.universe
    ospan = ohi - olo
    y = np.linspace(olo - 0.2 * ospan, ohi + 0.2 * ospan, 2001)
    ax = axes[0, 1]
    for t in spec.output.terms:
        ax.plot(y, membership(t, y), label=t.name)
    ax.axvspan(olo, ohi, color="0.92", zorder=0, label="universe")
    ax.set(title="Output sets A_k", xlabel="f", ylabel="membership")
    ax.legend(fontsize="small", ncol=2)
    ax = axes[1, 0]
    ax.plot(u, design.force(u), color="C3", label="F(u)")
    ax.plot(design.peaks, design.centers, "o", color="k", ms=4, label="(u_k, a_k)")
    ax.axhline(0, color="0.6", lw=0.8)
    ax.axvline(0, color="0.6", lw=0.8)
    ax.axvline(-design.distance, color="0.6", lw=0.8, ls="--")
    ax.set(title=f"Force F(u) ({spec.defuzzify})", xlabel="u = s - d", ylabel="F")
    ax.legend(fontsize="small")
    ax = axes[1, 1]
    d = design.distance
    s = np.linspace(1e-3 * d, hi + d + 0.5 * span, 2001)
    ax.plot(s, design.gain(s), color="C2")
    ax.axhline(0, color="0.6", lw=0.8)
    ax.axvline(d, color="0.6", lw=0.8, ls="--")
    ax.set(title="Pair gain g(s) = F(s - d)/s", xlabel="s (pair distance)", ylabel="g")
    # g -> -inf as s -> 0 (repulsion / s): show the range from s = d/4 on
    view = design.gain(s[s >= 0.25 * d])
    pad = 0.05 * float(np.ptp(view)) + 1e-12
    ax.set_ylim(float(np.min(view)) - pad, float(np.max(view)) + pad)
    title = spec.description or (spec.source.name if spec.source else "design")
    fig.suptitle(title)
    return fig
