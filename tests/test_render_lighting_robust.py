"""Shadows and ambient occlusion on the renderer's hard cases: awkward lights (on the surface,
inside the volume, along and across the view), a plateau at the isovalue, 1 x 1 x 5 mm voxels,
mirrored and oblique grids, NaN voxels. Never NaN, never a black focus."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk import Volume
from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render.shadow_probes import grid_volume
from render_fixtures import SIZE, rotation, sphere_scene

pytestmark = pytest.mark.render


def lit_scene():
    scene = sphere_scene(step=0.5)
    scene.context.opacity_points = ((-30.0, 0.0), (-8.0, 0.02), (0.0, 0.05))
    scene.lighting.shadows = scene.lighting.ao = True
    scene.lighting.shadow_transition = 3
    return scene


def assert_lit_and_finite(result) -> None:
    hit = result.focus_mask
    assert hit.sum() > 50
    light = result.focus_light
    assert np.all(np.isfinite(light[hit])) and np.all(np.isnan(light[~hit]))
    assert np.all((light[hit] >= 0.0) & (light[hit] <= 1.0))
    assert np.all(np.isfinite(result.focus_depth[hit]))
    assert result.rgba[hit, :3].max() > 60  # not a black focus
    assert np.all(result.focus_diffuse[hit, 3] == 255)


@pytest.mark.parametrize(
    ("light", "direction", "distance"),
    [
        ("point", (0.0, 0.0, 1.0), 16.0),  # on the sphere, where the view axis meets it
        ("point", (0.3, 0.2, 1.0), 0.0),  # at the centre, inside the focus
        ("point", (1.0, 0.0, 0.0), 20.0),  # inside the box, beside the sphere
        ("directional", (0.0, 0.0, 1.0), 500.0),  # along the view
        ("directional", (1.0, 0.0, 0.0), 500.0),  # across the view
    ],
)
def test_awkward_lights(light, direction, distance) -> None:
    scene = lit_scene()
    scene.lighting.light, scene.lighting.direction = light, direction
    scene.lighting.distance = distance
    with OffscreenRenderer(sphere_distance(40, 12.0), scene, SIZE) as r:
        result = r.render()
    assert_lit_and_finite(result)
    if distance == 0.0:  # a light inside the focus reaches no point of its outside
        assert np.all(result.focus_light[result.focus_mask] == 0.0)


def test_light_across_the_view_lights_one_half_of_the_sphere() -> None:
    """From the right: the right third of the disc is lit, the left third faces away (its own
    shadow, 0), and the image is brighter on the right."""
    scene = lit_scene()
    scene.lighting.direction = (1.0, 0.0, 0.0)
    with OffscreenRenderer(sphere_distance(40, 12.0), scene, SIZE) as r:
        result = r.render()
    hit = result.focus_mask
    cols = np.nonzero(hit.any(axis=0))[0]
    third = len(cols) // 3
    left, right = hit.copy(), hit.copy()
    left[:, cols[third]:] = False
    right[:, : cols[-third]] = False
    assert np.all(result.focus_light[left] == 0.0) and np.all(result.focus_light[right] == 1.0)
    grey = result.rgba[..., :3].astype(float).mean(-1)
    assert grey[right].mean() > 1.3 * grey[left].mean()


def test_plateau_at_the_isovalue() -> None:
    a = np.full((24, 24, 24), 100.0, np.float32)
    a[0, 0, 0] = 0.0
    scene = lit_scene()
    scene.focus.iso = 100.0
    scene.context.opacity_points = ((0.0, 0.0), (100.0, 0.1))
    with OffscreenRenderer(Volume(a), scene, SIZE) as r:
        assert_lit_and_finite(r.render())


@pytest.mark.parametrize(
    "grid",
    [
        {"spacing": (1.0, 1.0, 5.0), "dims": (48, 48, 10)},
        {
            "direction": rotation((1, 2, 0.5), 35.0),
            "spacing": (2.0, 1.0, 3.0),
            "dims": (24, 48, 16),
        },
    ],
    ids=["1x1x5mm", "oblique"],
)
def test_anisotropic_and_oblique_grids(grid) -> None:
    def field(p):
        return 12.0 - np.linalg.norm(p, axis=1)

    volume = grid_volume(field, grid["dims"], grid["spacing"], grid.get("direction"))
    with OffscreenRenderer(volume, lit_scene(), SIZE) as r:
        result = r.render()
    assert_lit_and_finite(result)
    # the default light is up and to the left: the lower right of the sphere is in its own shadow
    light = result.focus_light
    hit = result.focus_mask
    rows, cols = np.nonzero(hit)
    above = np.arange(SIZE[1])[:, None] < rows.mean()
    upper_left = hit & above & (np.arange(SIZE[0]) < cols.mean())
    assert np.mean(light[upper_left] == 1.0) > 0.9


def test_nan_voxels() -> None:
    volume = sphere_distance(40, 12.0)
    a = volume.array.copy()
    a[:, :, :6] = np.nan
    a[20, 20, 20] = np.nan
    a[5, 5, 5] = np.inf
    scene = lit_scene()
    with OffscreenRenderer(Volume(a, volume.spacing, volume.origin), scene, SIZE) as r:
        result = r.render()
    assert_lit_and_finite(result)
    assert any("non-finite" in w for w in result.warnings)
