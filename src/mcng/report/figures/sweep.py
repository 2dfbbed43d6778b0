"""The neuron-count sweep: entropy and collision rate against the number of neurons."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import ScalarFormatter

from mcng.experiment.net_names import net_label


def figure_sweep(table: pd.DataFrame) -> Figure:
    """Two panels over N: winner entropy relative to ln N (mean ± sd over seeds), and the
    collision rate (the mean of the per-seed rates) with its bootstrap 95 % interval over seeds,
    one line per net."""
    figure = Figure(figsize=(9.0, 3.6), layout="constrained")
    left, right = figure.subplots(1, 2)
    for index, (net, rows) in enumerate(table.groupby("net", sort=False)):
        rows = rows.sort_values("n_units")
        shift = (index - 1) * 0.015  # keep the error bars of the nets apart on a log axis
        x = rows["n_units"].to_numpy(float) * (1 + shift)
        label = net_label(net)
        left.errorbar(x, rows["entropy_fraction"], yerr=rows["entropy_sd"].fillna(0)
                      / rows["h_max"], marker="o", capsize=3, label=label)
        rate = rows["collision_rate"].to_numpy(float)
        errors = np.vstack([rate - rows["collision_low"], rows["collision_high"] - rate])
        right.errorbar(x, rate, yerr=errors, marker="o", capsize=3, label=label)
    for ax in (left, right):
        ax.set_xscale("log")
        ax.minorticks_off()  # the log axis's minor labels (4×10¹ …) would crowd the sizes
        ax.set_xticks(sorted(table["n_units"].unique()))
        ax.get_xaxis().set_major_formatter(ScalarFormatter())
        ax.set_xlabel("number of neurons N")
        ax.grid(alpha=0.3)
    left.set_ylabel("winner entropy H / ln N")
    right.set_ylabel("collision rate (seeds' mean, 95 %)")
    right.set_ylim(-0.02, 1.02)
    right.legend(fontsize=8)
    return figure
