"""The octagon glyph: one sector per field, in the field's direction, sized by its width."""

import numpy as np

from mcng.report.figures.octagon import octagon_triangles

AZIMUTHS = [22.5, 7.5, -7.5, -22.5, -67.5, -142.5, 142.5, 67.5]
WIDTHS = [15, 15, 15, 15, 75, 75, 75, 75]


def direction_deg(triangle):
    """Direction of a triangle's outer edge midpoint, counterclockwise from 'up' (the front)."""
    x, y = triangle[1:].mean(axis=0) - triangle[0]
    return np.degrees(np.arctan2(-x, y))


def test_each_field_gets_its_own_sector_on_its_side():
    triangles = octagon_triangles(AZIMUTHS, WIDTHS)
    directions = np.array([direction_deg(t) for t in triangles])
    np.testing.assert_allclose(np.sort(directions), np.arange(-157.5, 180, 45))
    assert np.all(np.sign(directions) == np.sign(AZIMUTHS))  # left stays left
    front = np.abs(directions) < 90
    np.testing.assert_array_equal(front, np.abs(AZIMUTHS) < 30)


def test_triangle_size_follows_the_field_width():
    triangles = octagon_triangles(AZIMUTHS, WIDTHS, radius=2.0)
    extents = [np.linalg.norm(t[1] - t[0]) for t in triangles]
    np.testing.assert_allclose(extents[:4], 2.0 * np.sqrt(15 / 75))
    np.testing.assert_allclose(extents[4:], 2.0)
