"""Hard cases: a zero gradient at the hit, anisotropic voxels, int16 CT and float data, a
2-voxel-thick volume, NaN voxels."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk import Volume
from fcvr_vtk.render import OffscreenRenderer, render_image
from fcvr_vtk.render.probes import analytic_eye_normals, angle_deg, eye_normals, ray_depth_error
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render


def assert_sane(result) -> None:
    """Finite layers, a visible focus, not a black frame."""
    assert np.all(np.isfinite(result.focus_depth) == result.focus_mask)
    assert result.focus_mask.sum() > 50
    assert result.rgba[result.focus_mask, :3].max() > 60


def test_zero_gradient_at_the_hit_gives_a_finite_colour() -> None:
    """Rays entering a plateau equal to the isovalue hit at the box face with no gradient."""
    a = np.full((24, 24, 24), 100.0, np.float32)
    a[0, 0, 0] = 0.0
    scene = sphere_scene()
    scene.focus.iso = 100.0
    scene.context.opacity_points = ((0.0, 0.0), (100.0, 0.0))
    result = render_image(Volume(a), scene, SIZE)
    assert_sane(result)
    lit = result.rgba[result.focus_mask, :3].astype(float)
    assert np.all(np.isfinite(lit)) and np.median(lit.max(axis=1)) > 100  # lit as if facing us


def test_anisotropic_sphere_shades_correctly() -> None:
    """1 x 1 x 5 mm voxels: the sphere stays round and its normals right."""
    volume = sphere_distance(48, 16.0, spacing=(1.0, 1.0, 5.0))
    with OffscreenRenderer(volume, sphere_scene(step=1.0), SIZE) as r:
        result = r.render()
        depth_err = ray_depth_error(result, np.zeros(3), 16.0)  # the sphere is centred at 0
        normals, result = eye_normals(r)
    hit = result.focus_mask
    err = angle_deg(normals[hit], analytic_eye_normals(result, np.zeros(3))[hit])
    # trilinear interpolation across 5 mm slices bends the distance field by ~0.2 mm
    assert np.median(depth_err) <= 0.05 * 5.0  # 5 % of the slice spacing
    assert np.median(err) <= 3.0, np.median(err)


@pytest.mark.parametrize("dtype", [np.int16, np.float64, np.uint8])
def test_integer_and_float_data(dtype) -> None:
    """A CT-like signed 16-bit sphere (-1000 HU outside, bone inside), float64, uint8."""
    d = sphere_distance(40, 12.0).array
    if dtype is np.uint8:
        a = np.clip(128 + 10 * d, 0, 255).astype(dtype)
        iso = 128.0
    else:
        a = np.clip(300 + 100 * d, -1000, 1500).astype(dtype)
        iso = 300.0
    scene = sphere_scene()
    scene.focus.iso = iso
    scene.context.opacity_points = ((-1000.0, 0.0), (1500.0, 0.0))
    result = render_image(Volume(a), scene, SIZE)
    assert_sane(result)
    assert result.warnings == []
    assert np.median(ray_depth_error(result, np.zeros(3) + (np.array(a.shape) - 1) / 2, 12.0)) < 0.1


def test_two_voxel_thick_volume() -> None:
    """A 32 x 32 x 2 slab (0 at k=0, 100 at k=1), seen from above: the mid-plane is the focus."""
    a = np.zeros((2, 32, 32), np.float32)
    a[1] = 100.0
    scene = sphere_scene()
    scene.focus.iso = 50.0
    scene.camera.elevation = -90.0  # from below: rays go from k=0 (below iso) to k=1
    scene.context.opacity_points = ((0.0, 0.0), (100.0, 0.0))
    result = render_image(Volume(a), scene, SIZE)
    assert_sane(result)
    z = result.focus_points[result.focus_mask][:, 2]
    assert np.allclose(z, 0.5, atol=0.05)


def test_nan_voxels_neither_nan_nor_black() -> None:
    volume = sphere_distance(40, 12.0)
    a = volume.array.copy()
    a[:, :, :6] = np.nan  # a NaN slab beside the sphere
    a[20, 20, 20] = np.nan  # and one voxel inside it
    a[5, 5, 5] = np.inf
    nan_volume = Volume(a, volume.spacing, volume.origin)
    scene = sphere_scene()
    scene.context.opacity_points = ((-30.0, 0.0), (-8.0, 0.0), (0.0, 0.05))
    result = render_image(nan_volume, scene, SIZE)
    assert_sane(result)
    assert any("non-finite" in w for w in result.warnings)
    clean = render_image(volume, scene, SIZE)
    assert np.abs(result.focus_mask.astype(int) - clean.focus_mask).sum() < 10
    assert np.all(np.isfinite(result.focus_diffuse.astype(float)))


def test_semi_transparent_focus_lets_the_ray_continue() -> None:
    """A red focus sphere at opacity 0.5 shows the blue context core behind it; opaque hides it."""
    volume = sphere_distance(40, 12.0)
    scene = sphere_scene(step=0.5)
    scene.focus.color, scene.focus.specular = (1.0, 0.0, 0.0), 0.0
    scene.context.color_points = ((0.0, 0.0, 0.0, 1.0), (12.0, 0.0, 0.0, 1.0))
    scene.context.opacity_points = ((-30.0, 0.0), (4.0, 0.0), (6.0, 0.5), (12.0, 0.5))
    with OffscreenRenderer(volume, scene, SIZE) as r:
        opaque = r.render(layers=False).rgba
        scene.focus.opacity = 0.5
        builds = r.focus_context.shader_builds
        half = r.render(layers=False).rgba
        assert r.focus_context.shader_builds == builds  # opacity is a uniform
    c = (SIZE[1] // 2, SIZE[0] // 2)
    assert opaque[c][2] <= 2 and opaque[c][0] > 100
    assert half[c][2] > 60 and half[c][0] > 40 and half[c][3] > 200


def test_gradient_opacity_modulation_renders() -> None:
    volume = sphere_distance(32, 10.0)
    scene = sphere_scene(step=0.5)
    scene.context.opacity_points = ((-30.0, 0.1), (0.0, 0.1))
    plain = render_image(volume, scene, SIZE).rgba.astype(float)
    scene.context.gradient_opacity = ((0.0, 0.0), (2.0, 1.0))
    result = render_image(volume, scene, SIZE)
    assert_sane(result)
    assert np.abs(result.rgba.astype(float) - plain).max() > 10


@pytest.mark.parametrize(
    "spacing, shape_ijk, radius",
    [((2.0, 1.0, 3.0), (24, 48, 16), 14.0), ((2.0, 1.0, 0.5), (33, 65, 49), 10.0)],
    ids=["46x47x45mm", "64x64x24mm"],
)
def test_direction_matrix_and_anisotropy_are_respected(spacing, shape_ijk, radius) -> None:
    """A sphere sampled on a rotated, anisotropic grid (axes turned 30° and 20°), in a nearly
    cubic box and in a strongly non-cubic one (64 x 64 x 24 mm: there the gradient carried to
    the eye with the texture-to-eye matrix instead of its inverse transpose is tilted): depth
    and normals still match the world-space sphere."""
    a, b = np.radians(30.0), np.radians(20.0)
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
    direction = rz @ rx
    spacing = np.asarray(spacing)
    origin = -direction @ (spacing * (np.array(shape_ijk) - 1) / 2)  # grid centred on 0
    grid = Volume(np.zeros(shape_ijk[::-1], np.float32), spacing, origin, direction)
    k, j, i = np.indices(shape_ijk[::-1])
    world = grid.index_to_world(np.stack([i, j, k], axis=-1).reshape(-1, 3))
    field = (radius - np.linalg.norm(world, axis=1)).reshape(shape_ijk[::-1]).astype(np.float32)
    volume = Volume(field, spacing, origin, direction)
    scene = sphere_scene(step=0.5)
    scene.camera.azimuth, scene.camera.elevation, scene.camera.zoom = 35.0, 25.0, 1.6
    with OffscreenRenderer(volume, scene, SIZE) as r:
        depth_err = ray_depth_error(r.render(), np.zeros(3), radius)
        normals, result = eye_normals(r)
    hit = result.focus_mask
    err = angle_deg(normals[hit], analytic_eye_normals(result, np.zeros(3))[hit])
    assert hit.sum() > 300
    assert np.median(depth_err) <= 0.15  # mm; trilinear bending across 3 mm voxels
    assert np.median(err) <= 3.0, np.median(err)
    assert np.percentile(err, 90) <= 6.0, np.percentile(err, 90)


def test_volume_longer_than_the_texture_limit_is_drawn_with_a_warning() -> None:
    """2100 slices (a whole-body CT at 0.5 mm has more) exceed llvmpipe's 2048-texel limit, where
    VTK alone draws nothing: a cylinder of radius 8 mm along k must still show, all along."""
    from fcvr_vtk.render.upload import max_3d_texture_size

    n = max_3d_texture_size() + 52
    y, x = np.mgrid[-11.5:12:1.0, -11.5:12:1.0]
    field = (8.0 - np.hypot(x, y)).astype(np.float32)
    volume = Volume(np.broadcast_to(field, (n, 24, 24)), spacing=(1.0, 1.0, 60.0 / n))
    scene = sphere_scene()
    scene.focus.iso = 0.0
    result = render_image(volume, scene, SIZE)
    assert any("3-D texture limit" in w and "one sample in 2" in w for w in result.warnings)
    assert_sane(result)
    z = result.focus_points[result.focus_mask][:, 2]
    assert z.min() < 5.0 and z.max() > 55.0, "the cylinder is not drawn over its whole length"


def test_fitting_to_the_texture_limit_keeps_the_geometry() -> None:
    from fcvr_vtk.render.upload import texture_bytes, upload_volume

    volume = Volume(np.arange(20 * 9 * 4, dtype=np.int16).reshape(20, 9, 4), spacing=(1, 2, 0.5))
    fitted, warnings = upload_volume(volume, limit=8)
    assert fitted.dimensions == (4, 5, 7) and fitted.spacing == (1.0, 4.0, 1.5)
    assert np.allclose(fitted.corners.max(axis=0), volume.corners.max(axis=0) - [0, 0, 0.5])
    assert fitted.array[1, 1, 0] == volume.array[3, 2, 0]  # exact samples, no blurring
    assert len(warnings) == 1 and "along j" in warnings[0] and "along k" in warnings[0]
    assert texture_bytes(volume, limit=8) == fitted.nbytes + 1024 * 16
    assert upload_volume(volume, limit=64) == (volume, [])
