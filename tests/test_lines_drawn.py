"""Lines that look drawn: anti-aliased, as wide in pixels at any window size, faded by strength."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render.line_overlay import FADE_SPAN, fade_alpha
from render_fixtures import SIZE, sphere_scene

RADIUS = 16.0
RED = (1.0, 0.0, 0.0)


def polyline(points, strength=None, kind: int = 0):
    """One open polyline through ``points`` with point data ``strength`` and cell data
    ``kind``, as the extractor writes them."""
    import pyvista as pv

    points = np.asarray(points, float)
    poly = pv.PolyData(points, lines=np.r_[len(points), np.arange(len(points))])
    poly.point_data["strength"] = (
        np.ones(len(points)) if strength is None else np.asarray(strength, float)
    ).astype(np.float32)
    poly.cell_data["kind"] = np.array([kind], np.uint8)
    return poly


def diagonal(n: int = 50):
    """A line in front of the sphere (the default view looks along +y), across the image at
    about 30° to its rows, where aliasing shows as stair steps."""
    t = np.linspace(-1, 1, n)
    return polyline(np.c_[20 * t, np.full(n, -30.0), 11 * t])


def horizontal(n: int = 50):
    t = np.linspace(-1, 1, n)
    return polyline(np.c_[20 * t, np.full(n, -30.0), np.full(n, 3.0)])


def renderer(size=SIZE, **lines):
    scene = sphere_scene(step=0.5)
    scene.lines.color = RED
    for name, value in lines.items():
        setattr(scene.lines, name, value)
    return OffscreenRenderer(sphere_distance(48, RADIUS), scene, size)


def redness(rgba: np.ndarray) -> np.ndarray:
    return rgba[..., 0].astype(int) - rgba[..., 1].astype(int)


@pytest.mark.render
def test_antialiased_lines_have_partly_covered_pixels_and_frames_without_lines_are_untouched():
    out = {}
    for on in (False, True):
        with renderer(antialias=on, width=2.0) as r:
            plain = r.render(layers=False).rgba
            r.set_lines(diagonal())
            result = r.render()
            red = redness(result.rgba)
            solid, partial = int((red > 200).sum()), int(((red > 30) & (red <= 200)).sum())
            out[on] = (plain, result.focus_diffuse, solid, partial)
    (plain_off, diffuse_off, solid_off, partial_off) = out[False]
    (plain_on, diffuse_on, _, partial_on) = out[True]
    assert solid_off > 100 and partial_off == 0  # aliased: every line pixel is all or nothing
    assert partial_on > 0.3 * solid_off  # FXAA grades the stair steps
    # no lines drawn (a frame without lines, the focus layer pass): FXAA does not run
    np.testing.assert_array_equal(plain_on, plain_off)
    np.testing.assert_array_equal(diffuse_on, diffuse_off)


@pytest.mark.render
@pytest.mark.parametrize("width", [1.0, 3.0])
def test_line_width_is_in_pixels_whatever_the_window_size(width):
    for size in ((96, 96), (192, 192)):
        with renderer(size, antialias=False, width=width) as r:
            r.set_lines(horizontal())
            drawn = r.render().lines_rgba[..., 3] > 0
        columns = drawn.sum(axis=0)
        covered = columns[columns > 0]
        assert len(covered) > size[0] // 3
        assert np.median(covered) == width, size


def test_fade_alpha_ramps_suggestive_strength_and_keeps_contours_opaque():
    t_d = 2.0
    strength = np.array([0.0, t_d, 1.5 * t_d, FADE_SPAN * t_d, 10 * t_d])
    points = np.c_[np.arange(5.0), np.zeros(5), np.zeros(5)]
    ramp = (np.clip((strength - t_d) / ((FADE_SPAN - 1) * t_d), 0, 1) * 255).round()
    np.testing.assert_array_equal(fade_alpha(polyline(points, strength, kind=1), t_d), ramp)
    assert ramp[1] == 0 and ramp[3] == 255 and 0 < ramp[2] < 255
    assert (fade_alpha(polyline(points, strength, kind=0), t_d) == 255).all()
    assert (fade_alpha(polyline(points, strength, kind=1), 0.0) == 255).all()


@pytest.mark.render
def test_faded_suggestive_contours_vanish_where_weak_and_show_where_strong():
    n = 60
    t = np.linspace(-1, 1, n)
    strength = np.linspace(0.0, 6.0, n)  # t_d = 2: a sixth at each end below t_d / above 2 t_d
    line = polyline(np.c_[20 * t, np.full(n, -30.0), np.full(n, 3.0)], strength, kind=1)
    rows = {}
    for fade in (False, True):
        with renderer(antialias=False, width=3.0, fade=fade, min_strength=2.0) as r:
            r.set_lines(line)
            red = redness(r.render(layers=False).rgba)
        rows[fade] = red.max(axis=0)  # per image column: the line's redness
    cols = np.flatnonzero(rows[False] > 200)
    k = len(cols) // 6
    assert k >= 5
    weak, strong = sorted((rows[True][cols[:k]], rows[True][cols[-k:]]), key=np.mean)
    assert (weak < 60).all()  # strength below t_d: not drawn
    assert (strong > 200).all()  # at least 2 t_d: drawn as without fading
