"""The window's camera: the view opens framed on the visible content (an MR head in its box
of air, a thin slab), the anatomical views and parallel projection from the View menu."""

from __future__ import annotations

import os

import numpy as np
import pytest

from app_fixtures import shown_window

pytestmark = [pytest.mark.gui, pytest.mark.render]

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


def _coverage(window) -> tuple[float, float]:
    """The share of the view's width and height the drawn (non-black) pixels span."""
    window.view.render()
    shot = window.view.screenshot(return_img=True).astype(int)
    drawn = shot.max(axis=-1) > 12
    rows, cols = np.flatnonzero(drawn.any(axis=1)), np.flatnonzero(drawn.any(axis=0))
    assert rows.size and cols.size, "nothing drawn"
    h, w = drawn.shape
    return (cols[-1] - cols[0] + 1) / w, (rows[-1] - rows[0] + 1) / h


def _mr_head(shared_data):
    """The shared MR head (160 × 232 × 160, 1 × 0.9 × 0.9 mm) at half resolution (≤ 96³ voxels
    per axis in tests): 80 × 116 × 80."""
    from fcvr_vtk import Volume
    from fcvr_vtk.io import load

    full = load(shared_data / "mr-head-nifti-with-masks" / "MR.nii.gz")
    return Volume(
        np.ascontiguousarray(full.array[::2, ::2, ::2]),
        spacing=np.asarray(full.spacing) * 2,
        origin=full.origin,
        direction=full.direction,
        modality="MR",
    )


def _slab():
    """A thin slab: a 90 × 90 × 3 mm plate of bone in a 96 × 96 × 24 box of air, off centre."""
    from fcvr_vtk import Volume

    values = np.full((24, 96, 96), -1000.0, np.float32)
    values[2:5, 3:93, 3:93] = 700.0
    return Volume(values, spacing=(1.0, 1.0, 1.0), modality="CT")


@pytest.mark.parametrize("which", ["mr-head", "slab"])
def test_the_view_opens_filling_the_view_with_the_content(qtbot, shared_data, which):
    volume = _mr_head(shared_data) if which == "mr-head" else _slab()
    window = shown_window(qtbot, volume, size=(1100, 700))
    width, height = _coverage(window)
    assert max(width, height) >= 0.5, (width, height)
    # what the window did before: frame the whole box
    window.scene.camera.frame = ()
    box_width, box_height = _coverage(window)
    assert max(box_width, box_height) < max(width, height)
    for name in ("Left", "Superior", "Posterior"):
        action = next(a for a in window.findChildren(type(window.parallel_action)) if a.text() == name)
        action.trigger()
        assert max(_coverage(window)) >= 0.5, name


def test_anatomical_views_and_parallel_projection_edit_the_scene_camera(qtbot):
    window = shown_window(qtbot, size=(640, 480))
    views = {a.text(): a for a in window.findChildren(type(window.parallel_action))}
    views["Left"].trigger()
    camera = window.scene.camera
    assert (camera.azimuth, camera.elevation, camera.zoom) == (90.0, 0.0, 1.0) and camera.frame
    vtk_camera = window.view.renderer.GetActiveCamera()
    eye = np.subtract(vtk_camera.GetPosition(), vtk_camera.GetFocalPoint())
    assert eye[0] > 0 and abs(eye[0]) > 10 * max(abs(eye[1]), abs(eye[2])), "not from the patient's left (+x)"
    views["Superior"].trigger()
    eye = np.subtract(vtk_camera.GetPosition(), vtk_camera.GetFocalPoint())
    assert eye[2] > 10 * max(abs(eye[0]), abs(eye[1])), "not from above the head (+z)"
    window.parallel_action.trigger()
    assert window.scene.camera.parallel and vtk_camera.GetParallelProjection()
    window.scene.camera.parallel = False  # from the console: the menu follows
    assert not window.parallel_action.isChecked()
