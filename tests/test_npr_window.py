"""Styles every frame of a window: the layer passes see what the final pass sees (the adaptive
importance map), and the layers of one frame agree."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render import shader_assembly as sa
from fcvr_vtk.styles import apply_style
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def volume():
    return sphere_distance(48, 16.0)


def test_every_volume_pass_of_a_styled_adaptive_frame_samples_the_importance_map(volume):
    """With adaptive sampling and an edge style the volume is drawn twice per frame (final and
    focus-diffuse): both passes have the importance texture bound on the unit the shader reads."""
    import vtk

    scene = sphere_scene(step=1.0)
    apply_style(scene, "Sobel")
    scene.adaptive.enabled = True
    with OffscreenRenderer(volume, scene, SIZE) as r:
        seen = []

        def start(*_):
            fcv = r.focus_context
            seen.append((fcv.layer_mode, r.adaptive.texture.GetTextureUnit(), fcv.importance_unit))

        r.focus_context.mapper.AddObserver(vtk.vtkCommand.VolumeMapperRenderStartEvent, start)
        for _ in range(2):
            r.render(layers=False)
        styled = r.render(layers=False).rgba.astype(int)
        seen_adaptive = list(seen)
        r.scene.adaptive.enabled = False
        plain = r.render(layers=False).rgba.astype(int)
    assert {mode for mode, _, _ in seen_adaptive} == {sa.LAYER_FINAL, sa.LAYER_FOCUS_DIFFUSE}
    assert all(unit >= 0 and unit == uniform for _, unit, uniform in seen_adaptive), seen
    # the map marks the object's pixels: the styled frame is the full-rate one there
    edges = (styled[..., :3].max(-1) == 0) & (styled[..., 3] == 255)
    assert edges.sum() > 50
    assert np.abs(styled - plain).mean() < 1.0


def _shell(scene) -> None:
    """A context shell just outside the focus, opaque over part of it (the seek's case)."""
    scene.context.opacity_points = ((-30.0, 0.0), (-4.0, 0.0), (-3.0, 0.6), (-1.0, 0.6), (-0.5, 0.0))
    scene.context.opacity_scale = 3.0


def _diffuse_layers(volume, scene):
    """The style pass's layers of one styled frame, and the on-request focus-diffuse layer."""
    with OffscreenRenderer(volume, scene, SIZE) as r:
        grabbed = {}
        read = r.style_pass._read

        def grab(name, depth):
            read(name, depth)
            grabbed[name] = r.style_pass._layers[name]
            if depth:
                grabbed[f"{name}_mask"] = r.style_pass._layers[f"{name}_mask"]

        r.style_pass._read = grab
        r.render(layers=False)
        grabbed = dict(grabbed)
        # the on-request layer pass: the focus alone, in a pass of its own
        grabbed["reference"] = r.render(layers=True).focus_diffuse
    return grabbed


@pytest.mark.parametrize("grid", ["cubic", "mirrored oblique", "non-cubic"])
def test_the_focus_diffuse_pass_over_the_final_depth_finds_the_same_hits(grid):
    """The edge styles' focus-diffuse pass is drawn over the final pass's depth buffer and
    keeps it: the same mask as the final pass (the focus wherever it lies, also where the
    context hides it) and the colours of the on-request layer pass, on a mirrored oblique grid
    and a strongly non-cubic one."""
    volume, scene = _sphere_view(grid)
    layers = _diffuse_layers(volume, scene)
    mask = layers["final_mask"]
    assert mask.mean() < 0.9
    assert (layers["final"][..., 3][mask] == 255).mean() > 0.1  # hidden focus too
    assert np.all(layers["diffuse"][mask, 3] > 0) and np.all(layers["diffuse"][~mask] == 0)
    _assert_the_final_hits(layers)


def _assert_the_final_hits(layers) -> None:
    """The focus-diffuse pass's mask is the final pass's (a real share of the image), and its
    colours are the on-request layer's (whose alpha holds no light fraction)."""
    mask = layers["final_mask"]
    assert mask.mean() > 0.02
    assert np.array_equal(layers["diffuse_mask"], mask)
    rgb = np.abs(layers["diffuse"][..., :3].astype(int) - layers["reference"][..., :3])
    assert rgb.max() <= 1, rgb.max()


def _sphere_view(grid: str):
    """A Sobel scene over a sphere with a context shell hiding part of it, on one of three grids."""
    from orientation_grids import OBLIQUE, oblique_grids

    scene = sphere_scene(step=0.5)
    if grid == "cubic":
        volume = sphere_distance(48, 16.0)
    elif grid == "non-cubic":
        volume = sphere_distance(48, 16.0, spacing=(0.6, 1.0, 2.2))
    else:
        volume = oblique_grids(OBLIQUE["mirrored, 15 about (1, -2, 3)"])[0]
        scene.focus.iso = 0.0
    scene.camera.elevation, scene.camera.azimuth = 25.0, 35.0
    _shell(scene)
    apply_style(scene, "Sobel")
    return volume, scene


#: focus_init.glsl's start of a ray near the kept depth
_NEAR_START = "      fc_startNearDepth(fc_k);\n"
#: the same with the start moved to two steps before the box's exit, behind the sphere: the ray
#: meets nothing there
_START_BEHIND = """      float fc_moved = fc_k + 1000.0;
      while (fc_moved > fc_k && fc_outsideBox(g_dataPos + fc_moved * g_dirStep))
      {
        fc_moved -= 1.0;
      }
      fc_startNearDepth(fc_moved - 2.0);
"""


@pytest.mark.parametrize("grid", ["cubic", "mirrored oblique"])
def test_a_start_that_meets_no_focus_marches_again_from_the_entry(grid, monkeypatch):
    """The near start's second safeguard, for a depth the final pass did not write (it can
    differ along the silhouette): a ray started near that depth that meets no focus marches
    again from the box's entry. With every start moved behind the sphere, the pass still finds
    the final pass's hits, with the on-request layer's colours."""
    volume, scene = _sphere_view(grid)
    _replacing(monkeypatch, _NEAR_START, _START_BEHIND)
    _assert_the_final_hits(_diffuse_layers(volume, scene))


#: the start moved 4 steps past the first sample inside the focus (inside a hollow sphere's
#: 8 mm wall where the ray crosses its cavity) and the ray's end far behind: as if the depth
#: sampled were deeper than the front hit
_START_INSIDE = """      float fc_inside = fc_k;
      while (fc_inside < fc_k + 400.0 && !fc_outsideBox(g_dataPos + fc_inside * g_dirStep)
             && fc_value(g_dataPos + fc_inside * g_dirStep) < fc_isoN)
      {
        fc_inside += 1.0;
      }
      g_terminatePointMax += 1000.0;
      g_terminatePos += 1000.0 * g_dirStep;
      fc_startNearDepth(fc_inside + 4.0);
"""


@pytest.mark.parametrize("grid", ["cubic", "mirrored oblique"])
def test_a_start_inside_the_focus_marches_from_the_entry(grid, monkeypatch):
    """The near start's guard: where the sample before the start is not below the isovalue the
    depth sampled is not the final pass's, and the ray marches from the box's entry. A ray
    started inside a hollow sphere's front wall would otherwise take its start for a hit (a
    cap, shaded with the box's normal). With every start moved inside the wall, the pass
    still finds the final pass's hits, with the on-request layer's colours."""
    from orientation_grids import OBLIQUE

    from fcvr_vtk import Volume

    solid = sphere_distance(48, 16.0)
    wall = np.minimum(solid.array, 8.0 - solid.array)
    direction = np.eye(3) if grid == "cubic" else OBLIQUE["mirrored, 15 about (1, -2, 3)"]
    volume = Volume(wall, solid.spacing, solid.origin, direction)
    scene = sphere_scene(step=0.5)
    scene.camera.elevation, scene.camera.azimuth = 25.0, 35.0
    apply_style(scene, "Sobel")
    _replacing(monkeypatch, _NEAR_START, _START_INSIDE)
    _assert_the_final_hits(_diffuse_layers(volume, scene))


def _replacing(monkeypatch, line: str, text: str) -> None:
    """The shader with ``line`` of focus_init.glsl replaced by ``text``."""
    real = sa._read

    def read(name: str) -> str:
        source = real(name)
        if name == "focus_init.glsl":
            assert source.count(line) == 1
            source = source.replace(line, text)
        return source

    monkeypatch.setattr(sa, "_read", read)


#: the focus-diffuse pass's early end of a ray that met no focus (focus_init.glsl)
_EARLY_END = "      g_exit = true;  // FC_NO_FOCUS_EXIT (a test marks these rays)\n"
_MAGENTA = (255, 0, 255, 255)


def _marking(monkeypatch, line: str, condition: str = "true") -> None:
    """The shader with the rays that pass ``line`` of focus_init.glsl (and ``condition`` after
    it) ended there and drawn opaque magenta (depth 0) instead."""
    mark = (f"      if ({condition}) {{ fc_nearStart = false; g_exit = true; fc_seeking = false;\n"
            "        fc_focusDepth = 0.0; g_fragColor = vec4(1.0, 0.0, 1.0, 1.0); }\n")
    _replacing(monkeypatch, line, line + mark)


@pytest.mark.parametrize("grid", ["cubic", "non-cubic"])
def test_the_focus_diffuse_pass_ends_at_once_exactly_the_rays_without_focus(grid, monkeypatch):
    """The rays whose kept depth shows no focus end before their first sample (the saving of
    the pass): with those rays marked, the marks cover a good share of the image and no pixel
    where the final pass met the focus."""
    volume, scene = _sphere_view(grid)
    _marking(monkeypatch, _EARLY_END)
    layers = _diffuse_layers(volume, scene)
    mask = layers["final_mask"]
    marked = np.all(layers["diffuse"] == _MAGENTA, axis=-1)
    assert marked.mean() > 0.3  # (the pass draws only where the volume's box is)
    assert not (marked & mask).any()


def test_a_hit_pushed_behind_the_box_does_not_end_its_ray_early():
    """The early end's guard: the kept depth is the hit pushed behind it (the line overlay's
    tolerance); a focus 1 mm before the box's back face pushed 5 mm lies beyond the box, yet
    the ray met the focus and must march: the pass finds every hit of the final pass."""
    from fcvr_vtk import Volume

    axis = np.arange(48) - 23.5
    x, y, z = np.meshgrid(axis, axis, axis, indexing="ij")
    # the camera looks along +y: the focus, the plane y = 22.5, lies 1 mm before the back face
    field = (y - 22.5).astype(np.float32)
    volume = Volume.from_array(field, spacing=(1.0, 1.0, 1.0), origin=[axis[0]] * 3, order="xyz")
    scene = sphere_scene(step=0.5)
    apply_style(scene, "Sobel")
    scene.lines.depth_tolerance = 5.0
    layers = _diffuse_layers(volume, scene)
    mask = layers["final_mask"]
    assert mask.mean() > 0.2
    assert np.array_equal(layers["diffuse_mask"], mask)
    assert np.all(layers["diffuse"][mask, 3] > 0)


def test_a_style_and_adaptive_sampling_in_one_viewport_of_several(volume):
    """A plotter with two viewports: the volume's style and importance map cover its own
    viewport, the other stays as drawn, and the styled viewport is the one-viewport image."""
    from fcvr_vtk import offscreen
    from fcvr_vtk.render import add_focus_context

    offscreen.prefer_egl()
    import pyvista as pv

    scene = sphere_scene(step=1.0)
    apply_style(scene, "Sobel")
    scene.adaptive.enabled = True
    w, h = SIZE
    shots = []
    for shape in ((1, 1), (1, 2)):
        plotter = pv.Plotter(off_screen=True, window_size=(w * shape[1], h), shape=shape)
        plotter.background_color = "black"
        if shape == (1, 2):
            plotter.subplot(0, 0)
            plotter.add_mesh(pv.Sphere(radius=5.0), color="red", lighting=False)
            plotter.subplot(0, 1)
        handle = add_focus_context(plotter, volume, scene.copy())
        plotter.show(auto_close=False)
        plotter.render()
        shots.append(plotter.screenshot(return_img=True).astype(int))
        assert handle.adaptive.uploaded.shape == (h, w)
        handle.remove()
        plotter.close()
    single, double = shots
    left, right = double[:, :w], double[:, w:]
    red = (left[..., 0] > 200) & (left[..., 1] < 60)
    assert red.mean() > 0.05  # the other viewport keeps its mesh
    assert single[..., :3].max() > 100  # the focus is drawn
    assert np.abs(right - single).mean() < 2.0
