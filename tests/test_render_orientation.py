"""The rendered image shows the patient the anatomical way round, whatever the scan's direction
matrix (mirrored ones too): the default view from the front (anterior) with the head up, the
patient's left on the image's right; azimuth 90 looks from the patient's left, elevation 90 from
above the head."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.render import render_image
from fcvr_vtk.scene import Scene

pytestmark = pytest.mark.render

N, SPACING = 40, 2.0
#: a marker in the patient's left (+x), anterior (-y), superior (+z) octant, mm from the centre
MARKER = np.array([24.0, -20.0, 24.0])

DIRECTIONS = {
    "axial LPS": np.eye(3),
    "NIfTI RAS flips": np.diag([-1.0, -1.0, 1.0]),
    "sagittal (the four-position MR)": np.array([[0, 0, -1], [1, 0, 0], [0, -1, 0]], float),
    # mirrored grids (determinant -1), one per axis: FSL's radiological LAS NIfTI flips i
    "i mirrored (LAS NIfTI)": np.diag([-1.0, 1.0, 1.0]),
    "j mirrored": np.diag([1.0, -1.0, 1.0]),
    "k mirrored (slices head first)": np.diag([1.0, 1.0, -1.0]),
}


def _phantom(direction: np.ndarray) -> Volume:
    """A central ball and a small ball at :data:`MARKER`, in world space, on the given grid."""
    origin = -direction @ np.full(3, SPACING * (N - 1) / 2)  # centred on the world origin
    ijk = np.stack(np.meshgrid(*[np.arange(N)] * 3, indexing="ij"), axis=-1) * SPACING
    world = origin + ijk @ direction.T
    values = np.zeros((N, N, N), np.float32)
    values[np.linalg.norm(world, axis=-1) < 14] = 100.0
    values[np.linalg.norm(world - MARKER, axis=-1) < 8] = 100.0
    array = values.transpose(2, 1, 0).copy()  # [k, j, i]
    return Volume.from_array(array, spacing=(SPACING,) * 3, origin=origin, direction=direction)


def _marker_offset(volume: Volume, azimuth: float, elevation: float) -> np.ndarray:
    """(right, up) in pixels from the image centre to the marker: the focus pixels farthest
    from the centre of all focus pixels."""
    scene = Scene()
    scene.focus.iso = 50.0
    scene.context.opacity_points = ((0.0, 0.0), (100.0, 0.0))
    scene.camera.azimuth, scene.camera.elevation = azimuth, elevation
    depth = render_image(volume, scene, size=(96, 96)).focus_depth
    rows, cols = np.nonzero(np.isfinite(depth))
    r, c = rows - rows.mean(), cols - cols.mean()
    far = np.hypot(r, c) > np.percentile(np.hypot(r, c), 90)
    return np.array([c[far].mean(), -r[far].mean()])  # row 0 is the image's top


@pytest.mark.parametrize("name", DIRECTIONS)
def test_the_patient_is_seen_the_anatomical_way_round(name):
    volume = _phantom(DIRECTIONS[name])
    right, up = _marker_offset(volume, 0, 0)
    assert right > 8 and up > 8  # patient's left on the right, head up
    right, up = _marker_offset(volume, 90, 0)
    assert right < -8 and up > 8  # from the patient's left: anterior on the image's left
    right, up = _marker_offset(volume, 0, 90)
    assert right > 8 and up < -8  # from above the head, anterior at the bottom
