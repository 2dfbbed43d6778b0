"""Figures of the simulated world: the arena from above and the camera's processing chain.

:func:`draw_scenario` draws the arena on any axes (others draw trajectories on top of it);
:func:`figure_scenario` is the arena alone with its start poses and goal lines;
:func:`figure_camera_pipeline` shows, for one pose, the omnidirectional image, the panorama,
the blue-yellow map with the receptive fields outlined, and the sensory vector as the
paper's octagon.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import LinearSegmentedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon, Rectangle

from mcng.report.figures.octagon import draw_octagon
from mcng.world.camera import BY_YELLOW, OBSTACLE_RGB, CameraConfig, OmniCamera
from mcng.world.env import resolve_scenario
from mcng.world.scenario import Scenario

YELLOW = tuple(c / 255 for c in OBSTACLE_RGB)
EDGE = "0.35"
START_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple")
# Negative blue-yellow (yellow) shows yellow, zero white, positive blue.
BLUE_YELLOW_CMAP = LinearSegmentedColormap.from_list(
    "blue_yellow", [(0.85, 0.7, 0.0), (1.0, 1.0, 1.0), (0.1, 0.3, 0.9)])


def draw_scenario(ax: Axes, scenario: Scenario, starts: bool = True, goals: bool = True,
                  labels: bool = False) -> None:
    """Draw the arena from above: floor, walls, obstacles, and optionally starts and goals."""
    w, h = scenario.width, scenario.height
    ax.add_patch(Rectangle((0, 0), w, h, facecolor="white", edgecolor=YELLOW, linewidth=4,
                           zorder=0))
    for ob in scenario.obstacles:
        if ob.shape == "box":
            patch = Polygon(ob.polygon(), closed=True)
        else:
            patch = Circle(ob.center, ob.radius)
        patch.set(facecolor=YELLOW, edgecolor=EDGE, linewidth=0.6, zorder=1)
        ax.add_patch(patch)
        if labels:
            ax.text(*ob.center, f"{ob.name}\n{100 * ob.height:.0f} cm", ha="center",
                    va="center", fontsize=6, zorder=2)
    for i, (name, (x, y, heading)) in enumerate(scenario.starts.items()):
        colour = START_COLOURS[i % len(START_COLOURS)]
        if goals and name in scenario.goals:
            ax.axvline(scenario.goals[name], color=colour, linestyle="--", linewidth=0.8,
                       zorder=1)
        if starts:
            ax.annotate("", xy=(x + 0.06 * math.cos(heading), y + 0.06 * math.sin(heading)),
                        xytext=(x, y), zorder=3,
                        arrowprops={"arrowstyle": "-|>", "color": colour, "linewidth": 1.5})
            ax.text(x, y - 0.035, name, color=colour, ha="center", va="top", fontsize=7)
    ax.set_xlim(-0.02, w + 0.02)
    ax.set_ylim(-0.02, h + 0.02)
    ax.set_aspect("equal")


def figure_scenario(scenario: Scenario | str | None = None) -> Figure:
    """The arena from above with obstacle names and heights, start poses and goal lines."""
    scenario = resolve_scenario(scenario)
    figure = Figure(figsize=(6.0, 6.0 * scenario.height / scenario.width + 0.6),
                    layout="constrained")
    ax = figure.subplots()
    draw_scenario(ax, scenario, labels=True)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"scenario '{scenario.name}': starts (arrows) and goal lines (dashed)",
                 fontsize=9)
    return figure


def figure_camera_pipeline(
    pose: Sequence[float],
    scenario: Scenario | str | None = None,
    camera: CameraConfig | Mapping[str, Any] | None = None,
    seed: int = 0,
) -> Figure:
    """The processing chain at ``pose``: image, panorama, blue-yellow map, octagon."""
    scenario = resolve_scenario(scenario)
    cam = OmniCamera(scenario, camera)
    values, images = cam.observe(np.asarray(pose, dtype=float), np.random.default_rng(seed),
                                 return_images=True)
    figure = Figure(figsize=(10.0, 5.6), layout="constrained")
    grid = figure.add_gridspec(3, 3, width_ratios=[1.0, 2.4, 1.0])
    _show_omni(figure.add_subplot(grid[:, 0]), images["omni"])
    _show_panorama(figure.add_subplot(grid[0, 1]), images["panorama"], cam)
    _show_blue_yellow(figure.add_subplot(grid[1:, 1]), images["blue_yellow"], cam, values)
    _show_octagon(figure.add_subplot(grid[:, 2]), values, cam)
    x, y, heading = pose
    figure.suptitle(f"camera at x = {x:.2f} m, y = {y:.2f} m, heading "
                    f"{math.degrees(heading):.0f}°", fontsize=10)
    return figure


def _show_omni(ax: Axes, image: np.ndarray) -> None:
    ax.imshow(image, interpolation="nearest")
    ax.set(xticks=[], yticks=[], title="omnidirectional image\n(front up, left left)")


def _azimuth_ticks(ax: Axes, cam: OmniCamera) -> None:
    n = cam.config.n_azimuth
    ticks = [-180, -90, 0, 90, 180]
    # Column j spans azimuths 180 - 360 j / n down to 180 - 360 (j + 1) / n.
    ax.set_xticks([(180 - a) / 360 * n - 0.5 for a in ticks], [f"{a}°" for a in ticks])


def _show_panorama(ax: Axes, panorama: np.ndarray, cam: OmniCamera) -> None:
    ax.imshow(panorama, aspect="auto", interpolation="nearest")
    _azimuth_ticks(ax, cam)
    ax.set(yticks=[], title="panorama (polar transformation; rows = elevation)")


def _show_blue_yellow(ax: Axes, blue_yellow: np.ndarray, cam: OmniCamera,
                      values: np.ndarray) -> None:
    limit = abs(BY_YELLOW) * 1.2
    ax.imshow(blue_yellow, aspect="auto", cmap=BLUE_YELLOW_CMAP, vmin=-limit, vmax=limit,
              interpolation="nearest")
    rows = blue_yellow.shape[0]
    for k, ranges in enumerate(cam.field_columns()):
        for start, stop in ranges:
            ax.add_patch(Rectangle((start - 0.5, -0.5), stop - start, rows, fill=False,
                                   edgecolor="black", linewidth=0.9))
        start, stop = ranges[0]
        # Narrow neighbouring fields get their labels on alternating rows.
        ax.text((start + stop) / 2 - 0.5, 1.0 + 1.6 * (k % 2), str(k), ha="center",
                va="center", fontsize=7)
    _azimuth_ticks(ax, cam)
    ax.set(yticks=[], title="blue-yellow map B − (R+G)/2 with the 8 receptive fields")


def _show_octagon(ax: Axes, values: np.ndarray, cam: OmniCamera) -> None:
    draw_octagon(ax, values, cam.config.field_azimuths_deg, cam.config.field_widths_deg)
    listing = "\n".join(f"{k}: {v:.2f}" for k, v in enumerate(values))
    ax.text(1.25, 0.0, listing, ha="left", va="center", fontsize=7, family="monospace")
    ax.set(xlim=(-1.1, 2.0), ylim=(-1.2, 1.2), aspect="equal", xticks=[], yticks=[],
           title="sensory vector\n(dark = yellow)")
