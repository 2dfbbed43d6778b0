"""The learning curves: collision rate and winner entropy against the environment steps lived,
the closed-set nets solid and the nets that learn while acting dashed in their closed net's
colour."""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure

from mcng.experiment.curve_rows import SIDES, WHILE_ACTING
from mcng.experiment.learning_curves import BOTH
from mcng.experiment.net_names import net_label

COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


def _colours(table: pd.DataFrame) -> dict[str, str]:
    """A colour per closed-set net; an acting net takes its closed net's."""
    closed = table.loc[table["learning"] != WHILE_ACTING, "net"]
    colours = {net: COLOURS[i % len(COLOURS)] for i, net in enumerate(dict.fromkeys(closed))}
    for net, reference in table.loc[table["learning"] == WHILE_ACTING,
                                    ["net", "closed"]].drop_duplicates().itertuples(index=False):
        colours[net] = colours.get(reference, COLOURS[len(colours) % len(COLOURS)])
    return colours


def _curve(ax, rows: pd.DataFrame, column: str, prefix: str, colour: str, dashed: bool,
           label: str) -> None:
    rows = rows.sort_values("steps")
    ax.fill_between(rows["steps"], rows[f"{prefix}_low"], rows[f"{prefix}_high"],
                    color=colour, alpha=0.15, linewidth=0)
    ax.plot(rows["steps"], rows[column], color=colour, linestyle="--" if dashed else "-",
            marker="o", markersize=3, label=label)


def figure_learning_curves(table: pd.DataFrame) -> Figure:
    """Top: per start side, each net's collision rate (mean over seeds, interval shaded)
    against the steps lived (log axis). Bottom: each gas's winner entropy against the same
    steps. A vertical line marks the end of the closed set (the random walk's transitions)."""
    colours = _colours(table)
    nets = list(dict.fromkeys(table["net"]))
    end = int(table["closed_set_end"].iloc[0])
    figure = Figure(figsize=(9.0, 6.4), layout="constrained")
    axes = figure.subplot_mosaic([list(SIDES), ["entropy"] * len(SIDES)])
    for name, ax in axes.items():
        side = BOTH if name == "entropy" else name
        column, prefix = ("entropy", "entropy") if name == "entropy" else ("collision_rate",
                                                                           "collision")
        for net in nets:
            rows = table.loc[(table["net"] == net) & (table["side"] == side)]
            if rows[column].isna().all():
                continue  # a map without units has no winner entropy
            acting = bool((rows["learning"] == WHILE_ACTING).any())
            _curve(ax, rows, column, prefix, colours[net], acting,
                   f"{net_label(net)}{' (while acting)' if acting else ''}")
        ax.axvline(end, color="grey", linewidth=0.8, linestyle=":")
        ax.set_xscale("log")
        ax.grid(alpha=0.3)
        ax.set_xlabel("environment steps lived")
        ax.set_title("winner entropy (nats)" if name == "entropy" else f"{name} start",
                     fontsize=10)
    axes[SIDES[0]].set_ylabel("collision rate (seeds' mean, 95 %)")
    axes["entropy"].set_ylabel("winner entropy")
    axes["entropy"].annotate("closed set complete", (end, 1.0), xycoords=("data", "axes fraction"),
                             xytext=(-3, -10), textcoords="offset points", fontsize=7,
                             color="grey", ha="right")
    figure.legend(*axes[SIDES[0]].get_legend_handles_labels(), loc="outside lower center",
                  ncols=min(4, len(nets)), fontsize=7, frameon=False)
    return figure
