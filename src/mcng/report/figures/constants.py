"""The map of the literal rule's constants: α' on the known densities and the literal nets'
entropy on the robot's data against eps0, one colour per cap, one line style per λ_f."""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure

from mcng.experiment.magnification import THEORY_TOLERANCE
from mcng.experiment.net_names import net_label

COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e")
STYLES = ("-", "--", ":", "-.")


def _lines(ax, rows: pd.DataFrame, value: str, spread: str, caps: list[str],
           ends: list[float]) -> None:
    for colour, cap in zip(COLOURS, caps, strict=False):
        for style, end in zip(STYLES, ends, strict=False):
            line = rows.loc[(rows["cap"] == cap) & (rows["lambda_final"] == end)
                            ].sort_values("eps0")
            if line.empty:
                continue
            ax.errorbar(line["eps0"], line[value], yerr=line[spread], color=colour,
                        linestyle=style, marker="o", markersize=3, capsize=2,
                        label=f"eps_max = {cap}, λ_f = {end:g}")


def figure_constants(theory: pd.DataFrame, robot: pd.DataFrame) -> Figure:
    """Top row: per controlled case, α' against eps0 with α(m+1) and its tolerance band.
    Bottom row: per literal net, the entropy against eps0 with the paper's Table 1 value; last,
    the capped fraction against |α' − α(m+1)| on the known densities."""
    theory = theory.assign(cap=theory["cap"].astype(str))
    robot = robot.assign(cap=robot["cap"].astype(str))
    caps = list(dict.fromkeys(theory.sort_values("eps_max", na_position="last")["cap"]))
    ends = sorted(theory["lambda_final"].unique())
    cases = list(dict.fromkeys(zip(theory["dim"], theory["m"], strict=True)))
    nets = list(dict.fromkeys(robot["net"]))
    columns = max(len(cases), len(nets) + 1)
    figure = Figure(figsize=(3.6 * columns, 7.0), layout="constrained")
    axes = figure.subplots(2, columns, squeeze=False)
    for ax, (dim, m) in zip(axes[0], cases, strict=False):
        rows = theory.loc[(theory["dim"] == dim) & (theory["m"] == m)]
        target = rows["alpha_theory"].iloc[0]
        ax.axhspan(target - THEORY_TOLERANCE, target + THEORY_TOLERANCE, color="grey",
                   alpha=0.15, linewidth=0)
        ax.axhline(target, color="grey", linewidth=1.2)
        _lines(ax, rows, "alpha_measured", "alpha_std", caps, ends)
        ax.set_title(f"{dim}-D, m = {m:g}: α(m+1) = {target:.3f}", fontsize=10)
        ax.set_ylabel("α'")
    for ax, net in zip(axes[1], nets, strict=False):
        rows = robot.loc[robot["net"] == net]
        paper = rows["paper_entropy"].dropna()
        if len(paper):
            ax.axhline(paper.iloc[0], color="black", linestyle=":", linewidth=1.2,
                       label="paper, Table 1")
        # The plain net at the first point's λ_f (the default's; it reads λ_f too).
        ax.axhline(rows["plain_entropy"].iloc[0], color="grey", linewidth=1.0,
                   label=f"{net_label(rows['plain_net'].iloc[0])}, λ_f = "
                         f"{rows['lambda_final'].iloc[0]:g}")
        _lines(ax, rows, "entropy", "entropy_sd", caps, ends)
        ax.set_title(f"{net_label(net)} on the robot's data", fontsize=10)
        ax.set_ylabel("winner entropy (nats)")
    for ax in [*axes[0][:len(cases)], *axes[1][:len(nets)]]:
        ax.set_xscale("log")
        ax.set_xlabel("eps0")
        ax.grid(alpha=0.3)
    scatter = axes[1][len(nets)]
    capped = theory.loc[theory["alpha_measured"].notna()]
    for colour, cap in zip(COLOURS, caps, strict=False):
        rows = capped.loc[capped["cap"] == cap]
        scatter.scatter(rows["capped_fraction"], rows["alpha_error"].abs(), color=colour,
                        s=14, label=f"eps_max = {cap}")
    scatter.axhline(THEORY_TOLERANCE, color="grey", linewidth=1.0)
    scatter.set_xlabel("fraction of steps capped")
    scatter.set_ylabel("|α' − α(m+1)|")
    scatter.set_title("the cap against the error", fontsize=10)
    scatter.grid(alpha=0.3)
    for row in axes:
        for ax in row:
            if not ax.has_data():
                ax.set_visible(False)
    handles, labels = axes[1][0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncols=min(4, len(labels)),
                  fontsize=7, frameon=False)
    return figure
