"""Degenerate input, real CT, thread independence, exact culling and interactive mode."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import sphere_distance
from lines_fixtures import torus_distance, total_length

from fcvr_vtk import FcvrError, Volume
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import CONTOUR, SUGGESTIVE, LineExtractor, extract_lines
from fcvr_vtk.lines import extract as extract_module
from fcvr_vtk.lines.compare import missed_fraction


def assert_empty(lines):
    assert lines.n_points == 0 and lines.n_cells == 0
    assert len(lines.point_data["strength"]) == 0 and len(lines.cell_data["kind"]) == 0


def assert_same(a, b):
    assert np.array_equal(np.asarray(a.points), np.asarray(b.points))
    assert np.array_equal(np.asarray(a.lines), np.asarray(b.lines))
    assert np.array_equal(np.asarray(a.cell_data["kind"]), np.asarray(b.cell_data["kind"]))
    assert np.array_equal(
        np.asarray(a.point_data["strength"]), np.asarray(b.point_data["strength"])
    )


def test_flat_volume_at_the_isovalue_is_empty():
    ex = LineExtractor(Volume(np.full((8, 9, 10), 5.0, np.float32)), 5.0)
    assert_empty(ex.extract(Camera()))
    assert "constant" in ex.surface.empty_reason


def test_plateau_region_gives_finite_lines():
    a = np.zeros((24, 24, 24), np.float32)
    a[6:18, 6:18, 6:18] = 1.0  # a cube plateau at exactly the isovalue
    lines = extract_lines(Volume(a), 1.0, Camera(azimuth=20, elevation=10))
    assert np.isfinite(np.asarray(lines.points)).all()
    assert np.isfinite(np.asarray(lines.point_data["strength"])).all()


@pytest.mark.parametrize("iso", [-100.0, 50.0])
def test_isovalue_outside_the_range_is_empty(iso):
    ex = LineExtractor(sphere_distance(24, 8.0), iso)
    assert_empty(ex.extract(Camera()))
    assert "outside the data range" in ex.surface.empty_reason


def test_two_slice_volume_is_a_clear_error():
    with pytest.raises(FcvrError, match="at least 3 samples"):
        extract_lines(Volume(np.random.rand(2, 16, 16).astype(np.float32)), 0.5, Camera())


def test_nan_voxels_never_give_nan():
    vol = sphere_distance(40, 12.0)
    a = vol.array.copy()
    a[:, :, 20:24] = np.nan  # a NaN slab through the sphere
    lines = extract_lines(Volume(a, vol.spacing, vol.origin), 0.0, Camera(azimuth=10, elevation=30))
    assert lines.n_points > 0
    assert np.isfinite(np.asarray(lines.points)).all()
    assert np.isfinite(np.asarray(lines.point_data["strength"])).all()
    assert_empty(extract_lines(Volume(np.full((8, 8, 8), np.nan, np.float32)), 0.0, Camera()))


def test_bad_arguments_are_clear_errors(sphere):
    with pytest.raises(FcvrError, match="unknown line kind"):
        extract_lines(sphere, 0.0, Camera(), kinds=("ridges",))
    with pytest.raises(FcvrError, match="unknown mode"):
        extract_lines(sphere, 0.0, Camera(), mode="fast")
    with pytest.raises(FcvrError, match="cannot take a view"):
        extract_lines(sphere, 0.0, "front")
    with pytest.raises(FcvrError, match="isovalue"):
        extract_lines(sphere, float("nan"), Camera())


def test_vtk_and_pyvista_cameras_give_the_scene_camera_lines(sphere):
    import pyvista as pv

    from fcvr_vtk.camera import to_vtk_camera, volume_view

    camera = Camera(azimuth=25, elevation=-15)
    ex = LineExtractor(sphere, 0.0)
    ref = ex.extract(camera)
    vtk_camera = to_vtk_camera(volume_view(camera, sphere))
    assert_same(ref, ex.extract(vtk_camera))
    assert_same(ref, ex.extract(to_vtk_camera(volume_view(camera, sphere), pv.Camera())))


@pytest.fixture(scope="module")
def ct_head(shared_data):
    from fcvr_vtk.io import load

    return load(shared_data / "ct-head-64-dicom")


def test_real_ct_both_kinds_no_nan_thread_independent(ct_head):
    camera = Camera(azimuth=30, elevation=10)
    one = LineExtractor(ct_head, 500.0, threads=1).extract(camera)
    many = LineExtractor(ct_head, 500.0, threads=3).extract(camera)
    assert_same(one, many)
    assert total_length(one, CONTOUR) > 100 and total_length(one, SUGGESTIVE) > 100
    assert np.isfinite(np.asarray(one.points)).all()
    assert np.isfinite(np.asarray(one.point_data["strength"])).all()


def test_block_culling_never_changes_the_output(monkeypatch):
    """Also from an eye close to the surface, where the view vectors spread widely over a
    block (a cull that ignores that spread loses lines there)."""
    from vtkmodules.vtkRenderingCore import vtkCamera

    ex = LineExtractor(torus_distance(64), 0.0)
    close = vtkCamera()
    close.SetPosition(0.0, -40.0, 0.0)
    close.SetFocalPoint(0.0, 0.0, 0.0)
    cameras = [
        Camera(azimuth=30, elevation=20),
        Camera(azimuth=80, elevation=-10, parallel=True),
        close,
    ]
    culled = [ex.extract(c) for c in cameras]
    every = lambda surface, *_: (np.ones(surface.tiles.count, bool),) * 2  # noqa: E731
    monkeypatch.setattr(extract_module, "cluster_visibility", every)
    for camera, lines in zip(cameras, culled):
        assert_same(lines, ex.extract(camera))


def test_interactive_mode_follows_a_moving_camera(ct_head):
    ex = LineExtractor(ct_head, 500.0)
    ex.extract(Camera(azimuth=0, elevation=10))
    reference = LineExtractor(ct_head, 500.0)
    for azimuth in (3, 6, 9, 12):
        camera = Camera(azimuth=azimuth, elevation=10)
        fast = ex.extract(camera, mode="interactive")
        full = reference.extract(camera)
        assert missed_fraction(full, fast, tolerance=min(ct_head.spacing)) < 0.05
