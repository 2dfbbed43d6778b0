"""The straightforward camera, kept as the reference the optimised one must equal bit for bit.

Every pixel of the image is rendered with NumPy (no numba, no pixel subset), the noise is
drawn with ``rng.integers``, both opponent maps are computed and the fields are the
column means of the blue-yellow map — the pipeline as the paper describes it.  It reuses
only the camera's per-camera tables (pixel azimuths and elevations, polar maps, field
weights, noise table), which the optimised path reads too.
"""

from __future__ import annotations

import cv2
import numpy as np

from mcng.world.camera import (
    BACKGROUND_RGB,
    BY_YELLOW,
    FLOOR_RGB,
    OBSTACLE_RGB,
    OPPONENT_MATRIX,
    OUTSIDE_RGB,
    OmniCamera,
)


def reference_image(cam: OmniCamera, pose, rng: np.random.Generator | None) -> np.ndarray:
    """The whole RGB image at ``pose``, with the noise and lighting drawn from ``rng``."""
    cfg = cam.config
    dist, heights = cam.caster.cast(pose)
    gain, noise = 1.0, None
    if rng is not None:
        if cfg.lighting_jitter > 0:
            gain = 1.0 + cfg.lighting_jitter * (2.0 * rng.random() - 1.0)
        if cfg.noise_std > 0:
            size = cfg.image_size ** 2 * 3
            noise = cam._noise_table[rng.integers(0, 2 ** 16, size=size, dtype=np.uint16)]
    az, tan_el = cam._az_idx, cam._tan_el
    inside = az >= 0
    d = dist[np.where(inside, az, 0)]
    seen = np.isfinite(d) & (d > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        lo = np.where(seen, -cfg.height / d, np.inf)
        hi = np.where(seen, (heights[np.where(inside, az, 0)] - cfg.height) / d, -np.inf)
    shape = inside & (lo <= tan_el) & (tan_el <= hi)
    palette = np.array([OUTSIDE_RGB, FLOOR_RGB, BACKGROUND_RGB, OBSTACLE_RGB], dtype=float)
    cls = np.where(~inside, 0, np.where(shape, 3, np.where(tan_el < 0.0, 1, 2)))
    values = palette[cls] * gain
    if noise is not None:
        values = values + noise.reshape(-1, 3)
    pixels = np.minimum(np.maximum(values + 0.5, 0.0), 255.0).astype(np.uint8)
    return pixels.reshape(cfg.image_size, cfg.image_size, 3)


def reference_observe(cam: OmniCamera, pose, rng: np.random.Generator | None) -> np.ndarray:
    """The sensory vector: image, ``cv2.remap``, ``cv2.transform``, receptive-field means."""
    panorama = cv2.remap(reference_image(cam, pose, rng), cam._map_x, cam._map_y,
                         cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    maps = cv2.transform(panorama.astype(np.float32), OPPONENT_MATRIX)
    column_means = maps[..., 0].mean(axis=0, dtype=np.float64)
    values = (cam.weights @ column_means) / BY_YELLOW
    return (np.clip(values, 0.0, 1.0) + 0.0).astype(np.float32)
