"""The paper's premise, visible: where the random walk's frames sit on the clearance scale,
and where each net's prototypes sit on it."""

from __future__ import annotations

import itertools
from collections.abc import Mapping

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from mcng.experiment.net_names import net_label
from mcng.experiment.situations import KINDS


def figure_sensory_statistics(clearances: np.ndarray, unit_clearances: Mapping[str, np.ndarray],
                              shares: pd.DataFrame, near: float, edges: np.ndarray) -> Figure:
    """Left: the share of frames per clearance bin (bars) and the share of each net's units
    whose frames have their median clearance in that bin (lines); right: the share of frames
    per kind of situation, mean over seeds."""
    figure = Figure(figsize=(10.0, 3.8), layout="constrained")
    left, right = figure.subplots(1, 2, width_ratios=[2.2, 1])
    bins = np.r_[edges, max(edges[-1] * 1.5, float(np.nanmax(clearances, initial=0)))]
    centres = np.arange(len(bins) - 1)
    data_share = np.histogram(np.clip(clearances, bins[0], bins[-1]), bins)[0] / clearances.size
    left.bar(centres, data_share, color="0.8", label="random-walk frames")
    for net, values in unit_clearances.items():
        values = values[np.isfinite(values)]
        share = np.histogram(np.clip(values, bins[0], bins[-1]), bins)[0] / max(values.size, 1)
        left.plot(centres, share, marker="o", label=f"{net_label(net)} units")
    left.axvline(np.searchsorted(bins, near) - 0.5, color="k", ls="--", lw=1)
    left.text(np.searchsorted(bins, near) - 0.45, left.get_ylim()[1] * 0.92,
              f"near: < {near * 100:g} cm", fontsize=8)
    labels = [f"{lo * 100:g}–{hi * 100:g}" for lo, hi in itertools.pairwise(bins)]
    labels[-1] = f"≥ {bins[-2] * 100:g}"
    left.set_xticks(centres, labels, fontsize=8)
    left.set_xlabel("clearance: robot's edge to the nearest surface (cm)")
    left.set_ylabel("share")
    left.legend(fontsize=8)
    means = [shares[f"share_{kind.replace(' ', '_')}"].mean() for kind in KINDS]
    right.barh(range(len(KINDS)), means, color="0.6")
    right.set_yticks(range(len(KINDS)), KINDS, fontsize=8)
    right.invert_yaxis()
    right.set_xlabel("share of frames")
    right.set_xlim(0, 1)
    for y, value in enumerate(means):
        right.text(value + 0.02, y, f"{value:.2f}", va="center", fontsize=8)
    return figure
