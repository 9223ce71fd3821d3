"""Ray-cast focus shadows: against the analytic shadow of a sphere over a slab on axis-aligned,
mirrored and oblique anisotropic grids; adaptive sampling, early termination, jitter, smooth
transitions; the shader without them when they are off."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render.shadow_probes import fins_layers, fins_scene, iou, sphere_over_slab
from render_fixtures import fragment_source, rotation

pytestmark = pytest.mark.render

SIZE = (128, 128)


GRIDS = {
    "axial": {},
    "mirrored": {"direction": np.diag([-1.0, 1.0, 1.0])},
    "oblique-anisotropic": {
        "direction": rotation((1.0, 1.0, 0.0), 25.0),
        "spacing": (0.8, 1.0, 1.6),
        "dims": (100, 64, 32),
    },
}


def shadow_iou(scenario, result) -> float:
    """IoU of the rendered and the analytic shadow on the visible slab."""
    slab = scenario.slab_points(result.focus_points)
    assert slab.sum() > 2000  # the slab fills much of the view
    ours = slab & (result.focus_light < 0.5)
    truth = slab & scenario.analytic_shadow(result.focus_points)
    assert truth.sum() > 150  # a shadow is in view
    return iou(ours, truth)


@pytest.mark.parametrize("grid", GRIDS)
def test_sphere_shadow_on_the_slab_matches_the_analytic_shadow(grid) -> None:
    scenario = sphere_over_slab(**GRIDS[grid])
    with OffscreenRenderer(scenario.volume, scenario.scene, SIZE) as r:
        result = r.render()
    assert result.warnings == []
    assert shadow_iou(scenario, result) >= 0.97
    lit = result.focus_light[result.focus_mask]
    assert np.all((lit >= 0) & (lit <= 1))
    assert np.all(np.isnan(result.focus_light[~result.focus_mask]))
    # the shadow darkens the image: the diffuse and specular light are gone there
    shadow = scenario.slab_points(result.focus_points) & (result.focus_light < 0.5)
    lit_slab = scenario.slab_points(result.focus_points) & (result.focus_light > 0.5)
    grey = result.rgba[..., :3].mean(axis=-1)
    assert np.median(grey[shadow]) < 0.5 * np.median(grey[lit_slab])


def test_adaptive_sampling_recovers_what_a_coarse_step_misses() -> None:
    """At a 6-voxel shadow step, rays near the sphere's rim skip it (Fig 5.2a): refining the
    step 8 times within a band of the isovalue brings the shadow back."""
    scenario = sphere_over_slab()
    lighting = scenario.scene.lighting
    lighting.shadow_step = 6.0
    lighting.shadow_jitter = False
    scores = {}
    with OffscreenRenderer(scenario.volume, scenario.scene, SIZE) as r:
        for quality in (0.0, 0.1, 1.0):
            lighting.shadow_quality = quality
            scores[quality] = shadow_iou(scenario, r.render())
        builds = r.focus_context.shader_builds
    assert scores[0.0] < 0.96, scores
    assert scores[0.1] >= 0.97 and scores[1.0] >= 0.97, scores
    assert builds == 1  # the parameters are uniforms


@pytest.mark.parametrize(
    ("where", "position"),
    [
        ("outside the box, above", (40.0, 0.0, 120.0)),
        ("inside the box, above the sphere", (16.0, 0.0, 20.0)),
        ("between the sphere and the slab", (-4.0, 0.0, 0.0)),
    ],
)
def test_early_termination_changes_no_shadow(where, position) -> None:
    """A point light: stopping at the nearer of the light and the box exit gives the same
    shadow as marching all the way to the light, and both match the analytic one."""
    scenario = sphere_over_slab()
    scenario.point_light(np.array(position))
    layers = {}
    with OffscreenRenderer(scenario.volume, scenario.scene, SIZE) as r:
        for stop_at_box in (True, False):
            scenario.scene.lighting.shadow_box_exit = stop_at_box
            result = r.render()
            layers[stop_at_box] = result.focus_light
    assert np.array_equal(layers[True], layers[False], equal_nan=True)
    slab = scenario.slab_points(result.focus_points)
    truth = slab & scenario.analytic_shadow(result.focus_points)
    ours = slab & (layers[True] < 0.5)
    if where.startswith("between"):
        assert truth.sum() == 0 and ours.sum() == 0  # the sphere is behind the light
    else:
        assert iou(ours, truth) >= 0.97


def test_smooth_transitions_darken_with_each_occluding_layer() -> None:
    """Slab points behind 1, 2, 3 fins: with N = 5 the light falls to 1 - k/5; N = 1 is the
    hard shadow, lit or not."""
    volume, scene = fins_scene()
    with OffscreenRenderer(volume, scene, SIZE) as r:
        result = r.render()
        regions = fins_layers(result.focus_points)
        hard = result.focus_light
        scene.lighting.shadow_transition = 5
        soft = r.render().focus_light
    hit = np.isfinite(hard)
    assert set(np.unique(hard[hit])) <= {0.0, 1.0}
    medians = []
    for k, mask in regions.items():
        assert mask.sum() > 100
        assert np.all(hard[mask] == 0.0)
        assert np.abs(np.median(soft[mask]) - (1 - k / 5)) <= 0.01
        assert np.mean(np.abs(soft[mask] - (1 - k / 5)) <= 0.01) > 0.95
        medians.append(np.median(soft[mask]))
    assert medians[0] > medians[1] > medians[2]
    assert np.all((soft[hit] == 1.0) == (hard[hit] == 1.0))  # the same lit area


def test_jitter_is_stable_unless_animated() -> None:
    scenario = sphere_over_slab()
    lighting = scenario.scene.lighting
    lighting.shadow_step = 6.0
    lighting.shadow_quality = 0.0
    with OffscreenRenderer(scenario.volume, scenario.scene, SIZE) as r:
        still = [r.render().focus_light for _ in range(2)]
        lighting.shadow_jitter = False
        plain = r.render().focus_light
        lighting.shadow_jitter, lighting.shadow_jitter_animated = True, True
        moving = [r.render().focus_light for _ in range(2)]
    assert np.array_equal(still[0], still[1], equal_nan=True)
    assert not np.array_equal(still[0], plain, equal_nan=True)
    assert not np.array_equal(moving[0], moving[1], equal_nan=True)


def test_shadows_and_ao_off_leave_no_code_in_the_shader() -> None:
    """Off, the shader has no shadow ray and no occlusion (they cost nothing), and the image is
    the one of a renderer that never had them on."""
    scenario = sphere_over_slab()
    scene = scenario.scene
    scene.lighting.shadows = False
    scene.context.opacity_points = ((-40.0, 0.0), (-20.0, 0.02), (0.0, 0.02))
    with OffscreenRenderer(scenario.volume, scene.copy(), SIZE) as fresh:
        never = fresh.render(layers=False).rgba
        off_source = fragment_source(fresh)
    assert "fc_pixelRandom" not in off_source and "fc_ambientOcclusion" not in off_source
    with OffscreenRenderer(scenario.volume, scene, SIZE) as r:
        scene.lighting.shadows = scene.lighting.ao = True
        on_source = fragment_source(r)
        on = r.render(layers=False).rgba
        scene.lighting.shadows = scene.lighting.ao = False
        assert fragment_source(r) == off_source
        again = r.render(layers=False).rgba
    assert "fc_pixelRandom" in on_source and "fc_ambientOcclusion(g_srcColor, " in on_source
    assert np.array_equal(again, never)
    assert not np.array_equal(on, never)
