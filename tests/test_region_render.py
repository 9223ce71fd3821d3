"""The focus region and clipping in the renderer: a region around the inner of two spheres draws
only its focus (the outer one stays context), a smooth border fades the focus by the analytic
weight, cropping half the volume removes exactly that half of the image (context, focus, lines),
neither cut-away geometry nor the isosurface outside the region casts a shadow, and a world-space
region selects the same anatomy on mirrored and oblique grids."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.camera import volume_view
from fcvr_vtk.region import project_fractions, region_weight
from fcvr_vtk.sampling.statistics import HIGH, LOW
from fcvr_vtk.render import OffscreenRenderer, render_image
from fcvr_vtk.render.shadow_probes import sphere_over_slab
from orientation_grids import CENTER, OBLIQUE, SPHERES, oblique_grids
from region_fixtures import INNER_R, SHELL, sphere_in_sphere, two_level_scene, world_grid
from render_fixtures import fragment_source
from test_render_orientation import DIRECTIONS, MARKER, _phantom

pytestmark = pytest.mark.render

SIZE = (96, 96)


def _hits(result) -> np.ndarray:
    return np.isfinite(result.focus_depth)


@pytest.mark.parametrize("kind", ["sphere", "box"])
def test_a_region_around_the_inner_sphere_draws_only_its_focus(kind) -> None:
    scene = two_level_scene(context_alpha=0.05)
    scene.region.kind = kind
    scene.region.radius = 13.0
    scene.region.size = (19.0, 19.0, 19.0)  # its corners stay inside the shell
    with OffscreenRenderer(sphere_in_sphere(), scene, SIZE) as r:
        regional = r.render()
        scene.region.kind = "none"
        everything = r.render()
    with OffscreenRenderer(sphere_in_sphere(shell=False), scene, SIZE) as r:
        inner_only = r.render()
    assert regional.warnings == []
    # without the region the shell is the focus; with it every hit lies on the inner sphere
    radius = np.linalg.norm(everything.focus_points[_hits(everything)], axis=-1)
    assert np.median(radius) > SHELL[0] - 1
    radius = np.linalg.norm(regional.focus_points[_hits(regional)], axis=-1)
    assert np.all(np.abs(radius - INNER_R) < 1.0)
    # the same pixels as the inner sphere alone (a pixel of slack along the silhouette)
    differ = _hits(regional) ^ _hits(inner_only)
    assert _hits(inner_only).sum() > 150
    assert differ.sum() <= 0.1 * _hits(inner_only).sum()
    # the shell is drawn as context around the inner sphere's disc
    shell_only = _hits(everything) & ~_hits(inner_only)
    assert np.all(regional.rgba[shell_only, 3] > 0)
    assert np.mean(inner_only.rgba[shell_only, 3] > 0) < 0.05  # (the inner ball's rim)


@pytest.mark.parametrize("kind", ["sphere", "box"])
def test_a_smooth_border_fades_the_focus_by_the_weight_at_the_hit(kind) -> None:
    scene = two_level_scene(context_alpha=0.0)
    scene.region.kind = kind
    scene.region.radius = 9.5
    scene.region.size = (19.0, 19.0, 19.0)
    with OffscreenRenderer(sphere_in_sphere(shell=False), scene, SIZE) as r:
        sharp = r.render()
        scene.region.falloff = 4.0
        smooth = r.render()
    hit = _hits(sharp)
    assert hit.sum() > 150 and np.all(sharp.rgba[hit, 3] == 255)
    # the ball's surface (|p| = 8) lies 1.5 mm inside the sphere's border: weight
    # 1 - smoothstep(-4, 0, -1.5) = 0.32; the box's border is nearer at its faces' centres
    expected = region_weight(scene.region, sharp.focus_points[hit])
    assert 0.2 < expected.mean() < 0.9 and expected.max() - expected.min() > 0.1
    assert np.abs(smooth.rgba[hit, 3] / 255.0 - expected).max() < 0.03


def test_entering_the_region_inside_the_object_is_no_surface() -> None:
    """A region inside a solid ball: the rays enter it at values above the isovalue, which is
    no crossing of the isosurface; the ball stays context, nothing is focus."""
    scene = two_level_scene(context_alpha=0.05)
    scene.region.kind = "sphere"
    scene.region.radius = 5.0
    result = render_image(sphere_in_sphere(shell=False), scene, SIZE)
    assert not _hits(result).any()
    assert (result.rgba[..., 3] > 0).sum() > 150


def test_see_through_lowers_the_context_inside_the_region_only() -> None:
    scene = two_level_scene(context_alpha=0.05)
    scene.focus.enabled = False
    scene.region.kind = "sphere"
    scene.region.radius = 13.0
    with OffscreenRenderer(sphere_in_sphere(), scene, SIZE) as r:
        kept = r.render(layers=False)
        scene.region.context_opacity = 0.0
        seen_through = r.render(layers=False)
        scene.focus.enabled, scene.region.kind = True, "none"
        shell = r.render().focus_points  # the shell's front, seen along y
    alpha_kept, alpha_seen = kept.rgba[..., 3].astype(int), seen_through.rgba[..., 3].astype(int)
    # the centre ray crosses the shell twice and the inner ball: the ball's share is gone
    c = SIZE[0] // 2
    assert alpha_seen[c, c] < alpha_kept[c, c] - 10
    # rays that miss the region (more than its radius from the view axis) are unchanged
    with np.errstate(invalid="ignore"):
        rim = np.hypot(shell[..., 0], shell[..., 2]) > 13.5
    assert rim.sum() > 100 and np.all(alpha_kept[rim] > 0)
    assert np.abs(alpha_seen[rim] - alpha_kept[rim]).max() <= 1


def test_a_lens_selects_the_focus_in_a_circle_on_the_screen() -> None:
    scene = two_level_scene(context_alpha=0.05)
    scene.region.kind = "lens"
    scene.region.lens_center = (0.4, 0.6)
    scene.region.lens_radius = 0.15
    volume = sphere_in_sphere()
    with OffscreenRenderer(volume, scene, SIZE) as r:
        lens = r.render()
        scene.region.kind = "none"
        everything = r.render()
    rows, cols = np.indices(SIZE)
    # pixel centres in lens radii from the lens centre (x right, y down)
    d = np.hypot(cols + 0.5 - 0.4 * SIZE[0], rows + 0.5 - 0.6 * SIZE[1]) / (0.15 * SIZE[1])
    assert np.all(d[_hits(lens)] <= 1.0 + 1e-6)
    inside = d < 1.0 - 1.0 / (0.15 * SIZE[1])
    assert inside.sum() > 100 and np.array_equal(_hits(lens)[inside], _hits(everything)[inside])
    # outside the lens the shell is context
    assert np.all(lens.rgba[_hits(everything) & (d > 1.0), 3] > 0)


def test_rays_meeting_the_region_are_important_for_adaptive_sampling() -> None:
    """A region in empty space: its rays showed nothing in the previous frame, so adaptive
    sampling would march them at the low rate; the region makes them high-rate rays."""
    scene = two_level_scene()
    scene.adaptive.enabled = True
    scene.adaptive.dilation = 0
    scene.adaptive.motion = False
    scene.region.kind = "sphere"
    scene.region.center = (-14.0, 0.0, 12.0)
    scene.region.radius = 7.0
    volume = sphere_in_sphere(shell=False)
    classes = {}
    for importance in (False, True):
        scene.region.importance = importance
        with OffscreenRenderer(volume, scene, SIZE) as r:
            r.render(layers=False)
            r.render(layers=False)
            classes[importance] = r.sampling_classes()
    marked = (classes[True] == HIGH) & (classes[False] == LOW)
    view = volume_view(scene.camera, volume)
    cx, cy = project_fractions(view, np.array(scene.region.center), 1.0) * SIZE[0]
    r_pixels = scene.region.radius / (2 * view.parallel_scale) * SIZE[1]
    rows, cols = np.indices(SIZE)
    d = np.hypot(cols + 0.5 - cx, rows + 0.5 - cy)
    assert np.all(d[marked] <= r_pixels + 1.0)
    assert marked.sum() >= 0.8 * np.pi * r_pixels**2
    assert np.array_equal(classes[True][d > r_pixels + 1.0], classes[False][d > r_pixels + 1.0])


def test_cropping_half_removes_exactly_that_half() -> None:
    scene = two_level_scene(context_alpha=0.05)
    scene.lines.contours = True
    scene.lines.antialias = False  # (FXAA would blend the lines across the cut's column)
    volume = sphere_in_sphere()
    whole = render_image(volume, scene, SIZE)
    # keep the patient's right (x <= 0): the image's left half in the default anterior view
    scene.clip.crop = True
    scene.clip.crop_center = (-50.0, 0.0, 0.0)
    scene.clip.crop_size = (100.0, 200.0, 200.0)
    half = render_image(volume, scene, SIZE)
    left, right = slice(0, SIZE[0] // 2 - 1), slice(SIZE[0] // 2 + 1, None)
    for layer in ("rgba", "lines_rgba"):
        a, b = getattr(whole, layer), getattr(half, layer)
        assert a[:, right, 3].astype(bool).sum() > 50  # there was something to remove
        assert not b[:, right, 3].any()
        assert np.abs(a[:, left].astype(int) - b[:, left].astype(int)).max() <= 1
    assert not _hits(half)[:, right].any()
    assert np.array_equal(_hits(half)[:, left], _hits(whole)[:, left])
    assert np.all(half.focus_points[_hits(half)][:, 0] <= 1e-3)


def test_clip_planes_cut_like_the_box_and_show_the_cut_surface() -> None:
    scene = two_level_scene()
    volume = sphere_in_sphere(shell=False)
    # an oblique plane through the ball, keeping the side away from the viewer (+y, posterior)
    normal = np.array([0.3, 1.0, 0.2])
    scene.clip.planes = [(0.0, 0.0, 0.0, *normal)]
    result = render_image(volume, scene, SIZE)
    points = result.focus_points[_hits(result)]
    assert len(points) > 150
    assert np.all(points @ normal / np.linalg.norm(normal) >= -1e-2)
    # the cap lies on the plane, shaded with the plane's normal (evenly lit)
    assert np.median(np.abs(points @ normal / np.linalg.norm(normal))) < 0.05


def test_what_a_plane_cuts_away_is_as_if_it_were_not_there() -> None:
    """Context only, a plane facing the viewer keeping the far (posterior) half: the image equals
    that of the volume whose near half is empty, but for the layer where the empty voxels blend
    into the kept ones (trilinear interpolation against a sharp cut)."""
    scene = two_level_scene(context_alpha=0.08)
    scene.focus.enabled = False
    volume = sphere_in_sphere()
    scene.clip.planes = [(0.0, 0.0, 0.0, 0.0, 1.0, 0.0)]
    cut = render_image(volume, scene, SIZE, layers=False).rgba[..., 3].astype(int)
    scene.clip.planes = []
    world, (spacing, origin, direction) = world_grid()
    values = np.array(volume.array)  # [k, j, i]
    values[world.transpose(2, 1, 0, 3)[..., 1] < -0.5] = 0.0
    emptied = Volume(values, spacing, origin, direction)
    reference = render_image(emptied, scene, SIZE, layers=False).rgba[..., 3].astype(int)
    whole = render_image(volume, scene, SIZE, layers=False).rgba[..., 3].astype(int)
    shown = reference > 0
    assert shown.sum() > 500 and np.mean(whole[shown] - reference[shown]) > 10
    # the emptied voxels blend into the kept ones (the reference a little clearer near the cut,
    # +1/255 on average); a ray entering the kept part late shows a clearer image than it (-2.6)
    difference = cut[shown] - reference[shown]
    assert -0.5 < difference.mean() < 2.0 and np.abs(difference).mean() < 2.0


def _keep_below_the_slab_top(scene, section: str, slab_top: float) -> None:
    """Crop to, or make the focus region, everything up to 1 mm above the slab."""
    center, size = (0.0, 0.0, slab_top - 499.0), (1000.0, 1000.0, 1000.0)
    if section == "crop":
        scene.clip.crop, scene.clip.crop_center, scene.clip.crop_size = True, center, size
    else:
        scene.region.kind, scene.region.center, scene.region.size = "box", center, size


@pytest.mark.parametrize("section", ["crop", "region"])
def test_neither_cropped_geometry_nor_context_casts_a_shadow(section) -> None:
    """The sphere above the slab shades it; cropped away, or outside a region holding only the
    slab (there the isosurface is context, which casts no focus shadow), it leaves the slab lit."""
    scenario = sphere_over_slab()
    with OffscreenRenderer(scenario.volume, scenario.scene, (128, 128)) as r:
        shadowed = r.render()
        _keep_below_the_slab_top(scenario.scene, section, scenario.slab_top)
        kept = r.render()
    slab = scenario.slab_points(shadowed.focus_points)
    analytic = slab & scenario.analytic_shadow(shadowed.focus_points)
    assert analytic.sum() > 150 and np.mean(shadowed.focus_light[analytic] < 0.5) > 0.9
    slab = scenario.slab_points(kept.focus_points)
    assert slab.sum() > 2000
    assert np.all(kept.focus_light[slab] > 0.99)


def test_region_and_clip_off_leave_no_code_in_the_shader() -> None:
    scene = two_level_scene()
    with OffscreenRenderer(sphere_in_sphere(), scene, (32, 32)) as r:
        plain = fragment_source(r)
        scene.region.kind = "sphere"
        scene.clip.crop = True
        both = fragment_source(r)
        scene.region.kind = "none"
        scene.clip.crop = False
        again = fragment_source(r)
    for name in ("fc_regionDistance", "fc_clipTex", "fc_texToWorld", "fc_regionCenter"):
        assert name not in plain and name in both
    assert again == plain


@pytest.mark.parametrize("name", [n for n in DIRECTIONS if n != "axial LPS"])
def test_a_world_region_selects_the_same_anatomy_on_any_grid_direction(name) -> None:
    scene = two_level_scene()
    scene.region.kind = "sphere"
    scene.region.center = tuple(MARKER)
    scene.region.radius = 12.0
    reference = render_image(_phantom(DIRECTIONS["axial LPS"]), scene, SIZE)
    turned = render_image(_phantom(DIRECTIONS[name]), scene, SIZE)
    assert _hits(reference).sum() > 50
    # only the marker ball (radius 8 at MARKER) is focus, the central ball is not
    for result in (reference, turned):
        d = np.linalg.norm(result.focus_points[_hits(result)] - MARKER, axis=-1)
        assert np.all(d < 9.5)
    assert (_hits(reference) ^ _hits(turned)).sum() <= 0.1 * _hits(reference).sum()


@pytest.mark.parametrize("name", list(OBLIQUE))
def test_a_world_region_and_crop_select_the_same_anatomy_on_oblique_grids(name) -> None:
    turned, reference = oblique_grids(OBLIQUE[name])
    offset, radius = SPHERES[0]
    scene = two_level_scene()
    scene.focus.iso = 0.0
    scene.context.opacity_points = ((-10.0, 0.0), (10.0, 0.0))
    scene.region.kind = "box"
    scene.region.center = tuple(CENTER + offset)
    scene.region.size = (2 * radius + 2,) * 3
    scene.clip.planes = [(*(CENTER + offset), 0.0, 0.0, -1.0)]  # the ball's lower half
    results = [render_image(v, scene, SIZE) for v in (reference, turned)]
    for result in results:
        p = result.focus_points[_hits(result)]
        assert len(p) > 30
        assert np.all(np.linalg.norm(p - (CENTER + offset), axis=-1) < radius + 1.0)
        assert np.all(p[:, 2] <= CENTER[2] + offset[2] + 1e-2)
    a, b = (_hits(r) for r in results)
    assert (a ^ b).sum() <= 0.12 * a.sum()

