"""The paper's octagon glyph for an 8-D sensory vector (its Figure 2).

One triangle per receptive field, pointing from the centre in the field's direction (the
robot's front points up, its left to the left), its size coding the field's angular width and
its grey value the field's value: dark means a yellow obstacle fills the field, light means
free space.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Polygon


def octagon_triangles(
    field_azimuths_deg: Sequence[float],
    field_widths_deg: Sequence[float],
    center: tuple[float, float] = (0.0, 0.0),
    radius: float = 1.0,
) -> list[np.ndarray]:
    """Vertices (3, 2) of each field's triangle, in the order the fields are given.

    Each triangle spans one eighth of the circle around the field's azimuth (counterclockwise,
    0 = straight ahead); its radial extent is ``radius * sqrt(width / max width)`` (area
    proportional to width), at least 40 % of ``radius`` so the smallest field's grey stays
    visible.
    """
    azimuths = np.asarray(field_azimuths_deg, dtype=float)
    widths = np.asarray(field_widths_deg, dtype=float)
    if azimuths.shape != widths.shape or azimuths.ndim != 1:
        raise ValueError("field_azimuths_deg and field_widths_deg must be 1-D and of equal length")
    half_sector = np.pi / azimuths.size
    extents = np.maximum(np.sqrt(widths / widths.max()), 0.4) * radius
    triangles = []
    for azimuth, extent in zip(azimuths, extents, strict=True):
        mid = np.pi / 2 + np.deg2rad(azimuth)
        corners = [(center[0] + extent * np.cos(a), center[1] + extent * np.sin(a))
                   for a in (mid - half_sector, mid + half_sector)]
        triangles.append(np.array([center, *corners]))
    return triangles


def draw_octagon(
    ax: Axes,
    values: Sequence[float],
    field_azimuths_deg: Sequence[float],
    field_widths_deg: Sequence[float],
    center: tuple[float, float] = (0.0, 0.0),
    radius: float = 1.0,
    label: str | None = None,
) -> None:
    """Draw one sensory vector (values in [0, 1]) as the paper's octagon on ``ax``."""
    values = np.clip(np.asarray(values, dtype=float), 0.0, 1.0)
    triangles = octagon_triangles(field_azimuths_deg, field_widths_deg, center, radius)
    if values.shape != (len(triangles),):
        raise ValueError(f"expected {len(triangles)} values, got shape {values.shape}")
    for vertices, value in zip(triangles, values, strict=True):
        grey = 1.0 - value
        ax.add_patch(Polygon(vertices, closed=True, facecolor=(grey, grey, grey),
                             edgecolor="0.35", linewidth=0.4))
    if label is not None:
        ax.text(center[0], center[1] - 1.15 * radius, label, ha="center", va="top", fontsize=7)
