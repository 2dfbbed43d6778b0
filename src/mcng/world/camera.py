"""The omnidirectional camera: rendered RGB image → panorama → opponent colours → 8 fields.

Geometry of the (simulated) catadioptric camera.  The camera sits ``height`` above the floor
on the robot's centre, looking at a convex mirror.  In the square RGB image the robot's front
is up and its left is to the left (counterclockwise azimuth runs counterclockwise in the
image); the distance of a pixel from the image centre maps linearly to elevation, from
``elevation_min_deg`` at the centre (the floor close around the robot) to
``elevation_max_deg`` at the mirror's rim.  A pixel at relative azimuth a and elevation e
shows a yellow obstacle when the horizontal ray at a meets a wall or obstacle at distance
d ≤ ``max_range`` and the viewing ray is then between the floor and the shape's top::

    −H / d  ≤  tan e  ≤  (h − H) / d        (H camera height, h the shape's height)

otherwise the white floor (tan e < 0) or the bright room above (tan e ≥ 0).  A nearer
obstacle therefore covers more of the radius: it "appears taller".  Only the nearest shape
per azimuth is seen; a taller one behind it stays hidden even where it would rise above.

Per frame, the image gets a lighting gain drawn uniformly from 1 ± ``lighting_jitter`` and
Gaussian pixel noise of ``noise_std`` (0..255 scale), both from the caller's
``numpy.random.Generator``.  The noise is drawn by inverse-transform sampling from a 16-bit
table of the normal quantile function: ten times cheaper than NumPy's normal sampler for
the 27 648 values of a frame, and indistinguishable once the pixel is rounded to uint8
(the table truncates the tails at ±4.4 σ).

Processing, as in the paper: polar transformation into a panorama (``cv2.remap`` with maps
precomputed once per camera; rows = elevation from the top, columns = azimuth from +180° on
the left, through 0° (ahead) in the middle, to −180° on the right), the opponent colour
transform with ``cv2.transform`` (intensity (R+G+B)/3, blue–yellow B − (R+G)/2), and the
receptive fields: field k averages the blue–yellow map over all rows and the columns of its
azimuth range (boundary columns weighted by their overlap).  The sensory value is
``clip(−mean(BY) / BY_YELLOW, 0, 1)``: 0 for white or grey, 1 when the obstacle colour fills
the field at nominal lighting.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar, NamedTuple

import cv2
import numpy as np
from numba import njit
from scipy.special import ndtri

from mcng.world.config_sections import ConfigSection, config_from_dict
from mcng.world.raycast import RayCaster, _cast_fan
from mcng.world.scenario import Scenario

# Colours (RGB, 0..255) of the rendered world.  Greys have no blue-yellow component.
OUTSIDE_RGB = (0, 0, 0)          # outside the mirror
FLOOR_RGB = (215, 215, 215)      # white floor
BACKGROUND_RGB = (240, 240, 240)  # the bright room above the walls
OBSTACLE_RGB = (230, 210, 40)    # yellow walls and obstacles
# Blue-yellow value of the obstacle colour: B - (R + G) / 2 = -180.
BY_YELLOW = OBSTACLE_RGB[2] - (OBSTACLE_RGB[0] + OBSTACLE_RGB[1]) / 2.0

# Opponent colour transform of an RGB pixel: (blue-yellow, intensity).
OPPONENT_MATRIX = np.array([[-0.5, -0.5, 1.0], [1 / 3, 1 / 3, 1 / 3]], dtype=np.float32)

_BLUE_YELLOW_ROW = OPPONENT_MATRIX[:1].copy()
_NOISE_TABLE_BITS = 16


def uniform_uint16(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` uniform 16-bit values: the generator's raw 64-bit outputs, four values each.

    ``random_raw`` makes them at half the cost of ``rng.integers(0, 1 << 16, n,
    dtype=np.uint16)``, and they are the values that call draws, leaving the generator in the
    same state, whenever no half of an output is pending from an earlier 32-bit draw and
    ``n`` fills whole outputs with 32-bit halves (a frame's 3 x image_size^2 draws do, for
    the even image sizes the config allows).
    """
    words = rng.bit_generator.random_raw(-(-n // 4))
    return words.astype("<u8", copy=False).view("<u2")[:n]


@dataclass(frozen=True)
class ReceptiveField:
    """A receptive field: centre azimuth (degrees, counterclockwise, 0 = ahead) and width."""

    azimuth_deg: float
    width_deg: float


DEFAULT_RECEPTIVE_FIELDS = (
    ReceptiveField(22.5, 15.0), ReceptiveField(7.5, 15.0),
    ReceptiveField(-7.5, 15.0), ReceptiveField(-22.5, 15.0),
    ReceptiveField(-67.5, 75.0), ReceptiveField(-142.5, 75.0),
    ReceptiveField(142.5, 75.0), ReceptiveField(67.5, 75.0),
)

# The smallest image side, panorama width and panorama height the camera accepts: the same
# minimums as the config schema (tests/unit/test_defaults.py holds the two together).
MIN_SIZES = {"image_size": 16, "n_azimuth": 16, "n_radius": 4}


@dataclass(frozen=True)
class CameraConfig(ConfigSection):
    """The ``camera:`` section of the config (see ``config/config.yaml`` for the meanings)."""

    SECTION: ClassVar[str] = "camera"

    image_size: int = 96
    n_azimuth: int = 180
    n_radius: int = 24
    height: float = 0.05
    elevation_min_deg: float = -35.0
    elevation_max_deg: float = 25.0
    max_range: float = 0.6
    noise_std: float = 4.0
    lighting_jitter: float = 0.15
    receptive_fields: tuple[ReceptiveField, ...] = field(default=DEFAULT_RECEPTIVE_FIELDS)

    def __post_init__(self) -> None:
        fields_ = tuple(_receptive_field(rf, i) for i, rf in enumerate(self.receptive_fields))
        object.__setattr__(self, "receptive_fields", fields_)
        for name, least in MIN_SIZES.items():
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                raise ValueError(f"camera.{name}: expected an integer >= {least}, got {value!r}")
        if not -90.0 < self.elevation_min_deg < self.elevation_max_deg < 90.0:
            raise ValueError("camera.elevation_min_deg: must be below camera.elevation_max_deg, "
                             f"both within (-90, 90); got {self.elevation_min_deg}, "
                             f"{self.elevation_max_deg}")
        for name in ("height", "max_range"):
            if not 0 < getattr(self, name) < math.inf:
                raise ValueError(f"camera.{name}: expected a positive finite number, "
                                 f"got {getattr(self, name)!r}")
        if not 0 <= self.noise_std < math.inf or not 0 <= self.lighting_jitter < 1:
            raise ValueError("camera: need noise_std >= 0 and 0 <= lighting_jitter < 1")
        if not fields_:
            raise ValueError("camera.receptive_fields: need at least one field")

    def to_dict(self) -> dict[str, Any]:
        """The config section, receptive fields as a list of dicts."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["receptive_fields"] = [{"azimuth_deg": rf.azimuth_deg, "width_deg": rf.width_deg}
                                   for rf in self.receptive_fields]
        return out

    @property
    def field_azimuths_deg(self) -> list[float]:
        """Centre azimuths of the receptive fields (degrees)."""
        return [rf.azimuth_deg for rf in self.receptive_fields]

    @property
    def field_widths_deg(self) -> list[float]:
        """Widths of the receptive fields (degrees)."""
        return [rf.width_deg for rf in self.receptive_fields]


def _receptive_field(value: Any, i: int) -> ReceptiveField:
    if isinstance(value, ReceptiveField):
        rf = value
    elif isinstance(value, Mapping):
        unknown = sorted(set(value) - {"azimuth_deg", "width_deg"})
        missing = sorted({"azimuth_deg", "width_deg"} - set(value))
        if unknown or missing:
            raise ValueError(f"camera.receptive_fields[{i}]: "
                             + (f"unknown key {unknown[0]!r}" if unknown
                                else f"missing key {missing[0]!r}"))
        rf = ReceptiveField(float(value["azimuth_deg"]), float(value["width_deg"]))
    else:
        raise ValueError(f"camera.receptive_fields[{i}]: expected a mapping, got {value!r}")
    if not 0 < rf.width_deg < 360:
        raise ValueError(f"camera.receptive_fields[{i}]: width_deg must be in (0, 360)")
    return rf


def column_azimuths(n_azimuth: int) -> np.ndarray:
    """Centre azimuth (radians, relative to the heading) of each panorama column."""
    return math.pi - (np.arange(n_azimuth) + 0.5) * (2.0 * math.pi / n_azimuth)


def field_weights(config: CameraConfig) -> np.ndarray:
    """(n_fields, n_azimuth) weights, rows summing to 1: each column's overlap with the field."""
    width = 360.0 / config.n_azimuth
    centres = np.rad2deg(column_azimuths(config.n_azimuth))
    weights = np.zeros((len(config.receptive_fields), config.n_azimuth))
    for k, rf in enumerate(config.receptive_fields):
        offset = (centres - rf.azimuth_deg + 180.0) % 360.0 - 180.0
        lo = np.maximum(offset - width / 2, -rf.width_deg / 2)
        hi = np.minimum(offset + width / 2, rf.width_deg / 2)
        weights[k] = np.clip(hi - lo, 0.0, None)
    return weights / weights.sum(axis=1, keepdims=True)


class _PixelSet(NamedTuple):
    """Pixels to render, as the kernel reads them: per pixel its ray (−1: outside the mirror),
    elevation tangent, offset in the image of ``channels`` channels (3 or 4) and offset among
    the RGB image's noise draws."""

    rays: np.ndarray
    tans: np.ndarray
    offsets: np.ndarray
    noise_offsets: np.ndarray

    @classmethod
    def of(cls, indices: np.ndarray, az_idx: np.ndarray, tan_el: np.ndarray,
           channels: int = 3) -> _PixelSet:
        noise_offsets = (3 * indices).astype(np.int64)
        offsets = noise_offsets if channels == 3 else (channels * indices).astype(np.int64)
        return cls(np.ascontiguousarray(az_idx[indices]),
                   np.ascontiguousarray(tan_el[indices]), offsets, noise_offsets)


class _Shading(NamedTuple):
    """What colours a pixel, fixed per camera: the colours of outside the mirror, the floor and
    the room (``palette``, 3 x RGB), per ray the colour of the shape it hit (``ray_rgb``), the
    camera's height, the noise table, and scratch for a frame's noise (three per pixel)."""

    palette: np.ndarray
    ray_rgb: np.ndarray
    camera_height: float
    noise_table: np.ndarray
    noise: np.ndarray


@njit(cache=True)
def _render(pixels, dist, heights, shading, gain, noise_draws, out):  # pragma: no cover
    """Render ``pixels`` (a :class:`_PixelSet`) into ``out`` (flat RGB or RGBA); the others
    stay as they are.

    Pixel ``k`` is seen along ray ``pixels.rays[k]`` at elevation tangent ``pixels.tans[k]``,
    the ray's hit at ``dist`` with height ``heights``; its R, G, B are the ``shading``'s colours
    times ``gain``, stored at ``out[pixels.offsets[k]:+3]``.  Its noise is
    ``noise_table[noise_draws[pixels.noise_offsets[k] + channel]]`` (the draws of the whole RGB
    image, whatever the layout of ``out``); no draws, no noise.
    """
    rays, tans, offsets, noise_offsets = pixels
    palette, ray_rgb, cam_height, noise_table, noise = shading
    n_rays = dist.size
    lo = np.empty(n_rays)
    hi = np.empty(n_rays)
    for a in range(n_rays):
        if np.isfinite(dist[a]) and dist[a] > 0.0:
            lo[a] = -cam_height / dist[a]
            hi[a] = (heights[a] - cam_height) / dist[a]
        else:  # nothing in range (or touching): never yellow
            lo[a] = np.inf
            hi[a] = -np.inf
    # The colours at this frame's lighting, once per frame rather than per pixel (the same
    # products, so the same values): outside, floor, room, then each ray's shape.
    base = np.empty((3, 3))
    for c in range(3):
        for ch in range(3):
            base[c, ch] = palette[c, ch] * gain
    shade = np.empty((n_rays, 3))
    for a in range(n_rays):
        for ch in range(3):
            shade[a, ch] = ray_rgb[a, ch] * gain
    with_noise = noise_draws.size > 0
    if with_noise:
        # The table lookups apart from the rendering: each is independent of the others, so
        # in a loop of their own they overlap in memory (the table is 512 kB), where below
        # they would wait on each pixel's colour.
        for k in range(rays.size):
            n = noise_offsets[k]
            noise[3 * k] = noise_table[noise_draws[n]]
            noise[3 * k + 1] = noise_table[noise_draws[n + 1]]
            noise[3 * k + 2] = noise_table[noise_draws[n + 2]]
    for k in range(rays.size):
        a = rays[k]
        # Scalars, not row views: a row view per pixel is slower.
        if a < 0:
            c = 0
        else:
            t = tans[k]
            if lo[a] <= t <= hi[a]:
                c = -1  # the shape this ray hit, in its colour
            elif t < 0.0:
                c = 1
            else:
                c = 2
        if c < 0:
            r, g, b = shade[a, 0], shade[a, 1], shade[a, 2]
        else:
            r, g, b = base[c, 0], base[c, 1], base[c, 2]
        q = offsets[k]
        if with_noise:
            r += noise[3 * k]
            g += noise[3 * k + 1]
            b += noise[3 * k + 2]
        out[q] = np.uint8(min(max(r + 0.5, 0.0), 255.0))
        out[q + 1] = np.uint8(min(max(g + 0.5, 0.0), 255.0))
        out[q + 2] = np.uint8(min(max(b + 0.5, 0.0), 255.0))


@njit(cache=True)
def _cast_and_render(x, y, heading, geometry, fan, pixels, shading, gain, noise_draws, out
                     ):  # pragma: no cover - compiled
    """The ray cast of :mod:`mcng.world.raycast` and :func:`_render` in one compiled call."""
    _cast_fan(x, y, heading, geometry, fan)
    _render(pixels, fan.dist, fan.height, shading, gain, noise_draws, out)


@njit(cache=True)
def _column_means(blue_yellow, out):  # pragma: no cover - compiled
    """``blue_yellow.mean(axis=0, dtype=float64)`` into ``out``, bit for bit.

    NumPy reduces over the outer axis row by row in float64 and then divides by the count;
    so does this loop (tested over many maps).
    """
    n_rows, n_cols = blue_yellow.shape
    for j in range(n_cols):
        out[j] = 0.0
    for i in range(n_rows):
        for j in range(n_cols):
            out[j] += np.float64(blue_yellow[i, j])
    for j in range(n_cols):
        out[j] = out[j] / n_rows


@njit(cache=True)
def _sensory_values(weighted_by):  # pragma: no cover - compiled
    """``clip(weighted_by / BY_YELLOW, 0, 1)`` as float32; grey's −0.0 becomes 0.0."""
    out = np.empty(weighted_by.size, dtype=np.float32)
    for k in range(weighted_by.size):
        value = min(max(weighted_by[k] / BY_YELLOW, 0.0), 1.0) + 0.0
        out[k] = np.float32(value)
    return out


class OmniCamera:
    """Renders and processes the omnidirectional view from a pose in a scenario.

    Everything that depends only on the camera (pixel azimuths and elevations, the polar
    maps, the receptive-field weights, the noise table) is computed once here.
    """

    def __init__(self, scenario: Scenario, config: CameraConfig | Mapping[str, Any] | None = None):
        self.scenario = scenario
        self.config = cfg = config_from_dict(CameraConfig, config, "camera")
        self.azimuths = column_azimuths(cfg.n_azimuth)
        self.caster = RayCaster(scenario, self.azimuths, cfg.max_range)
        self.weights = field_weights(cfg)
        size = cfg.image_size
        # One pixel of rim at the top elevation keeps the bilinear unwrap inside the mirror.
        self._rim = size / 2.0 - 1.0
        self._az_idx, self._tan_el = self._pixel_tables()
        self._map_x, self._map_y = self._polar_maps()
        self._unwrapped_pixels = self._pixels_read_by_unwrap()
        self._all = _PixelSet.of(np.arange(size * size), self._az_idx, self._tan_el)
        # The fast path renders into an RGBA image whose alpha stays 0: OpenCV's remap of four
        # channels is faster than of three, and dropping the fourth with cvtColor costs less
        # than that saves; the R, G and B are the same bit for bit.
        self._unwrapped = _PixelSet.of(self._unwrapped_pixels, self._az_idx, self._tan_el,
                                       channels=4)
        self._noise_table = (ndtri((np.arange(2 ** _NOISE_TABLE_BITS) + 0.5)
                                   / 2 ** _NOISE_TABLE_BITS) * cfg.noise_std)
        self._no_noise = np.empty(0, dtype=np.uint16)
        self._image = np.empty((size, size, 3), dtype=np.uint8)
        # Outside the mirror, floor, room; then per ray the colour of the shape that ray hit
        # (one colour for every shape; a per-shape colour table would fill it from the ray
        # caster's hit).  The noise scratch holds three values per pixel rendered.
        self._shading = _Shading(
            palette=np.array([OUTSIDE_RGB, FLOOR_RGB, BACKGROUND_RGB], dtype=np.float64),
            ray_rgb=np.tile(np.array(OBSTACLE_RGB, dtype=np.float64), (cfg.n_azimuth, 1)),
            camera_height=float(cfg.height), noise_table=self._noise_table,
            noise=np.empty(self._image.size))
        # The fast path's buffers, written at every observation instead of allocated.
        self._image_rgba = np.zeros((size, size, 4), dtype=np.uint8)
        self._panorama_rgba = np.empty((cfg.n_radius, cfg.n_azimuth, 4), dtype=np.uint8)
        self._panorama = np.empty((cfg.n_radius, cfg.n_azimuth, 3), dtype=np.uint8)
        self._panorama_f32 = np.empty(self._panorama.shape, dtype=np.float32)
        self._blue_yellow_map = np.empty((cfg.n_radius, cfg.n_azimuth), dtype=np.float32)
        self._column_means = np.empty(cfg.n_azimuth)
        self._weighted = np.empty(len(cfg.receptive_fields))

    @property
    def mirror_radius(self) -> float:
        """Image radius (pixels) of the top elevation; elevation is linear in radius up to it."""
        return self._rim

    # --- precomputed tables ------------------------------------------------------------------

    def _elevation_of_radius(self, rho: np.ndarray) -> np.ndarray:
        cfg = self.config
        lo, hi = math.radians(cfg.elevation_min_deg), math.radians(cfg.elevation_max_deg)
        return lo + np.clip(rho / self._rim, 0.0, 1.0) * (hi - lo)

    def _pixel_tables(self) -> tuple[np.ndarray, np.ndarray]:
        size, n_az = self.config.image_size, self.config.n_azimuth
        centre = (size - 1) / 2.0
        rows, cols = np.mgrid[0:size, 0:size].astype(np.float64)
        dx, dy = cols - centre, centre - rows
        rho = np.hypot(dx, dy)
        azimuth = np.arctan2(-dx, dy)  # 0 = up = ahead, +90 deg = image left = robot's left
        az_idx = np.floor((math.pi - azimuth) / (2 * math.pi) * n_az).astype(np.int32) % n_az
        az_idx[rho > size / 2.0] = -1
        return az_idx.ravel(), np.tan(self._elevation_of_radius(rho)).ravel()

    def _polar_maps(self) -> tuple[np.ndarray, np.ndarray]:
        cfg = self.config
        lo, hi = cfg.elevation_min_deg, cfg.elevation_max_deg
        elevations = hi - (np.arange(cfg.n_radius) + 0.5) / cfg.n_radius * (hi - lo)
        rho = (elevations - lo) / (hi - lo) * self._rim
        centre = (cfg.image_size - 1) / 2.0
        map_x = centre - rho[:, None] * np.sin(self.azimuths)[None, :]
        map_y = centre - rho[:, None] * np.cos(self.azimuths)[None, :]
        return map_x.astype(np.float32), map_y.astype(np.float32)

    def _pixels_read_by_unwrap(self) -> np.ndarray:
        """Flat indices of every pixel the bilinear unwrap can read (a safe superset).

        ``cv2.remap`` reads the 2 x 2 pixels from (ix, iy) on, where ix is the map's x
        rounded to 1/32 pixel and then floored (so floor(x) or floor(x) + 1), clamped at
        the border; the 3 x 3 block from (floor(x), floor(y)) covers that.
        Observations render only these; the rest of the image does not reach the fields.
        """
        size = self.config.image_size
        ix = np.floor(self._map_x).astype(np.int64).ravel()
        iy = np.floor(self._map_y).astype(np.int64).ravel()
        needed = np.zeros((size, size), dtype=bool)
        for oy in range(3):
            for ox in range(3):
                needed[np.clip(iy + oy, 0, size - 1), np.clip(ix + ox, 0, size - 1)] = True
        return np.flatnonzero(needed.ravel()).astype(np.int32)

    # --- per frame ---------------------------------------------------------------------------

    def render(self, pose: np.ndarray | tuple[float, float, float],
               rng: np.random.Generator | None = None) -> np.ndarray:
        """The RGB omnidirectional image (image_size, image_size, 3) uint8 at ``pose``.

        Without ``rng`` the image is noise-free at nominal lighting.  The returned array is
        reused by the next call; copy it to keep it.
        """
        return self._draw(pose, rng, self._all, self._image)

    def _draw(self, pose: np.ndarray | tuple[float, float, float],
              rng: np.random.Generator | None, pixels: _PixelSet, image: np.ndarray
              ) -> np.ndarray:
        """Render ``pixels`` into ``image`` (the layout ``pixels`` is for); the random draws
        are those of the whole RGB image."""
        cfg = self.config
        x, y, heading = pose
        gain, noise_draws = 1.0, self._no_noise
        if rng is not None:
            if cfg.lighting_jitter > 0:
                gain = 1.0 + cfg.lighting_jitter * (2.0 * rng.random() - 1.0)
            if cfg.noise_std > 0:
                noise_draws = uniform_uint16(rng, self._image.size)
        out = image.reshape(-1)
        caster = self.caster
        if isinstance(caster, RayCaster):  # cast and render in one compiled call
            _cast_and_render(float(x), float(y), float(heading), caster.geometry, caster.fan,
                             pixels, self._shading, gain, noise_draws, out)
        else:  # another caster (the pymunk baseline of bench_frames.py)
            dist, heights = caster.cast(pose)
            _render(pixels, dist, heights, self._shading, gain, noise_draws, out)
        return image

    def unwrap(self, image: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Polar transformation: the panorama (n_radius, n_azimuth, 3) uint8, into ``out``
        when it is of that shape and type (OpenCV allocates otherwise: use the result)."""
        return cv2.remap(image, self._map_x, self._map_y, cv2.INTER_LINEAR, dst=out,
                         borderMode=cv2.BORDER_REPLICATE)

    @staticmethod
    def opponent(panorama: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Blue-yellow and intensity maps (float32, 0..255 scale) of an RGB panorama."""
        maps = cv2.transform(panorama.astype(np.float32), OPPONENT_MATRIX)
        return maps[..., 0], maps[..., 1]

    @staticmethod
    def _blue_yellow(panorama: np.ndarray, as_float: np.ndarray | None = None,
                     out: np.ndarray | None = None) -> np.ndarray:
        """The blue-yellow map alone, equal to ``opponent(panorama)[0]`` bit for bit; the
        panorama's float32 copy into ``as_float`` and the map into ``out`` when given.

        B - (R + G) / 2 of integers 0..255 is a multiple of 0.5 below 2^9, exact in float32
        whatever the order of the operations.
        """
        if as_float is None:
            as_float = panorama.astype(np.float32)
        else:
            np.copyto(as_float, panorama)
        return cv2.transform(as_float, _BLUE_YELLOW_ROW, dst=out)

    def fields(self, blue_yellow: np.ndarray) -> np.ndarray:
        """The sensory vector (n_fields,) float32 in [0, 1] from a blue-yellow map.

        ``clip(weights @ blue_yellow.mean(axis=0) / BY_YELLOW, 0, 1)``: compiled around the
        one matrix product, which stays NumPy's (BLAS), so the values are those of the
        straightforward expression bit for bit.
        """
        # C-contiguous, as the camera's own maps are: one compiled form serves every call.
        _column_means(np.ascontiguousarray(blue_yellow), self._column_means)
        np.matmul(self.weights, self._column_means, out=self._weighted)
        return _sensory_values(self._weighted)

    def observe(self, pose: np.ndarray | tuple[float, float, float],
                rng: np.random.Generator | None = None, return_images: bool = False
                ) -> np.ndarray | tuple[np.ndarray, dict[str, np.ndarray]]:
        """Sensory vector at ``pose``; with ``return_images`` also the intermediate images.

        The images are ``omni`` (RGB), ``panorama`` (RGB), ``blue_yellow`` and
        ``intensity`` (float32).
        """
        if not return_images:  # the fast path: only what reaches the fields, into buffers
            image = self._draw(pose, rng, self._unwrapped, self._image_rgba)
            panorama = cv2.cvtColor(self.unwrap(image, self._panorama_rgba), cv2.COLOR_RGBA2RGB,
                                    dst=self._panorama)
            blue_yellow = self._blue_yellow(panorama, self._panorama_f32,
                                            self._blue_yellow_map)
            return self.fields(blue_yellow)
        image = self.render(pose, rng)
        panorama = self.unwrap(image)
        blue_yellow, intensity = self.opponent(panorama)
        values = self.fields(blue_yellow)
        return values, {"omni": image.copy(), "panorama": panorama,
                        "blue_yellow": blue_yellow, "intensity": intensity}

    def field_columns(self) -> list[list[tuple[int, int]]]:
        """Per field, the column ranges [start, stop) it covers (two if it wraps around)."""
        out = []
        for row in self.weights:
            cols = np.flatnonzero(row > 0)
            breaks = np.flatnonzero(np.diff(cols) > 1)
            starts = np.r_[cols[0], cols[breaks + 1]]
            stops = np.r_[cols[breaks], cols[-1]] + 1
            out.append([(int(a), int(b)) for a, b in zip(starts, stops, strict=True)])
        return out

