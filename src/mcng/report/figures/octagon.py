"""The paper's octagon glyph for an 8-D sensory vector (its Figure 2).

One triangle per receptive field, in the field's direction (the robot's front points up, its
left to the left), its size coding the field's angular width and its grey value the field's
value: dark means a yellow obstacle fills the field, light means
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

    The fields, ordered by azimuth (counterclockwise, 0 = straight ahead), take the octagon's
    sectors in the same order, with the robot's front between the two middle ones, so that
    each field keeps its side (front, left, back, right) while every triangle has its own
    sector.  A triangle's radial extent is ``radius * sqrt(width / max width)`` (area
    proportional to width), at least 40 % of ``radius`` so the smallest field's grey stays
    visible.
    """
    azimuths = np.asarray(field_azimuths_deg, dtype=float)
    widths = np.asarray(field_widths_deg, dtype=float)
    if azimuths.shape != widths.shape or azimuths.ndim != 1:
        raise ValueError("field_azimuths_deg and field_widths_deg must be 1-D and of equal length")
    n_fields = azimuths.size
    sector = 2.0 * np.pi / n_fields
    # Rank of each field by azimuth in (-180, 180]: rank 0 is the back-right-most field.
    ranks = np.empty(n_fields, dtype=int)
    ranks[np.argsort(np.mod(azimuths + 180.0, 360.0), kind="stable")] = np.arange(n_fields)
    extents = np.maximum(np.sqrt(widths / widths.max()), 0.4) * radius
    triangles = []
    for rank, extent in zip(ranks, extents, strict=True):
        # Sector centres run counterclockwise from the back; +pi/2 puts the front up.
        mid = np.pi / 2 - np.pi + sector * (rank + 0.5)
        corners = [(center[0] + extent * np.cos(a), center[1] + extent * np.sin(a))
                   for a in (mid - sector / 2, mid + sector / 2)]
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
