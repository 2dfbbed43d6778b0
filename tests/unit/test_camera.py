"""The camera: rendered geometry, receptive fields, symmetry, noise and lighting."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mcng.world.camera import BY_YELLOW, CameraConfig, OmniCamera, column_azimuths, field_weights
from mcng.world.scenario import Obstacle, Scenario

W, H, WALL = 1.2, 0.8, 0.08
QUIET = {"noise_std": 0.0, "lighting_jitter": 0.0}


def arena(*obstacles: Obstacle, width: float = W, height: float = H) -> Scenario:
    return Scenario(width, height, WALL, obstacles, {}, {})


def blue_yellow(image: np.ndarray) -> np.ndarray:
    rgb = image.astype(float)
    return rgb[..., 2] - (rgb[..., 0] + rgb[..., 1]) / 2


def test_config_errors_name_the_key():
    with pytest.raises(ValueError, match="camera: unknown key 'noise'"):
        CameraConfig.from_dict({"noise": 1.0})
    with pytest.raises(ValueError, match=r"receptive_fields\[1\]: missing key 'width_deg'"):
        CameraConfig.from_dict({"receptive_fields": [{"azimuth_deg": 0, "width_deg": 10},
                                                     {"azimuth_deg": 5}]})


def test_default_fields_tile_the_circle():
    cfg = CameraConfig()
    column_width = 360.0 / cfg.n_azimuth
    coverage = field_weights(cfg) * (np.array(cfg.field_widths_deg)[:, None] / column_width)
    np.testing.assert_allclose(coverage.sum(axis=0), 1.0)


def test_wall_band_matches_the_elevation_geometry():
    """Straight ahead, yellow spans the radii of elevations atan(−H/d) .. atan((h−H)/d)."""
    d = 0.2
    cam = OmniCamera(arena(), QUIET)
    image = cam.render((W - d, 0.4, 0.0))
    cfg, centre = cam.config, (cam.config.image_size - 1) / 2
    column = int(centre + 0.5)  # the pixel column just right of straight ahead
    rows = np.arange(int(centre) + 1)  # from the top edge down to the centre
    radii = np.hypot(column - centre, centre - rows)
    yellow = blue_yellow(image)[rows, column] < BY_YELLOW / 2
    # The pixel column is 0.6 deg off the axis at most: the wall is at d / cos, negligible.
    e_lo, e_hi = math.degrees(math.atan(-cfg.height / d)), math.degrees(
        math.atan((WALL - cfg.height) / d))
    span = cfg.elevation_max_deg - cfg.elevation_min_deg
    rho_lo = (e_lo - cfg.elevation_min_deg) / span * cam.mirror_radius
    rho_hi = (e_hi - cfg.elevation_min_deg) / span * cam.mirror_radius
    assert yellow[radii < rho_lo - 1].sum() == 0
    assert yellow[radii > rho_hi + 1].sum() == 0
    assert yellow[(radii > rho_lo + 1) & (radii < rho_hi - 1)].all()


def front_fields(cfg: CameraConfig) -> np.ndarray:
    """The fields that reach straight ahead (azimuth 0 is in or on the edge of their range)."""
    return np.array([abs(rf.azimuth_deg) <= rf.width_deg / 2 for rf in cfg.receptive_fields])


def test_obstacle_ahead_raises_front_fields_only_more_when_nearer():
    robot_pose = (0.3, 0.4, 0.0)
    cam = OmniCamera(arena(), QUIET)
    empty = cam.observe(robot_pose)
    front = front_fields(cam.config)
    assert front.sum() == 2
    previous = empty
    for distance in (0.45, 0.3, 0.18, 0.1):  # from far to near
        cylinder = Obstacle("C", "cylinder", (0.3 + distance, 0.4), 0.1, radius=0.03)
        values = OmniCamera(arena(cylinder), QUIET).observe(robot_pose)
        assert np.all(values[front] > previous[front] + 0.02), distance
        assert np.all(values >= empty - 1e-6), distance       # lowers nothing
        far_sides = np.array([abs(a) > 60 for a in cam.config.field_azimuths_deg])
        np.testing.assert_allclose(values[far_sides], empty[far_sides], atol=1e-6)
        previous = values


def test_yellow_filling_the_field_gives_one():
    cam = OmniCamera(arena(), QUIET)
    values = cam.observe((W - 0.03, 0.4, 0.0))  # 2.5 mm from the wall ahead
    front = front_fields(cam.config)
    assert front.sum() == 2
    np.testing.assert_allclose(values[front], 1.0, atol=1e-3)
    far = OmniCamera(arena(width=4.0, height=4.0), QUIET).observe((2.0, 2.0, 0.3))
    np.testing.assert_array_equal(far, 0.0)  # nothing within max_range: all white


def mirror_partners(cfg: CameraConfig) -> np.ndarray:
    azimuths = np.array(cfg.field_azimuths_deg)
    widths = np.array(cfg.field_widths_deg)
    return np.array([int(np.flatnonzero((azimuths == -a) & (widths == w))[0])
                     for a, w in zip(azimuths, widths, strict=True)])


@pytest.mark.parametrize("heading", [0.0, math.pi])
def test_mirror_symmetric_scene_gives_mirror_symmetric_values(heading):
    y0 = H / 2
    obstacles = [Obstacle("ahead", "cylinder", (0.75, y0), 0.1, radius=0.04)]
    for sign, tag in ((1, "u"), (-1, "d")):
        obstacles.append(Obstacle(f"box{tag}", "box", (0.55, y0 + sign * 0.17), 0.09,
                                  size=(0.12, 0.06), angle=sign * 0.3))
        obstacles.append(Obstacle(f"cyl{tag}", "cylinder", (0.3, y0 + sign * 0.15), 0.12,
                                  radius=0.05))
    cam = OmniCamera(arena(*obstacles), QUIET)
    values, images = cam.observe((0.5, y0, heading), return_images=True)
    np.testing.assert_array_equal(images["omni"], images["omni"][:, ::-1])
    partners = mirror_partners(cam.config)
    np.testing.assert_allclose(values, values[partners], atol=1e-5)
    assert values.max() > 0.2 and np.ptp(values) > 0.1  # the scene is not trivially blank


def test_images_and_shapes():
    cam = OmniCamera(arena())
    rng = np.random.default_rng(0)
    values, images = cam.observe((0.3, 0.4, 1.0), rng, return_images=True)
    cfg = cam.config
    assert values.shape == (8,) and values.dtype == np.float32
    assert np.all((values >= 0) & (values <= 1))
    assert images["omni"].shape == (cfg.image_size, cfg.image_size, 3)
    assert images["omni"].dtype == np.uint8
    assert images["panorama"].shape == (cfg.n_radius, cfg.n_azimuth, 3)
    assert images["blue_yellow"].shape == images["intensity"].shape == (cfg.n_radius,
                                                                        cfg.n_azimuth)
    assert len(column_azimuths(cfg.n_azimuth)) == cfg.n_azimuth


def test_noise_and_lighting_come_from_the_generator():
    sc = arena(width=4.0, height=4.0)  # only white floor and room in view
    cam = OmniCamera(sc, {"noise_std": 4.0, "lighting_jitter": 0.0})
    pose = (2.0, 2.0, 0.0)
    clean = cam.render(pose).astype(float)
    noisy = cam.render(pose, np.random.default_rng(5)).astype(float)
    again = cam.render(pose, np.random.default_rng(5)).astype(float)
    other = cam.render(pose, np.random.default_rng(6)).astype(float)
    np.testing.assert_array_equal(noisy, again)
    assert not np.array_equal(noisy, other)
    inside = (clean > 0) & (clean < 240)  # the floor: no clipping at either end
    assert np.std(noisy[inside] - clean[inside]) == pytest.approx(4.0, rel=0.05)
    assert abs(np.mean(noisy[inside] - clean[inside])) < 0.2

    lit = OmniCamera(sc, {"noise_std": 0.0, "lighting_jitter": 0.15})
    ratios = [lit.render(pose, np.random.default_rng(s))[inside].mean() / clean[inside].mean()
              for s in range(40)]
    assert 0.85 - 0.01 <= min(ratios) < 0.95 and 1.05 < max(ratios) <= 1.15 + 0.01


def test_pipeline_and_scenario_figures_draw():
    from mcng.report.figures.world import figure_camera_pipeline, figure_scenario

    sc = arena(Obstacle("C", "cylinder", (0.6, 0.4), 0.1, radius=0.05))
    figure = figure_camera_pipeline((0.3, 0.4, 0.0), scenario=sc, seed=1)
    assert len(figure.axes) == 4
    outlined = [p for p in figure.axes[2].patches if not p.get_fill()]
    assert len(outlined) == 8  # one rectangle per receptive field (none wraps by default)
    figure = figure_scenario(sc)
    assert len(figure.axes[0].patches) == 1 + len(sc.obstacles)  # floor + obstacles


@pytest.mark.parametrize("heading", [0.0, 2.0])
@pytest.mark.parametrize("azimuth_deg", [22.5, 67.5, 142.5])
def test_an_obstacle_on_the_robot_s_left_raises_the_left_fields(heading, azimuth_deg):
    """Counterclockwise azimuth is the robot's left: a cylinder there lights the fields of
    positive azimuth that contain it and leaves their mirror images on the right dark."""
    robot = (2.0, 2.0, heading)
    direction = heading + math.radians(azimuth_deg)
    cylinder = Obstacle("C", "cylinder", (2.0 + 0.2 * math.cos(direction),
                                          2.0 + 0.2 * math.sin(direction)), 0.1, radius=0.03)
    cam = OmniCamera(arena(cylinder, width=4.0, height=4.0), QUIET)
    values = cam.observe(robot)
    azimuths = np.array(cam.config.field_azimuths_deg)
    widths = np.array(cam.config.field_widths_deg)
    seen = np.abs(azimuths - azimuth_deg) < widths / 2
    assert seen.sum() == 1
    assert values[seen][0] > 0.05
    mirrored = mirror_partners(cam.config)[np.flatnonzero(seen)[0]]
    assert values[mirrored] == 0.0
