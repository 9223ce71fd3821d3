"""The basic rendering path: layers, uniforms without rebuilds, compile-failure fallback, the
plotter handle."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk import offscreen
from fcvr_vtk.render import OffscreenRenderer, add_focus_context, render_image
from fcvr_vtk.render import shader_assembly
from fcvr_vtk.render.reference import VTKReference
from render_fixtures import SIZE, fragment_source, sphere_scene

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def volume():
    return sphere_distance(48, 16.0)


@pytest.fixture(scope="module")
def renderer(volume):
    with OffscreenRenderer(volume, sphere_scene(step=0.5), SIZE) as r:
        yield r


def plain_composite(volume, scene) -> np.ndarray:
    """VTK's own composite rendering of the scene's context, with nothing of ours in the shader."""
    ref = VTKReference(volume, scene, SIZE)
    rgba = ref.render()
    ref.close()
    return rgba


def test_layers(renderer) -> None:
    result = renderer.render()
    h, w = SIZE[1], SIZE[0]
    assert result.rgba.shape == (h, w, 4) and result.rgba.dtype == np.uint8
    assert result.focus_diffuse.shape == (h, w, 4)
    hit = result.focus_mask
    assert 0.1 < hit.mean() < 0.6  # the sphere covers part of the view
    assert np.all(result.focus_diffuse[hit, 3] == 255) and np.all(result.focus_diffuse[~hit] == 0)
    assert np.all(np.isnan(result.focus_depth[~hit])) and np.all(
        np.isfinite(result.focus_depth[hit])
    )
    assert np.all(result.rgba[hit, 3] == 255)  # the focus is opaque
    assert result.lines_rgba is None and result.warnings == []
    assert result.stats["texture_bytes"] < 1.1 * result.stats["volume_bytes"]


def test_uniform_change_does_not_rebuild_the_shader(renderer) -> None:
    renderer.render()
    builds = renderer.focus_context.shader_builds
    before = renderer.render(layers=False).rgba
    for iso in (2.0, 4.0):  # a slider drag
        renderer.scene.focus.iso = iso
        renderer.scene.focus.color = (0.5, 0.9, 0.2)
        renderer.scene.focus.bisection = 4
        after = renderer.render(layers=False).rgba
    assert renderer.focus_context.shader_builds == builds
    assert not np.array_equal(before, after)
    renderer.scene.focus.shading = "tone"  # a feature switch does rebuild
    renderer.render(layers=False)
    assert renderer.focus_context.shader_builds == builds + 1
    renderer.scene.update_from(sphere_scene(step=0.5))
    renderer.render()


def test_context_opacity_scale_and_desaturation_are_uniforms(renderer, volume) -> None:
    """Leaving the identity (scale 1, desaturation 0) compiles their code in once; every
    further value is a uniform."""
    renderer.scene.focus.enabled = False
    renderer.render(layers=False)
    builds = renderer.focus_context.shader_builds
    renderer.scene.context.opacity_scale = 2.0
    renderer.scene.context.desaturation = 0.3
    renderer.render(layers=False)
    assert renderer.focus_context.shader_builds == builds + 1
    renderer.scene.context.opacity_scale = 3.0  # a slider drag
    renderer.scene.context.desaturation = 0.7
    ours = renderer.render(layers=False).rgba.astype(float)
    assert renderer.focus_context.shader_builds == builds + 1
    ref = plain_composite(volume, renderer.scene).astype(float)  # VTK, adjustments baked in
    renderer.scene.update_from(sphere_scene(step=0.5))
    assert ref[..., 3].max() > 60
    assert np.abs(ours - ref).mean() <= 1.0 and np.percentile(np.abs(ours - ref), 99) <= 6.0


def test_isovalue_outside_the_data_renders_the_context_only(renderer, volume) -> None:
    scene = renderer.scene
    scene.focus.iso = 1000.0
    result = renderer.render()
    assert any("outside the data range" in w for w in result.warnings)
    assert not result.focus_mask.any()
    scene.focus.enabled = False
    context_only = renderer.render(layers=False).rgba.astype(float)
    assert np.abs(result.rgba.astype(float) - context_only).max() <= 1.0
    renderer.scene.update_from(sphere_scene(step=0.5))
    assert renderer.render().warnings == []


def test_compile_failure_falls_back_to_plain_composite(volume, monkeypatch) -> None:
    real = shader_assembly.read_snippet

    def broken(name: str) -> str:
        text = real(name)
        return text + "\n  this_does_not_compile;\n" if name == "focus_impl.glsl" else text

    monkeypatch.setattr(shader_assembly, "read_snippet", broken)
    scene = sphere_scene(step=0.5)
    with OffscreenRenderer(volume, scene, SIZE) as r:
        result = r.render()
        assert r.focus_context.fallback
    assert any("failed to compile" in w for w in result.warnings)
    scene.focus.enabled = False
    ref = plain_composite(volume, scene).astype(float)
    assert result.rgba[..., 3].max() > 0  # not a black frame
    assert np.abs(result.rgba.astype(float) - ref).mean() <= 1.0
    assert np.all(np.isfinite(result.focus_depth) == False)  # noqa: E712 (no focus layer)


def test_plotter_handle_rerenders_after_a_scene_change(volume) -> None:
    offscreen.prefer_egl()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=SIZE)
    plotter.background_color = "black"
    handle = add_focus_context(plotter, volume, sphere_scene(step=1.0))
    plotter.show(auto_close=False)
    first = plotter.screenshot(return_img=True).copy()
    assert first.max() > 50 and handle.renderer_warnings == []
    handle.scene.focus.color = (1.0, 0.0, 0.0)  # re-renders by itself
    second = plotter.screenshot(return_img=True).copy()
    assert np.abs(first.astype(int) - second.astype(int)).max() > 50
    handle.scene.focus.iso = 8.0  # a smaller sphere
    third = plotter.screenshot(return_img=True)

    def red(img):  # pixels where the red focus shows
        return (img[..., 0].astype(int) - img[..., 1] > 60).sum()

    assert 0 < red(third) < 0.7 * red(second)
    handle.scene = sphere_scene(step=1.0)  # a new scene: observed and rendered
    handle.scene.focus.iso = 2.0
    fourth = plotter.screenshot(return_img=True)
    assert red(fourth) == 0 and np.abs(fourth.astype(int) - first.astype(int)).mean() < 10
    handle.remove()
    plotter.close()


def test_the_shader_fetches_each_sample_once(renderer) -> None:
    """The post replacements found VTK's sample fetch (the loop reads the shared fc_raw) and,
    off their identity, its opacity and colour lines; at the identity their code is absent."""
    source = fragment_source(renderer)
    assert "scalar = fc_raw;" in source
    assert source.count("texture3D(in_volume[0], g_dataPos)") == 1  # ours, before the test
    assert "fc_contextOpacityScale)" not in source  # declared (a custom uniform), unused
    assert "fc_contextColor(" not in source
    renderer.scene.context.opacity_scale = 2.0
    renderer.scene.context.desaturation = 0.5
    try:
        source = fragment_source(renderer)
    finally:
        renderer.scene.update_from(sphere_scene(step=0.5))
    assert "fc_contextOpacityScale) : 0.0;" in source and "fc_contextColor(computeColor(" in source


def test_plotter_falls_back_when_the_shader_fails(volume, monkeypatch) -> None:
    real = shader_assembly.read_snippet
    monkeypatch.setattr(
        shader_assembly,
        "read_snippet",
        lambda name: real(name) + ("\n  broken(;\n" if name == "focus_exit.glsl" else ""),
    )
    offscreen.prefer_egl()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=SIZE)
    plotter.background_color = "black"
    scene = sphere_scene(step=1.0)
    scene.context.opacity_points = ((-30.0, 0.0), (0.0, 0.1))
    handle = add_focus_context(plotter, volume, scene)
    plotter.show(auto_close=False)
    image = plotter.screenshot(return_img=True)
    assert any("failed to compile" in w for w in handle.renderer_warnings)
    assert image.max() > 50  # the plain composite context, not a black frame
    plotter.close()


def test_camera_moves_do_not_rebuild_the_shader(renderer, volume) -> None:
    renderer.render(layers=False)
    builds = renderer.focus_context.shader_builds
    for azimuth in (20.0, 40.0):
        renderer.scene.camera.azimuth = azimuth
        renderer.render(layers=False)
    renderer.scene.camera.azimuth = 0.0
    assert renderer.focus_context.shader_builds == builds
    offscreen.prefer_egl()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=SIZE)  # pyvista's light kit has a headlight
    handle = add_focus_context(plotter, volume, sphere_scene(step=1.0))
    plotter.show(auto_close=False)
    builds = handle.focus_context.shader_builds
    for _ in range(3):
        plotter.camera.azimuth += 15.0  # what mouse rotation does
        plotter.render()
    assert handle.focus_context.shader_builds == builds
    plotter.close()


def test_the_seek_through_a_saturated_context_is_compiled_only_for_lines(volume) -> None:
    """Rays seek the focus behind a saturated context only while lines are drawn (their depth
    test needs the focus there); the image is the same either way."""
    scene = sphere_scene(step=0.5)
    scene.context.opacity_points = ((-30.0, 0.0), (-7.0, 0.0), (-6.0, 1.0), (-2.0, 1.0), (-1.0, 0.0))
    with OffscreenRenderer(volume, scene, SIZE) as r:
        without = r.render(layers=False).rgba.astype(int)
        assert "fc_holding" not in fragment_source(r)
        r.focus_context.overlay_lines = True
        assert "fc_holding" in fragment_source(r)
        builds = r.focus_context.shader_builds
        with_seek = r.render(layers=False).rgba.astype(int)
        r.focus_context.overlay_lines = True  # unchanged: no rebuild
        r.render(layers=False)
        assert r.focus_context.shader_builds == builds
    assert (without[..., 3] == 255).mean() > 0.15  # the shell saturates
    assert np.abs(without - with_seek).max() <= 1
