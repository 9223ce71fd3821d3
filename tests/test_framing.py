"""Framing the view on the visible content (fcvr_vtk.framing): the content box on the scan's
grid (identity, mirrored, oblique, a thin slab), stray voxels ignored, and a fit that puts the
farthest corner at FILL of the view — checked through VTK's own projection matrix."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera, to_vtk_camera, view_geometry, volume_view
from fcvr_vtk.framing import FILL, content_corners, content_frame
from fcvr_vtk.scene import Scene


def _cube_scene(iso=0.5):
    scene = Scene()
    scene.context.opacity_points = ((0.0, 0.0), (1.0, 0.0))  # only the focus is visible
    scene.focus.iso = iso
    return scene


def _cube(direction=None):
    """A 13³-voxel cube of ones (i 14..26, j 24..36, k 34..46) in a 64³ box of zeros."""
    values = np.zeros((64, 64, 64), np.float32)
    values[34:47, 24:37, 14:27] = 1.0
    return Volume(values, origin=(-10.0, 5.0, 2.0), direction=direction)


def _rotation(axis, degrees):
    t = math.radians(degrees)
    c, s = math.cos(t), math.sin(t)
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.array(
        [
            [c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
            [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
            [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)],
        ]
    )


@pytest.mark.parametrize(
    "direction",
    [None, np.diag([-1.0, 1.0, 1.0]), _rotation((1, 2, 3), 35.0)],
    ids=["identity", "mirrored", "oblique"],
)
def test_the_content_box_is_the_visible_voxels_box_on_the_grid(direction):
    volume = _cube(direction=direction)
    corners = content_corners(volume, _cube_scene())
    expected = volume.index_to_world(
        np.array([[a, b, c] for a in (14, 26) for b in (24, 36) for c in (34, 46)], float)
    )
    assert np.allclose(np.sort(corners, axis=0), np.sort(expected, axis=0), atol=1e-9)


def test_stray_voxels_do_not_widen_the_box_and_nothing_visible_frames_the_whole_box():
    volume = _cube()
    noisy = volume.array.copy()
    for k, j, i in ((3, 50, 60), (60, 3, 10), (10, 60, 3), (50, 10, 55), (1, 1, 1)):
        noisy[k, j, i] = 1.0  # single bright voxels in the air, one per slice
    noisy_volume = Volume(noisy, spacing=volume.spacing, origin=volume.origin)
    box = content_corners(noisy_volume, _cube_scene())
    assert np.allclose(np.ptp(box, axis=0), 12.0)
    assert np.allclose(content_corners(volume, _cube_scene(iso=5.0)), volume.corners)


def test_context_opacity_counts_as_visible():
    volume = _cube()
    scene = _cube_scene(iso=5.0)  # no focus hit
    scene.context.opacity_points = ((0.0, 0.0), (0.5, 0.0), (1.0, 0.05))
    assert np.allclose(np.ptp(content_corners(volume, scene), axis=0), 12.0)
    scene.context.opacity_scale = 0.0
    assert np.allclose(content_corners(volume, scene), volume.corners)


def _ndc(corners, geometry, aspect=1.0):
    """Normalised device coordinates of ``corners`` under VTK's projection."""
    cam = to_vtk_camera(geometry)
    cam.SetClippingRange(0.01, 1e5)
    m = cam.GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0)
    mat = np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)])
    h = np.c_[corners, np.ones(len(corners))] @ mat.T
    return h[:, :2] / h[:, 3:4]


@pytest.mark.parametrize("aspect", [1.0, 0.6])
@pytest.mark.parametrize("parallel", [False, True])
@pytest.mark.parametrize("azimuth, elevation", [(0, 0), (90, 0), (30, 20), (0, 90), (200, -50)])
def test_the_fit_puts_the_farthest_corner_at_fill(parallel, azimuth, elevation, aspect):
    """A strongly non-cubic slab (96 × 96 × 3 voxels, oblique): every corner projects within
    FILL of the view (a square one, a tall one) and the farthest exactly at FILL — through
    VTK's matrix, not our maths."""
    slab = np.ones((3, 96, 96), np.float32)
    volume = Volume(slab, spacing=(1.0, 0.8, 2.0), direction=_rotation((0, 1, 1), 25.0))
    scene = Scene()
    scene.focus.iso = 0.5
    corners = content_corners(volume, scene)
    camera = Camera(azimuth, elevation, 1.0, parallel)
    center, radius = content_frame(corners, camera, aspect)
    ndc = np.abs(_ndc(corners, view_geometry(camera, np.array(center), radius), aspect))
    assert ndc.max() == pytest.approx(FILL, abs=1e-6)
    if aspect == 1.0:  # the box framing is looser: the slab fills less of the view
        box = np.abs(_ndc(corners, volume_view(camera, volume)))
        assert box.max() < ndc.max()


def test_the_scene_camera_frame_drives_the_view_and_round_trips():
    scene = Scene()
    scene.camera.frame = (1.0, 2.0, 3.0, 4.0)
    again = Scene.from_json(scene.to_json())
    assert again.camera.frame == (1.0, 2.0, 3.0, 4.0)
    g = volume_view(again.camera, _cube())
    assert np.allclose(g.focal_point, (1, 2, 3)) and g.parallel_scale == 4.0
    old = scene.to_dict()
    old["version"] = 3
    del old["camera"]["frame"]
    assert Scene.from_dict(old).camera.frame == ()
    with pytest.raises(ValueError, match="radius"):
        scene.camera.frame = (0.0, 0.0, 0.0, 0.0)
