"""Figure 3, alive: a trial step by step, with what the robot sees and how it represents it.

Each frame shows the arena from above with the path so far and the robot's body, beside it
two of the paper's octagons -- the sensory vector of the step and the prototype of the
winning assembly (marked when it codes free space) -- and underneath the evaluation signal so
far.  Written as a GIF with Pillow (it comes with matplotlib), small enough to embed in the report:
a low resolution and a few frames per second, the still part of each frame drawn only once.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from mcng.common.io import save_gif
from mcng.experiment.trials import sensory_columns
from mcng.report.figures.behaviour import draw_arena, side_colour
from mcng.report.figures.octagon import draw_octagon
from mcng.world.scenario import Scenario

# A long trial is shown every k-th step so that it takes at most this many frames (the GIF
# stays small and quick to make; the first and the last step are always shown).
MAX_FRAMES_PER_TRIAL = 50


def _octagon_patches(ax: Any, azimuths: Sequence[float], widths: Sequence[float],
                     title: str) -> list[Any]:
    before = len(ax.patches)
    draw_octagon(ax, np.zeros(len(azimuths)), azimuths, widths)
    ax.set_xlim(-1.1, 1.1)
    ax.set_ylim(-1.1, 1.1)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(title, fontsize=8)
    return list(ax.patches[before:])


def _set_grey(patches: Sequence[Any], values: np.ndarray) -> None:
    for patch, value in zip(patches, np.clip(values, 0.0, 1.0), strict=True):
        grey = 1.0 - float(value)
        patch.set_facecolor((grey, grey, grey))


def animate_trials(
    path: str | Path,
    trials_by_side: Mapping[str, pd.DataFrame],
    scenario: Scenario | None,
    prototypes: np.ndarray,
    free_space: np.ndarray,
    field_azimuths_deg: Sequence[float],
    field_widths_deg: Sequence[float],
    title: str,
    body_radius: float,
    fps: int = 4,
    dpi: int = 72,
) -> int:
    """Write the trials of ``trials_by_side`` one after the other as a GIF (atomically);
    return the number of frames.

    ``trials_by_side[side]`` is a trial frame with the sensory columns of
    :func:`mcng.experiment.trials.run_trial`; ``prototypes[assembly]`` and ``free_space[assembly]``
    give the winning assembly's prototype and whether it codes free space.
    """
    figure = Figure(figsize=(7.2, 3.6), dpi=dpi, layout="constrained")
    # Every frame is saved through this canvas and its cached renderer (a bare Figure would
    # make a new canvas, and renderer, for each one).
    FigureCanvasAgg(figure)
    grid = figure.add_gridspec(2, 3, height_ratios=[1.3, 1.0], width_ratios=[1.6, 1.0, 1.0])
    arena = figure.add_subplot(grid[:, 0])
    seen_ax, proto_ax = figure.add_subplot(grid[0, 1]), figure.add_subplot(grid[0, 2])
    signal = figure.add_subplot(grid[1, 1:])
    draw_arena(arena, scenario)
    seen = _octagon_patches(seen_ax, field_azimuths_deg, field_widths_deg, "sensory vector")
    proto = _octagon_patches(proto_ax, field_azimuths_deg, field_widths_deg, "winning assembly")
    (trace,) = arena.plot([], [], color="tab:gray", linewidth=1.2)
    body = Circle((0.0, 0.0), body_radius, facecolor="none", edgecolor="black", linewidth=1.2)
    arena.add_patch(body)
    (bars,) = signal.plot([], [], marker="o", markersize=3, linewidth=1.0)
    signal.axhline(0.0, color="0.7", linewidth=0.6)
    signal.set_ylim(-1.25, 1.25)
    signal.set_ylabel("evaluation", fontsize=8)
    signal.tick_params(labelsize=7)
    label = figure.suptitle(title, fontsize=9)
    frames = [(side, k) for side, trial in trials_by_side.items()
              for k in _shown_steps(len(trial))]
    longest = max(len(trial) for trial in trials_by_side.values())
    signal.set_xlim(0, longest)

    def draw(index: int) -> None:
        side, k = frames[index]
        trial = trials_by_side[side]
        row = trial.iloc[k]
        colour = side_colour(side)
        trace.set_data(trial["x"].iloc[:k + 1], trial["y"].iloc[:k + 1])
        trace.set_color(colour)
        body.center = (float(row["x"]), float(row["y"]))
        body.set_edgecolor("crimson" if bool(row["collision"]) else "black")
        _set_grey(seen, trial[sensory_columns(trial)].iloc[k].to_numpy(float))
        assembly = int(row["assembly"])
        _set_grey(proto, prototypes[assembly])
        free = " (free space)" if free_space[assembly] else ""
        proto_ax.set_title(f"assembly {assembly}{free}", fontsize=8)
        moves = trial.iloc[1:k + 1]
        bars.set_data(moves["step"], moves["reward"])
        bars.set_color(colour)
        label.set_text(f"{title}: {side} start, step {int(row['step'])}"
                       + (" — collision" if bool(row["collision"]) else ""))

    # Laid out once, for the first frame, then without a layout engine (any engine would lay
    # the figure out again on every draw).
    draw(0)
    figure.draw_without_rendering()
    figure.set_layout_engine(None)
    moving = [trace, body, *seen, *proto, bars, proto_ax.title, label]
    return save_gif(path, _blitted_frames(figure, moving, draw, len(frames)), fps)


def _blitted_frames(figure: Figure, moving: Sequence[Any], draw: Callable[[int], None],
                    n_frames: int) -> Iterator[np.ndarray]:
    """Frame after frame as RGBA arrays: the still part of the figure is rendered once and
    each frame draws only the ``moving`` artists over a copy of it.

    A full redraw per frame spends most of its time on the unchanging arena, axes and tick
    labels (about a quarter of a second a frame at 72 dpi; blitting is several times quicker).
    The moving artists are drawn above the axes' spines rather than below them, the only
    difference to a full redraw.
    """
    canvas = figure.canvas
    for artist in moving:
        artist.set_animated(True)
    canvas.draw()  # every artist that is not animated
    still = canvas.copy_from_bbox(figure.bbox)
    for index in range(n_frames):
        draw(index)
        canvas.restore_region(still)
        for artist in moving:
            figure.draw_artist(artist)
        yield np.array(canvas.buffer_rgba())


def _shown_steps(n_rows: int) -> list[int]:
    stride = max(1, -(-n_rows // MAX_FRAMES_PER_TRIAL))
    shown = list(range(0, n_rows, stride))
    if shown[-1] != n_rows - 1:
        shown.append(n_rows - 1)
    return shown
