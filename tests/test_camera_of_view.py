"""camera_of_view inverts view_geometry: any view (a mouse rotation with its roll, a dolly, a
pan, a zoom, parallel or perspective) as a scene Camera that gives that view back."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fcvr_vtk.camera import Camera, camera_of_view, from_vtk_camera, to_vtk_camera, view_geometry


def _view_of(camera: Camera):
    return view_geometry(camera, np.asarray(camera.frame[:3]), camera.frame[3])


def _same_view(a, b) -> None:
    for name in ("position", "focal_point", "view_up"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), atol=1e-9, err_msg=name)
    assert a.parallel == b.parallel
    assert math.isclose(a.parallel_scale if a.parallel else a.view_angle,
                        b.parallel_scale if b.parallel else b.view_angle, rel_tol=1e-12)


def test_random_cameras_come_back_with_their_numbers():
    rng = np.random.default_rng(7)
    for i in range(300):
        camera = Camera(
            azimuth=rng.uniform(-179, 179), elevation=rng.uniform(-89, 89), zoom=rng.uniform(0.2, 5),
            parallel=bool(i % 2), roll=rng.uniform(-179, 179),
        )
        view = view_geometry(camera, rng.normal(size=3) * 80, rng.uniform(5, 300))
        back = camera_of_view(view)
        _same_view(_view_of(back), view)
        for name in ("azimuth", "elevation", "zoom", "roll"):
            assert getattr(back, name) == pytest.approx(getattr(camera, name), abs=1e-7), name


def test_the_mouse_moves_of_vtk_come_back_as_the_same_view():
    """What the interactor does to a vtkCamera: azimuth and elevation about the view's own axes
    (leaving a roll against the patient's axis), a spin, a dolly, a pan, a zoom."""
    start = view_geometry(Camera(20, 10), np.array([5.0, -3.0, 40.0]), 60.0)
    vtk_camera = to_vtk_camera(start)
    vtk_camera.Azimuth(47)
    vtk_camera.Elevation(-33)
    vtk_camera.OrthogonalizeViewUp()
    vtk_camera.Roll(12)
    vtk_camera.Dolly(1.7)
    fp, pos = np.array(vtk_camera.GetFocalPoint()), np.array(vtk_camera.GetPosition())
    vtk_camera.SetFocalPoint(*(fp + [3, 4, 5]))
    vtk_camera.SetPosition(*(pos + [3, 4, 5]))
    vtk_camera.Zoom(1.3)
    view = from_vtk_camera(vtk_camera)
    camera = camera_of_view(view)
    _same_view(_view_of(camera), view)
    assert abs(camera.roll) > 1, "a rotation about the view's own axes leaves a roll"
    assert camera.zoom == pytest.approx(1.3) and camera.frame[:3] == pytest.approx(fp + [3, 4, 5])


def test_straight_above_the_head_the_roll_holds_the_turn():
    view = view_geometry(Camera(azimuth=40, elevation=90), np.zeros(3), 10.0)
    camera = camera_of_view(view)
    assert camera.elevation == pytest.approx(90) and camera.azimuth == 0.0
    _same_view(_view_of(camera), view)


def test_a_degenerate_view_is_refused():
    view = view_geometry(Camera(), np.zeros(3), 10.0)
    with pytest.raises(ValueError, match="distinct"):
        camera_of_view(type(view)(**{**view.__dict__, "position": view.focal_point}))


def test_a_scene_camera_is_copied_with_every_field():
    """Camera.of keeps the framing and the roll of ``scene.camera`` (the line follower once
    dropped the framing and worked the lines out for another eye)."""
    from fcvr_vtk.scene import Scene

    scene = Scene()
    scene.camera.azimuth, scene.camera.elevation, scene.camera.zoom = 30.0, -12.0, 2.5
    scene.camera.parallel, scene.camera.roll = True, 17.0
    scene.camera.frame = (1.0, -2.0, 3.0, 40.0)
    copy = Camera.of(scene.camera)
    assert (copy.azimuth, copy.elevation, copy.zoom, copy.parallel, copy.roll) == (
        30.0, -12.0, 2.5, True, 17.0)
    assert copy.frame == (1.0, -2.0, 3.0, 40.0)
    _same_view(_view_of(copy), _view_of(Camera(30.0, -12.0, 2.5, True, (1.0, -2.0, 3.0, 40.0), 17.0)))
