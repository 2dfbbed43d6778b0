"""The Grassberger–Procaccia diagnostic figure: correlation sum and local slopes.

A dimension estimate is only as good as its scaling region, so the figure shows the evidence
for it: log C(r) against log r with the fitted line over the chosen range, and below it the
local slopes, which should be flat at the estimate inside that range.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from mcng.learning.dimension import CorrelationDimension

_FIT_COLOUR = "tab:red"
_SPAN_COLOUR = "0.9"


def figure_correlation_sum(result: CorrelationDimension, title: str | None = None) -> Figure:
    """Two stacked panels sharing the radius axis: log10 C(r) above, local slopes below.

    The scaling region is shaded in both, the fitted line drawn over it in the upper panel and
    the estimate drawn as a horizontal line in the lower one.
    """
    figure = Figure(figsize=(6.0, 6.0), layout="constrained")
    upper, lower = figure.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    _draw_correlation_sum(upper, result)
    _draw_local_slopes(lower, result)
    upper.set_title(title if title is not None else "Correlation sum")
    return figure


def _shade_fit_range(ax: Axes, result: CorrelationDimension) -> None:
    low, high = result.fit_range
    ax.axvspan(np.log10(low), np.log10(high), color=_SPAN_COLOUR, zorder=0, label="fit range")


def _draw_correlation_sum(ax: Axes, result: CorrelationDimension) -> None:
    log_r = np.log10(result.radii)
    inside = result.fit_mask()
    _shade_fit_range(ax, result)
    ax.plot(log_r, np.log10(result.correlation_sums), "o-", color="0.3", markersize=3,
            label="C(r)")
    # The fit is in natural logarithms; converting both axes to log10 keeps the slope.
    fitted = (result.dimension * np.log(result.radii[inside]) + result.fit_intercept) / np.log(10)
    ax.plot(log_r[inside], fitted, "-", color=_FIT_COLOUR, linewidth=2,
            label=f"fit, slope {result.dimension:.3f}")
    ax.set_ylabel("log10 C(r)")
    ax.legend(loc="lower right", fontsize="small")
    ax.text(0.02, 0.97, f"{result.n_points} points, {result.n_pairs} pairs, "
            f"Theiler window {result.theiler_window}",
            transform=ax.transAxes, va="top", fontsize="small")


def _draw_local_slopes(ax: Axes, result: CorrelationDimension) -> None:
    _shade_fit_range(ax, result)
    ax.plot(np.log10(result.radii), result.local_slopes, "o-", color="0.3", markersize=3,
            label="d log C / d log r")
    ax.axhline(result.dimension, color=_FIT_COLOUR, linewidth=1.5,
               label=f"d_GP = {result.dimension:.3f}")
    # Noisy slopes at the smallest radii can dwarf the estimate; keep it readable.
    ax.set_ylim(0.0, max(1.0, 2.0 * result.dimension))
    ax.set_xlabel("log10 r")
    ax.set_ylabel("local slope")
    ax.legend(loc="upper right", fontsize="small")
