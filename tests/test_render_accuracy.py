"""Accuracy on the analytic sphere: hit depth with and without refinement, normals, and the
tone / cel / Phong colours predicted by their formulas at a known normal."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render.probes import analytic_eye_normals, angle_deg, eye_normals, ray_depth_error
from fcvr_vtk.scene import DEFAULT_LIGHT
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render

RADIUS = 16.0


@pytest.fixture(scope="module")
def volume():
    return sphere_distance(48, RADIUS)


@pytest.fixture(scope="module")
def renderer(volume):
    """1-voxel step; the context is invisible so the final image is the focus alone."""
    scene = sphere_scene(step=1.0)
    scene.context.opacity_points = ((-30.0, 0.0), (0.0, 0.0))
    with OffscreenRenderer(volume, scene, SIZE) as r:
        yield r


@pytest.mark.parametrize("method", ["bisection", "secant"])
def test_depth_error_with_and_without_refinement(renderer, volume, method) -> None:
    """The thesis's 10 bisection steps (no early stop) and the default secant refinement."""
    focus = renderer.scene.focus
    saved = focus.to_dict()
    focus.refinement, focus.bisection = method, 10
    focus.refine_tolerance = 0.0 if method == "bisection" else focus.refine_tolerance
    refined = ray_depth_error(renderer.render(), volume.center, RADIUS)
    focus.bisection = 0
    without = ray_depth_error(renderer.render(), volume.center, RADIUS)
    renderer.scene.focus = saved
    renderer.scene.lighting.direction = DEFAULT_LIGHT
    step = renderer.scene.sampling.step  # voxels (1 mm here)
    assert refined.size > 500
    assert np.median(refined) <= 0.05 * step
    # without refinement the hit is the first sample past the surface: uniform in [0, step)
    assert 0.35 * step <= np.median(without) <= 0.65 * step
    assert 0.35 * step <= np.mean(without) <= 0.65 * step


def test_normals(renderer, volume) -> None:
    normals, result = eye_normals(renderer)
    hit = result.focus_mask
    err = angle_deg(normals[hit], analytic_eye_normals(result, volume.center)[hit])
    assert np.median(err) <= 2.0
    assert np.percentile(err, 90) <= 4.0


def _centre(result) -> np.ndarray:
    h, w = result.rgba.shape[:2]
    return result.rgba[h // 2 - 1 : h // 2 + 1, w // 2 - 1 : w // 2 + 1, :3].reshape(-1, 3).mean(0)


def test_tone_colour_follows_the_texts_convention_warm_towards_the_light(renderer) -> None:
    """The convention of the thesis's text around Eq 3.4 (surfaces facing the light are warm),
    not the equation as printed: at the centre pixel the normal faces the eye, N = (0, 0, 1),
    and t = (1 + L.z) / 2 weights the warm colour."""
    focus = renderer.scene.focus
    saved = focus.to_dict()
    focus.shading, focus.warm, focus.cool = "tone", (1.0, 0.6, 0.0), (0.0, 0.2, 0.8)
    light = np.array([0.6, 0.0, 0.8])
    renderer.scene.lighting.direction = tuple(light)
    t = (1 + light[2]) / 2  # facing the light -> warm
    expected = 255 * (t * np.array(focus.warm) + (1 - t) * np.array(focus.cool))
    got = _centre(renderer.render(layers=False))
    renderer.scene.focus = saved
    renderer.scene.lighting.direction = DEFAULT_LIGHT
    assert np.allclose(got, expected, atol=3.0)


def test_cel_colour_matches_eq_3_9_and_outlines_the_silhouette(renderer) -> None:
    focus = renderer.scene.focus
    saved = focus.to_dict()
    focus.shading, focus.bands, focus.outline = "cel", 4, 0.3
    focus.color, focus.ambient, focus.diffuse = (1.0, 0.8, 0.6), 0.2, 0.8
    light = np.array([0.0, 0.8, 0.6])  # N.L = 0.6 at the centre: floor(0.6 * 4) / 4 = 0.5
    renderer.scene.lighting.direction = tuple(light)
    result = renderer.render()
    renderer.scene.focus = saved
    renderer.scene.lighting.direction = DEFAULT_LIGHT
    expected = 255 * np.array([1.0, 0.8, 0.6]) * (0.2 + 0.8 * 0.5)
    assert np.allclose(_centre(result), expected, atol=3.0)
    # the rim of the disc (the surface seen edge-on) is the black outline
    hit = result.focus_mask
    rim = hit & ~np.roll(hit, 2, 0) | hit & ~np.roll(hit, -2, 0)
    assert np.median(result.rgba[rim, :3].max(axis=1)) < 20


def test_phong_colour_with_a_headlight(renderer) -> None:
    """L = V = N at the centre: ambient + diffuse, plus the full specular (clamped to 1)."""
    focus = renderer.scene.focus
    saved = focus.to_dict()
    renderer.scene.lighting.direction = (0.0, 0.0, 1.0)
    focus.color, focus.ambient, focus.diffuse, focus.specular = (0.5, 0.4, 0.3), 0.1, 0.6, 0.2
    focus.shininess = 2.0  # broad: the 2x2 centre pixels sit about 1.5 degrees off the axis
    result = renderer.render()
    renderer.scene.focus = saved
    renderer.scene.lighting.direction = DEFAULT_LIGHT
    diffuse = np.array([0.5, 0.4, 0.3]) * 0.7
    assert np.allclose(_centre(result), 255 * (diffuse + 0.2), atol=3.0)
    h, w = SIZE[1], SIZE[0]
    # the diffuse layer has no specular
    assert np.allclose(result.focus_diffuse[h // 2, w // 2, :3], 255 * diffuse, atol=3.0)


def test_parallel_projection_and_an_oblique_view(volume) -> None:
    scene = sphere_scene(step=1.0)
    scene.camera.parallel, scene.camera.zoom = True, 1.5
    scene.camera.azimuth, scene.camera.elevation = 33.0, -20.0
    with OffscreenRenderer(volume, scene, SIZE) as r:
        depth_err = ray_depth_error(r.render(), volume.center, RADIUS)
        normals, result = eye_normals(r)
    hit = result.focus_mask
    assert np.median(depth_err) <= 0.05
    assert (
        np.median(angle_deg(normals[hit], analytic_eye_normals(result, volume.center)[hit])) <= 2.0
    )


def test_jittered_rays_still_hit_precisely(renderer, volume) -> None:
    renderer.scene.sampling.jitter = True
    err = ray_depth_error(renderer.render(), volume.center, RADIUS)
    renderer.scene.sampling.jitter = False
    assert err.size > 500 and np.median(err) <= 0.05
