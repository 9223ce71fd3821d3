"""A mirrored grid (direction determinant −1) renders like its right-handed twin everywhere:
``render_image``, a pyvista plotter, ``fcvr render`` and the window (issue 7's reproduction:
VTK's ray caster drew it as nothing or as the first and last slices)."""

from __future__ import annotations

import os

import numpy as np
import pytest

from fcvr_vtk import Volume, offscreen
from fcvr_vtk.render import add_focus_context, render_image

from conftest import sphere_distance
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render

#: the issue's failing directions (one or three axes flipped) and the one that worked
MIRRORS = {
    "j flipped": np.diag([1.0, -1.0, 1.0]),
    "i flipped": np.diag([-1.0, 1.0, 1.0]),
    "all flipped": np.diag([-1.0, -1.0, -1.0]),
}


def _on_grid(direction: np.ndarray) -> Volume:
    """The issue's reproduction: the sphere's samples under another direction matrix."""
    base = sphere_distance(40, 12.0)
    return Volume.from_array(
        base.array, spacing=base.spacing, origin=base.origin, direction=direction
    )


def _coverage(rgb: np.ndarray) -> float:
    return float((np.asarray(rgb)[..., :3].max(axis=-1) > 8).mean())


@pytest.fixture(scope="module")
def identity_coverage() -> float:
    return _coverage(render_image(_on_grid(np.eye(3)), sphere_scene(), SIZE, layers=False).rgba)


def test_right_handed_twin_keeps_every_voxel_in_place() -> None:
    rng = np.random.default_rng(7)
    array = rng.normal(size=(5, 6, 7)).astype(np.float32)
    swap = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 1.0]])  # i and j exchanged: a mirror too
    for direction in (*MIRRORS.values(), swap):
        v = Volume.from_array(
            array, spacing=(0.5, 1.5, 3.0), origin=(4, -2, 9), direction=direction
        )
        twin = v.right_handed()
        assert v.mirrored and not twin.mirrored and np.linalg.det(twin.direction) > 0
        ijk = np.stack(np.meshgrid(*map(np.arange, v.dimensions), indexing="ij"), -1).reshape(-1, 3)
        at = np.rint(twin.world_to_index(v.index_to_world(ijk))).astype(int)
        assert np.allclose(twin.index_to_world(at), v.index_to_world(ijk))  # same positions...
        assert np.array_equal(  # ... holding the same values
            twin.array[at[:, 2], at[:, 1], at[:, 0]], array[ijk[:, 2], ijk[:, 1], ijk[:, 0]]
        )
        assert v.right_handed() is twin and twin.right_handed() is twin
        assert np.array_equal(v.array, array) and np.array_equal(v.direction, direction)
    # the swap: no single reversal gives the identity; of the tied i and j, j (the slower)
    assert np.array_equal(v.right_handed().direction, [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    j_flipped = Volume.from_array(array, direction=MIRRORS["j flipped"])
    assert np.array_equal(j_flipped.right_handed().direction, np.eye(3))
    plain = Volume.from_array(array)
    assert not plain.mirrored and plain.right_handed() is plain


@pytest.mark.parametrize("name", MIRRORS)
def test_render_image_draws_the_mirrored_sphere(name, identity_coverage) -> None:
    result = render_image(_on_grid(MIRRORS[name]), sphere_scene(), SIZE, layers=False)
    assert identity_coverage > 0.1
    assert abs(_coverage(result.rgba) - identity_coverage) <= 0.01 * identity_coverage


def test_plotter_draws_the_mirrored_sphere(identity_coverage) -> None:
    offscreen.prefer_egl()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=SIZE)
    plotter.background_color = "black"
    add_focus_context(plotter, _on_grid(MIRRORS["j flipped"]), sphere_scene())
    plotter.show(auto_close=False)
    shot = plotter.screenshot(return_img=True)
    plotter.close()
    assert abs(_coverage(shot) - identity_coverage) <= 0.01 * identity_coverage


def test_fcvr_render_draws_a_mirrored_file(tmp_path) -> None:
    """An NRRD whose ``space directions`` flip one axis, as the issue's MR scan had."""
    import matplotlib.image
    import SimpleITK as sitk

    from fcvr_vtk.cli import main

    coverage = {}
    for name, direction in (("identity", np.eye(3)), ("mirrored", MIRRORS["j flipped"])):
        v = _on_grid(direction)
        image = sitk.GetImageFromArray(v.array)
        image.SetSpacing(v.spacing)
        image.SetOrigin(v.origin)
        image.SetDirection(direction.ravel().tolist())
        path, out = tmp_path / f"{name}.nrrd", tmp_path / f"{name}.png"
        sitk.WriteImage(image, str(path))
        size = [str(n) for n in SIZE]
        assert main(["render", str(path), "--size", *size, "--iso", "0", "-o", str(out)]) == 0
        coverage[name] = _coverage(matplotlib.image.imread(out)[..., :3] * 255)
    assert coverage["identity"] > 0.1
    assert abs(coverage["mirrored"] - coverage["identity"]) <= 0.01 * coverage["identity"]


@pytest.mark.gui
@pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (run under Xvfb)")
def test_window_draws_the_mirrored_sphere(qtbot) -> None:
    from fcvr_app.window import MainWindow

    coverage = {}
    for name, direction in (("identity", np.eye(3)), ("mirrored", MIRRORS["all flipped"])):
        w = MainWindow(_on_grid(direction), sphere_scene())
        w.resize(480, 360)
        qtbot.addWidget(w)
        w.show()
        qtbot.waitExposed(w)
        w.view.render()
        coverage[name] = _coverage(w.view.screenshot(return_img=True))
        w.close()
    assert coverage["identity"] > 0.05
    assert abs(coverage["mirrored"] - coverage["identity"]) <= 0.01 * coverage["identity"]


def _world_samples(image) -> np.ndarray:
    """(x, y, z, value) of every point of a ``vtkImageData``, sorted."""
    from vtkmodules.util import numpy_support

    n = image.GetNumberOfPoints()
    points = np.array([image.GetPoint(p) for p in range(n)])  # VTK's own index -> world mapping
    values = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).astype(float)
    samples = np.c_[np.round(points, 6), values]
    return samples[np.lexsort(samples.T[::-1])]


def test_the_gpu_copy_of_a_mirrored_grid_holds_its_voxels_where_they_are() -> None:
    """Fitted to a small 3-D texture limit too: every k-th sample, then the right-handed twin."""
    from fcvr_vtk.render.upload import upload_image, upload_volume

    array = np.arange(20 * 9 * 4, dtype=np.int16).reshape(20, 9, 4)
    for direction in MIRRORS.values():
        volume = Volume(array, spacing=(1, 2, 0.5), origin=(3, -4, 5), direction=direction)
        for limit in (64, 8):
            image, _ = upload_image(volume, limit=limit)
            assert image.GetDirectionMatrix().Determinant() > 0
            fitted, _ = upload_volume(volume, limit=limit)  # the samples it keeps, as stored
            ijk = np.stack(np.meshgrid(*map(np.arange, fitted.dimensions), indexing="ij"), -1)
            ijk = ijk.reshape(-1, 3)
            expected = np.c_[
                np.round(fitted.index_to_world(ijk), 6),
                fitted.array[ijk[:, 2], ijk[:, 1], ijk[:, 0]],
            ]
            assert np.array_equal(_world_samples(image), expected[np.lexsort(expected.T[::-1])])


def test_a_real_ct_saved_as_a_radiological_nifti_renders_the_same(shared_data, tmp_path) -> None:
    """The abdomen CT with its voxels stored the other way along i (the radiological LAS layout
    FSL writes): written as NIfTI, loaded back, it renders like the original."""
    import SimpleITK as sitk

    from fcvr_vtk.initial_scene import initial_scene
    from fcvr_vtk.io import load

    original = load(shared_data / "ct-abdomen-nifti" / "example_ct.nii.gz")
    last_i = np.array([original.dimensions[0] - 1, 0, 0])
    image = sitk.GetImageFromArray(np.ascontiguousarray(original.array[:, :, ::-1]))
    image.SetSpacing(original.spacing)
    image.SetOrigin(tuple(original.index_to_world(last_i)))
    image.SetDirection((original.direction * [-1, 1, 1]).ravel().tolist())
    sitk.WriteImage(image, str(tmp_path / "las.nii.gz"))
    mirrored = load(tmp_path / "las.nii.gz")
    assert mirrored.mirrored and not original.mirrored

    ref, result = (render_image(v, initial_scene(original), SIZE) for v in (original, mirrored))
    assert _coverage(ref.rgba) > 0.1
    assert np.abs(result.rgba[..., :3].astype(float) - ref.rgba[..., :3]).mean() <= 2.0
    hit = np.isfinite(ref.focus_depth)
    assert hit.mean() > 0.08 and (np.isfinite(result.focus_depth) ^ hit).sum() <= 0.01 * hit.sum()
    both = hit & np.isfinite(result.focus_depth)
    depth = np.median(np.abs(result.focus_depth[both] - ref.focus_depth[both]))
    assert depth <= 0.05 * min(original.spacing)  # measured: 0.002/255 and 0.0001 mm


def test_fcvr_info_names_the_axes_and_a_mirrored_grid(tmp_path, capsys) -> None:
    import SimpleITK as sitk

    from fcvr_vtk.cli import main

    image = sitk.GetImageFromArray(np.zeros((3, 4, 5), np.int16))
    image.SetDirection(np.diag([-1.0, 1.0, 1.0]).ravel().tolist())  # FSL's radiological layout
    sitk.WriteImage(image, str(tmp_path / "las.nii.gz"))
    assert main(["info", str(tmp_path / "las.nii.gz")]) == 0
    out = capsys.readouterr().out
    assert "axes:        i->R j->P k->S (a mirrored grid: left-handed)" in out.splitlines()
