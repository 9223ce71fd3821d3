"""Where the volume's box or VTK's cropping cuts the focus object: the cap at the box entry has
the face's normal, a crossing between the last sample and the exit face is found, and samples
VTK skips (cropping) are no part of the surface."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk import Volume
from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render.probes import angle_deg, eye_normals
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render


def cylinder(spacing=(1.0, 1.0, 1.0), shape_mm=(40.0, 40.0, 40.0), radius=12.0) -> Volume:
    """A solid cylinder along y (the default view's axis) through the whole box: the box's front
    and back faces cut it. Signed distance to its side, positive inside."""
    spacing = np.asarray(spacing, float)
    axes = [np.arange(int(round(e / s)) + 1) * s - e / 2 for e, s in zip(shape_mm, spacing)]
    x, _, z = np.meshgrid(*axes, indexing="ij")
    field = (radius - np.hypot(x, z)).astype(np.float32)
    return Volume.from_array(field, spacing=spacing, origin=[a[0] for a in axes], order="xyz")


def cut_scene(shading: str = "phong"):
    scene = sphere_scene(step=1.0)
    scene.context.opacity_points = ((-30.0, 0.0), (30.0, 0.0))
    focus = scene.focus
    focus.shading = shading
    scene.lighting.direction = (0.0, 0.0, 1.0)  # a headlight
    focus.color, focus.ambient, focus.diffuse, focus.specular = (1.0, 1.0, 1.0), 0.15, 0.6, 0.2
    focus.bands, focus.outline = 4, 0.3
    return scene


@pytest.mark.parametrize("shading", ["phong", "cel"])
def test_the_cap_where_the_box_cuts_the_object_is_lit_as_the_face(shading) -> None:
    """Seen head-on under a headlight the cap faces the light: ambient + diffuse (+ specular)."""
    scene = cut_scene(shading)
    scene.camera.parallel = True
    with OffscreenRenderer(cylinder(), scene, SIZE) as r:
        result = r.render(layers=False)
    h, w = SIZE[1], SIZE[0]
    centre = result.rgba[h // 2 - 8 : h // 2 + 8, w // 2 - 8 : w // 2 + 8, :3].astype(float)
    expected = 255 * (0.15 + 0.6 + (0.2 if shading == "phong" else 0.0))
    assert np.all(np.abs(centre - expected) <= 3.0), (centre.min(), centre.max(), expected)


def test_the_cap_normal_is_the_face_normal_in_a_non_cubic_oblique_box() -> None:
    """64 x 64 x 24 mm, 1 x 2 x 0.5 mm voxels, a direction matrix and an oblique view: the cap's
    shaded normal is the entry face's, carried to the eye with the inverse transpose."""
    volume = cylinder(spacing=(1.0, 2.0, 0.5), shape_mm=(64.0, 64.0, 24.0), radius=10.0)
    c, s = np.cos(np.radians(20)), np.sin(np.radians(20))
    direction = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])  # rotated about y
    volume = Volume(volume.array, volume.spacing, volume.origin, direction)
    scene = cut_scene()
    scene.camera.azimuth, scene.camera.elevation = 25.0, 15.0
    with OffscreenRenderer(volume, scene, SIZE) as r:
        normals, result = eye_normals(r)
    g = result.view
    up = g.view_up - (g.view_up @ g.direction) * g.direction
    up /= np.linalg.norm(up)
    rot = np.stack([np.cross(g.direction, up), up, -g.direction])  # world -> eye
    face = rot @ (direction @ np.array([0.0, -1.0, 0.0]))  # the front (j = 0) face, outwards
    points = result.focus_points - np.asarray(volume.origin)
    index_j = (np.linalg.inv(direction) @ points.reshape(-1, 3).T)[1].reshape(points.shape[:2])
    cap = result.focus_mask & (np.abs(index_j) < 0.05)  # hits on the j = 0 face
    assert cap.sum() > 200
    err = angle_deg(normals[cap], np.broadcast_to(face, normals[cap].shape))
    assert np.median(err) <= 2.0 and np.percentile(err, 95) <= 4.0


def test_a_crossing_between_the_last_sample_and_the_exit_face_is_found() -> None:
    """A slab touching the far face of the box, thinner than the ray step: the sample loop never
    lands in it, the test at the exit face finds it on every ray."""
    n = 32
    j = np.arange(n, dtype=np.float32)
    field = np.broadcast_to(j[None, :, None] - (n - 1) + 0.4, (n, n, n)).copy()  # y = far face - 0.4
    volume = Volume.from_array(field, order="xyz")
    scene = cut_scene()
    scene.focus.iso = 0.0
    scene.sampling.step = 2.0
    scene.camera.parallel = True
    with OffscreenRenderer(volume, scene, SIZE) as r:
        result = r.render()
    footprint = result.rgba[..., 3] > 0  # the box's far face, seen through the empty volume
    assert footprint.sum() > 0.2 * footprint.size
    assert np.all(result.focus_mask[footprint])
    depth_mm = result.focus_points[footprint][:, 1] - volume.origin[1]
    assert np.all(np.abs(depth_mm - (n - 1.4)) <= 0.05)


def test_samples_vtk_skips_are_no_part_of_the_focus() -> None:
    """VTK's cropping (g_skip) keeps the half x > 0 of the sphere: the focus is not found in
    the cropped half, and where the crop plane cuts the sphere the ray enters a cap."""
    volume = sphere_distance(48, 16.0)
    scene = sphere_scene(step=0.5)
    scene.context.opacity_points = ((-30.0, 0.0), (30.0, 0.0))
    with OffscreenRenderer(volume, scene, SIZE) as r:
        whole = r.render().focus_mask
        mapper = r.focus_context.mapper
        lo, hi = volume.bounds[0::2], volume.bounds[1::2]
        mapper.SetCroppingRegionPlanes(0.0, hi[0], lo[1], hi[1], lo[2], hi[2])
        mapper.SetCroppingRegionFlagsToSubVolume()
        mapper.CroppingOn()
        result = r.render()
    cropped = result.focus_mask
    x = result.focus_points[..., 0]
    assert 0.4 * whole.sum() < cropped.sum() < 0.6 * whole.sum()
    assert np.nanmin(x[cropped]) >= -0.6  # within a step of the crop plane
