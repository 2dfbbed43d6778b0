"""The contrast over the planner: the seed-paired differences in collision rate against the
grid's first axis (the anticipation depth), one panel per start side."""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure

from mcng.experiment.net_names import net_label

# One colour per difference, one line style per line value (the collision penalty).
COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd")
STYLES = ("-", "--", ":", "-.")


def figure_contrast(table: pd.DataFrame) -> Figure:
    """Per side (a panel), per difference (a colour) and line value (a style): the mean
    difference over x with its interval shaded, and the zero line (below it the controlled net
    collides less)."""
    sides = list(dict.fromkeys(table["side"]))
    pairs = list(dict.fromkeys(zip(table["net"], table["reference"], strict=True)))
    lines = list(dict.fromkeys(table["line"]))
    figure = Figure(figsize=(4.2 * len(sides) + 1.0, 3.8), layout="constrained")
    axes = figure.subplots(1, len(sides), sharey=True, squeeze=False)[0]
    for ax, side in zip(axes, sides, strict=True):
        for colour, (net, reference) in zip(COLOURS, pairs, strict=False):
            for style, line in zip(STYLES, lines, strict=False):
                rows = table.loc[(table["side"] == side) & (table["net"] == net)
                                 & (table["reference"] == reference)
                                 & (table["line"] == line)].sort_values("x")
                ax.fill_between(rows["x"], rows["low"], rows["high"], color=colour, alpha=0.15,
                                linewidth=0)
                ax.plot(rows["x"], rows["difference"], color=colour, linestyle=style,
                        marker="o", markersize=3,
                        label=f"{net_label(net)} − {net_label(reference)}, "
                              f"{rows['line_key'].iloc[0]} = {line:g}")
        ax.axhline(0.0, color="black", linewidth=0.8)
        ax.set_title(f"{side} start", fontsize=10)
        ax.set_xlabel(table["x_key"].iloc[0])
        ax.set_xticks(sorted(table["x"].unique()))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("difference in collision rate (seeds' mean, 95 %)")
    figure.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center",
                  ncols=min(4, len(pairs) * len(lines)), fontsize=7, frameon=False)
    return figure
