"""The sensitivity run: every claim's verdict in the default and in each variant."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE, VERDICTS

# The report's verdict colours (templates/report/style.css), in the order of VERDICTS.
VERDICT_COLOURS = {SUPPORTED: "#1a7f37", NOT_SUPPORTED: "#b3261e", UNDECIDABLE: "#d9c27a"}


def figure_sensitivity(table: pd.DataFrame) -> Figure:
    """Claims (rows, in the table's order) against variants (columns, the default first),
    each cell coloured by the verdict; a cell that differs from the default is marked."""
    claims = list(dict.fromkeys(table["id"]))
    variants = list(dict.fromkeys(table["variant"]))
    verdicts = table.pivot(index="id", columns="variant", values="verdict").loc[claims, variants]
    codes = verdicts.apply(lambda column: column.map(VERDICTS.index)).to_numpy(int)
    figure = Figure(figsize=(2.2 + 0.55 * len(variants), 1.0 + 0.24 * len(claims)),
                    layout="constrained")
    ax = figure.subplots()
    ax.imshow(codes, cmap=ListedColormap([VERDICT_COLOURS[v] for v in VERDICTS]),
              vmin=-0.5, vmax=len(VERDICTS) - 0.5, aspect="auto", interpolation="nearest")
    rows, columns = np.nonzero(codes != codes[:, [0]])
    ax.plot(columns, rows, linestyle="none", marker="x", color="white", markersize=5)
    ax.set_xticks(range(len(variants)), variants, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(len(claims)), claims, fontsize=7)
    ax.set_xticks(np.arange(len(variants) + 1) - 0.5, minor=True)
    ax.set_yticks(np.arange(len(claims) + 1) - 0.5, minor=True)
    ax.grid(which="minor", color="white", linewidth=1)
    ax.tick_params(which="minor", length=0)
    figure.legend(handles=[Patch(color=VERDICT_COLOURS[v], label=v) for v in VERDICTS]
                  + [Patch(color="white", label="× differs from the default")],
                  loc="outside lower center", ncols=2, fontsize=7, frameon=False)
    return figure
