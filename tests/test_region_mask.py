"""A label mask as the focus region: the brain mask of the MR head selects the brain as focus;
the focus depth is NaN outside the mask's projection (VTK's own camera projects the mask's
voxels), every hit lies in the mask, and the mask's grid in another index order (the head's
masks are written with two axes flipped) or a coarser volume grid are handled exactly."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.errors import FcvrError
from fcvr_vtk.io import load
from fcvr_vtk.region import RegionMask
from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.scene import Region, Scene
from skimage.morphology import binary_dilation, disk

pytestmark = pytest.mark.render

SIZE = (96, 96)
STRIDE = 3  # 54 x 78 x 54 voxels of the 160 x 232 x 160 head, on the mask's own voxel centres


def _strided(volume: Volume) -> Volume:
    return Volume(np.ascontiguousarray(volume.array[::STRIDE, ::STRIDE, ::STRIDE]),
                  np.multiply(volume.spacing, STRIDE), volume.origin, volume.direction)


def _mask_projection(renderer, points: np.ndarray, spacing_px: float) -> np.ndarray:
    """The pixels the world ``points`` fall in through ``renderer``'s VTK camera, grown by a
    disc of ``spacing_px`` pixels (a voxel's footprint)."""
    w, h = SIZE
    m = renderer.renderer.GetActiveCamera().GetCompositeProjectionTransformMatrix(w / h, -1, 1)
    world_to_ndc = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    clip = np.c_[points, np.ones(len(points))] @ world_to_ndc.T
    ndc = clip[:, :2] / clip[:, 3:]
    cols = np.clip(((ndc[:, 0] + 1) / 2 * w).astype(int), 0, w - 1)
    rows = np.clip(((1 - ndc[:, 1]) / 2 * h).astype(int), 0, h - 1)
    image = np.zeros((h, w), bool)
    image[rows, cols] = True
    return binary_dilation(image, disk(int(np.ceil(spacing_px))))


def test_the_brain_mask_selects_the_brain_as_focus(shared_data) -> None:
    folder = shared_data / "mr-head-nifti-with-masks"
    head = _strided(load(folder / "MR.nii.gz"))
    mask_path = folder / "masks" / "Brain.nrrd"
    scene = Scene()
    scene.focus.iso = 150.0
    scene.context.opacity_points = ((0.0, 0.0), (512.0, 0.0))
    scene.camera.azimuth, scene.camera.elevation = 30.0, 20.0
    with OffscreenRenderer(head, scene, SIZE) as r:
        whole = r.render()
        scene.region.kind = "mask"
        scene.region.mask = str(mask_path)
        brain = r.render()
        mask = r.focus_context.region_mask
        k, j, i = np.nonzero(mask.inside)
        inside_world = head.index_to_world(np.c_[i, j, k].astype(float))
        # the view's height in mm at the focal point; a voxel spans this many pixels there
        view = r.view
        height = 2 * np.tan(np.radians(view.view_angle) / 2) * np.linalg.norm(
            view.position - view.focal_point)
        voxel_px = max(head.spacing) * SIZE[1] / height
        projection = _mask_projection(r, inside_world, 1.5 * voxel_px)
    assert brain.warnings == []
    hits, hits_whole = np.isfinite(brain.focus_depth), np.isfinite(whole.focus_depth)
    assert (hits_whole & ~projection).sum() > 300  # without the mask the scalp is the focus
    assert hits.sum() > 0.3 * projection.sum()
    assert not hits[~projection].any()
    assert np.all(np.isnan(brain.focus_depth[~projection]))
    # every hit lies in the mask (within a voxel of its border)
    d = mask.distance(brain.focus_points[hits])
    assert np.all(d <= max(head.spacing))


def test_a_mask_on_the_same_lattice_in_another_index_order_is_taken_exactly() -> None:
    rng = np.random.default_rng(4)
    labels = rng.integers(0, 3, (6, 7, 8)).astype(np.uint8)  # [k, j, i]
    volume = Volume(np.zeros((6, 7, 8), np.float32), (1.0, 2.0, 0.5), (10.0, -4.0, 2.0), np.eye(3))
    # the same voxels written with i and j reversed (as the MR head's masks are)
    flipped = Volume(labels[:, ::-1, ::-1].copy(), (1.0, 2.0, 0.5),
                     (10.0 + 7 * 1.0, -4.0 + 6 * 2.0, 2.0), np.diag([-1.0, -1.0, 1.0]))
    mask = RegionMask(flipped, volume, labels=(2,))
    assert np.array_equal(mask.inside, labels == 2)
    # the signed distance: < 0 exactly at the inside voxels, half a voxel at the border
    assert np.array_equal(mask.sdf < 0, labels == 2)
    assert np.all(np.abs(mask.sdf[labels == 2]) >= 0.25)
    with pytest.raises(FcvrError, match="no labels 7 inside the volume"):
        RegionMask(flipped, volume, labels=(7,))


def test_a_mask_that_cannot_be_read_is_a_warning_and_no_region(tmp_path) -> None:
    volume = Volume(np.zeros((8, 8, 8), np.float32), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0), np.eye(3))
    scene = Scene(region=Region(kind="mask", mask=str(tmp_path / "missing.nrrd")))
    with OffscreenRenderer(volume, scene, (16, 16)) as r:
        result = r.render(layers=False)
    assert any("cannot read the region mask" in w and "region is off" in w
               for w in result.warnings)
