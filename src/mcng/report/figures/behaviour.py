"""Behaviour figures: the paper's Figure 3 (trials with evaluation signals) and the statistics.

:func:`figure_trials` draws one column per net (NG, mcNG1, mcNG2, then further nets on further
rows of three): the arena from above with the robot's body as a circle at every step of the
trial from the left and from the right start, and below it the evaluation signal of every step
for both starts, collisions marked.
:func:`figure_behaviour_stats` draws the collision and goal rates per net and side (the means of
the per-seed rates) with their bootstrap 95 % intervals over seeds.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from mcng.experiment.net_names import net_label, ordered_nets
from mcng.world.scenario import Scenario

SIDE_COLOURS = {"left": "tab:blue", "right": "tab:orange"}
COLLISION_COLOUR = "crimson"
MAX_TRIAL_COLUMNS = 3


def side_colour(side: str) -> str:
    """The colour of a start side's trials (grey for a side without one)."""
    return SIDE_COLOURS.get(side, "tab:gray")


def figure_trials(
    trials_by_net: Mapping[str, Mapping[str, pd.DataFrame]],
    scenario: Scenario | None,
    body_diameter: float,
) -> Figure:
    """The paper's Figure 3: per net, the trials from above and their evaluation signals.

    ``trials_by_net[net][side]`` is a trial frame of :func:`mcng.experiment.trials.run_trial`.  With
    ``scenario`` None the arena is left out (the trajectories alone are drawn).
    """
    nets = ordered_nets(list(trials_by_net))
    # At most three nets side by side (the paper's Figure 3); more wrap onto further rows.
    n_cols = min(len(nets), MAX_TRIAL_COLUMNS)
    n_rows = -(-len(nets) // n_cols)
    figure = Figure(figsize=(4.2 * n_cols, 6.0 * n_rows), layout="constrained")
    axes = figure.subplots(2 * n_rows, n_cols, squeeze=False,
                           height_ratios=[2.0, 1.0] * n_rows)
    for index, net in enumerate(nets):
        row, column = divmod(index, n_cols)
        top, bottom = axes[2 * row, column], axes[2 * row + 1, column]
        draw_arena(top, scenario)
        for side, frame in trials_by_net[net].items():
            _draw_path(top, frame, side_colour(side), body_diameter / 2.0)
            _draw_evaluation(bottom, frame, side_colour(side), side)
        top.set_title(net_label(net))
        bottom.set_xlabel("step")
        if column == 0:
            bottom.set_ylabel("evaluation signal")
            bottom.legend(loc="center left", fontsize="small")
    for index in range(len(nets), n_rows * n_cols):
        row, column = divmod(index, n_cols)
        axes[2 * row, column].axis("off")
        axes[2 * row + 1, column].axis("off")
    return figure


def draw_arena(ax: Axes, scenario: Scenario | None) -> None:
    """The arena from above filling ``ax``, without ticks (nothing with ``scenario`` None)."""
    if scenario is not None:
        # Imported here: the arena drawing lives with the scenario code.
        from mcng.report.figures.world import draw_scenario

        draw_scenario(ax, scenario)
        ax.set_xlim(0.0, scenario.width)
        ax.set_ylim(0.0, scenario.height)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def _draw_path(ax: Axes, frame: pd.DataFrame, colour: str, radius: float) -> None:
    centres = frame[["x", "y"]].to_numpy(float)
    circles = [Circle((x, y), radius) for x, y in centres]
    ax.add_collection(PatchCollection(circles, facecolor="none", edgecolor=colour,
                                      linewidth=0.8))
    ax.plot(*centres[0], marker="o", color=colour, markersize=4)
    hits = frame["collision"].to_numpy(bool)
    ax.plot(centres[hits, 0], centres[hits, 1], linestyle="none", marker="x",
            color=COLLISION_COLOUR, markersize=9, markeredgewidth=2)
    ax.autoscale_view()


def _draw_evaluation(ax: Axes, frame: pd.DataFrame, colour: str, side: str) -> None:
    moves = frame.iloc[1:]
    ax.plot(moves["step"], moves["reward"], marker="o", markersize=3, linewidth=1.0,
            color=colour, label=f"{side} start")
    hits = moves[moves["collision"].astype(bool)]
    ax.plot(hits["step"], hits["reward"], linestyle="none", marker="x", markersize=9,
            markeredgewidth=2, color=COLLISION_COLOUR)
    ax.axhline(0.0, color="0.7", linewidth=0.6)
    ax.set_ylim(-1.25, 1.25)


def figure_behaviour_stats(table: pd.DataFrame) -> Figure:
    """Collision and goal rates per net and side with their intervals (from
    :func:`mcng.experiment.behaviour.behaviour_table`)."""
    nets = ordered_nets(table["net"])
    sides = list(dict.fromkeys(table["side"]))
    figure = Figure(figsize=(8.5, 3.4), layout="constrained")
    axes = figure.subplots(1, 2, sharey=True)
    offsets = np.linspace(-0.15, 0.15, len(sides)) if len(sides) > 1 else np.zeros(1)
    for ax, prefix, title in zip(axes, ("collision", "goal"), ("collision rate", "goal rate"),
                                 strict=True):
        for offset, side in zip(offsets, sides, strict=True):
            rows = table[table["side"] == side].set_index("net").reindex(nets)
            rate = rows[f"{prefix}_rate"].to_numpy(float)
            errors = np.clip(np.vstack([rate - rows[f"{prefix}_low"],
                                        rows[f"{prefix}_high"] - rate]), 0.0, None)
            ax.errorbar(np.arange(len(nets)) + offset, rate, yerr=errors, fmt="o", capsize=3,
                        color=side_colour(side), label=f"{side} start")
        # One word a line, so that five or more nets' labels do not overlap.
        ax.set_xticks(np.arange(len(nets)),
                      [net_label(n).replace(" ", "\n") for n in nets])
        ax.set_xlim(-0.5, len(nets) - 0.5)
        ax.set_ylim(-0.03, 1.03)
        ax.set_title(f"{title} (95 % interval)")
    axes[0].set_ylabel("fraction of trials")
    axes[0].legend(loc="best", fontsize="small")
    return figure
