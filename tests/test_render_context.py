"""The context: the opacity scale is step-invariant in the shader and the baked (fallback)
path; the focus is blended under the context; the two-level shader with the focus never hit
composites the context exactly as VTK does."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk import Volume
from fcvr_vtk.render import OffscreenRenderer, render_image
from fcvr_vtk.render.reference import VTKReference
from fcvr_vtk.scene import Scene
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render

ALPHA, SCALE = 0.1, 4.0
#: the slab of opacity ALPHA (values = y in mm): its faces lie halfway between samples of the
#: finest step, so every step puts exactly 4 / step samples in it
SLAB = (9.9375, 13.9375)


def slab_scene(step: float, alpha: float = ALPHA, scale: float = SCALE) -> Scene:
    scene = Scene()
    scene.focus.enabled = False
    scene.sampling.step = step
    scene.camera.parallel = True  # rays along +y, all alike
    scene.context.color_points = ((0.0, 1.0, 1.0, 1.0), (23.0, 1.0, 1.0, 1.0))
    lo, hi = SLAB
    scene.context.opacity_points = (
        (0.0, 0.0), (lo - 0.001, 0.0), (lo, alpha), (hi, alpha), (hi + 0.001, 0.0), (23.0, 0.0)
    )
    scene.context.opacity_scale = scale
    return scene


@pytest.fixture(scope="module")
def slab() -> Volume:
    y = np.arange(24, dtype=np.float32)
    return Volume.from_array(np.broadcast_to(y[None, :, None], (24, 24, 24)).copy(), order="xyz")


def centre_alpha(rgba: np.ndarray) -> float:
    h, w = rgba.shape[:2]
    return float(rgba[h // 2 - 4 : h // 2 + 4, w // 2 - 4 : w // 2 + 4, 3].mean())


@pytest.mark.parametrize("step", [0.5, 0.25, 0.125])
def test_the_opacity_scale_is_step_invariant_in_the_shader_and_the_baked_path(slab, step):
    """4 mm at opacity 0.1 per mm scaled by 4: 1 - 0.9^16 whatever the step, through our
    shader (uniform), VTK's shader with the scale baked in (the fallback), and our shader with
    the scaled opacity as the transfer function."""
    expected = 255 * (1 - (1 - ALPHA) ** (SCALE * (SLAB[1] - SLAB[0])))
    scene = slab_scene(step)
    ours = centre_alpha(render_image(slab, scene, SIZE, layers=False).rgba)
    ref = VTKReference(slab, scene, SIZE)
    baked = centre_alpha(ref.render())
    ref.close()
    prescaled = slab_scene(step, alpha=1 - (1 - ALPHA) ** SCALE, scale=1.0)
    unscaled = centre_alpha(render_image(slab, prescaled, SIZE, layers=False).rgba)
    assert abs(ours - expected) <= 2.0, (ours, expected)
    assert abs(baked - expected) <= 2.0, (baked, expected)
    assert abs(ours - unscaled) <= 1.0


def test_the_opacity_scale_is_step_invariant_with_per_ray_step_control(slab):
    """The per-ray step variant of the opacity (time-critical and adaptive sampling): the
    shader's step x2 and x4 of a 0.5-voxel sample distance give the same slab (the first sample
    lies 0.5 mm into the box, then every 1 or 2 mm: 4 or 2 samples in the slab)."""
    expected = 255 * (1 - (1 - ALPHA) ** (SCALE * (SLAB[1] - SLAB[0])))
    with OffscreenRenderer(slab, slab_scene(0.5), SIZE) as r:
        r.focus_context.step_control = True
        for factor in (2.0, 4.0):
            r.focus_context.step_scale = factor
            got = centre_alpha(r.render(layers=False).rgba)
            assert abs(got - expected) <= 2.0, (factor, got, expected)


def test_the_focus_is_blended_under_the_context_in_front_of_it() -> None:
    """A semi-transparent shell around the opaque sphere. At the centre pixel: colour =
    C_front + (1 - a_front) * focus; a_front from the context alone, whose centre ray crosses
    two equal shells (front and back): 1 - a_total = (1 - a_front)^2."""
    scene = sphere_scene(step=0.5)
    scene.context.opacity_points = ((-30.0, 0.0), (-7.0, 0.0), (-6.0, 0.15), (-2.0, 0.15), (-1.0, 0.0))
    scene.context.color_points = ((-30.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0))  # blue
    focus = scene.focus
    focus.specular = 0.0
    scene.lighting.direction = (0.0, 0.0, 1.0)
    with OffscreenRenderer(sphere_distance(48, 16.0), scene, SIZE) as r:
        colours = {}
        for colour in ((0.0, 0.0, 0.0), (1.0, 0.5, 0.0)):
            focus.color = colour
            colours[colour] = r.render()
        focus.enabled = False
        context = r.render(layers=False)
    h, w = SIZE[1], SIZE[0]

    def centre(img):
        return img[h // 2 - 1 : h // 2 + 1, w // 2 - 1 : w // 2 + 1].reshape(-1, img.shape[-1])

    a_total = centre(context.rgba)[:, 3].astype(float).mean() / 255
    a_front = 1 - np.sqrt(1 - a_total)
    assert 0.2 < a_front < 0.8
    black = centre(colours[0.0, 0.0, 0.0].rgba).astype(float).mean(0)
    lit = colours[1.0, 0.5, 0.0]
    focus_rgb = centre(lit.focus_diffuse)[:, :3].astype(float).mean(0)
    assert black[2] >= 0.9 * 255 * a_front and black[0] <= 2  # the blue context in front
    expected = black[:3] + (1 - a_front) * focus_rgb
    assert np.allclose(centre(lit.rgba)[:, :3].astype(float).mean(0), expected, atol=4.0)


@pytest.mark.parametrize("focus_code", [False, True])
def test_our_shader_composites_the_context_as_vtk_does(focus_code) -> None:
    """VTK's own composite against ours: the context snippets alone, and the whole two-level
    shader with the focus in the code but out of reach (isovalue outside the data: every ray
    seeks it to the end, the context saturating on the way)."""
    volume = sphere_distance(48, 16.0)
    scene = sphere_scene(step=0.5)
    scene.context.opacity_points = ((-30.0, 0.0), (-8.0, 0.0), (16.0, 0.3))
    scene.focus.enabled = focus_code
    scene.focus.iso = 1000.0
    ours = render_image(volume, scene, SIZE, layers=False)
    ref = VTKReference(volume, scene, SIZE)
    plain = ref.render().astype(float)
    ref.close()
    assert plain[..., 3].max() >= 254  # the context saturates (early ray termination) on some rays
    diff = np.abs(ours.rgba.astype(float) - plain).reshape(-1, 4)
    assert np.all(diff.mean(axis=0) <= 0.5) and np.all(np.percentile(diff, 99, axis=0) <= 2.0)


@pytest.mark.parametrize("desaturation", [0.0, 0.7, 1.0])
def test_desaturation_moves_the_context_colour_to_its_grey(slab, desaturation):
    """A pure red slab: (1 - d) red + d Rec. 709 grey (0.2126), through our shader (uniform)
    and VTK's with the desaturation baked in."""
    scene = slab_scene(0.5)
    scene.context.color_points = ((0.0, 1.0, 0.0, 0.0), (23.0, 1.0, 0.0, 0.0))
    scene.context.desaturation = desaturation
    expected = (1 - desaturation) * np.array([1.0, 0.0, 0.0]) + desaturation * 0.2126
    ref = VTKReference(slab, scene, SIZE)
    images = {"ours": render_image(slab, scene, SIZE, layers=False).rgba, "baked": ref.render()}
    ref.close()
    h, w = SIZE[1], SIZE[0]
    for name, rgba in images.items():
        centre = rgba[h // 2 - 4 : h // 2 + 4, w // 2 - 4 : w // 2 + 4].reshape(-1, 4).mean(0)
        assert centre[3] > 100
        assert np.allclose(centre[:3], expected * centre[3], atol=2.0), (name, centre, expected)
