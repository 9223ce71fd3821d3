"""Sessions: save → open restores the same picture; a corrupt or newer session changes nothing;
no patient identifier in a session; `fcvr open --session --screenshot --quit`."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from app_fixtures import shown_window, view_frame

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


@pytest.fixture
def opened(qtbot, tmp_path):
    """A window showing a small NIfTI file opened from disk."""
    import SimpleITK as sitk

    g = np.mgrid[:40, :32, :24].astype(np.float32)
    values = 1200 - 70 * np.sqrt(((g - [[[[19.5]]], [[[15.5]]], [[[11.5]]]]) ** 2 * [[[[1]]], [[[1.5]]], [[[3]]]]).sum(0))
    image = sitk.GetImageFromArray(values.astype(np.int16))
    image.SetSpacing((1.5, 1.5, 2.0))
    path = tmp_path / "scan.nii.gz"
    sitk.WriteImage(image, str(path))
    window = shown_window(qtbot, size=(1000, 700))
    window.open_path(path)
    qtbot.waitUntil(lambda: window.source == path, timeout=20_000)
    return window


def test_a_saved_session_restores_the_same_picture(opened, qtbot, tmp_path):
    from fcvr_app import sessions

    window = opened
    window.scene.focus.iso = 600.0
    window.scene.focus.shading = "tone"
    camera = window.view.renderer.GetActiveCamera()
    camera.Azimuth(35)
    camera.Elevation(15)  # the mouse moved the view: the session keeps it
    window.docks["Lighting"].setFloating(True)
    saved_scene = window.scene.to_dict()
    before = view_frame(window)
    path = tmp_path / "s.fcvr.json"
    assert sessions.save(window, path)
    assert not [p for p in tmp_path.iterdir() if "partial" in p.name]
    data = json.loads(path.read_text())
    assert data["fcvr_session"] == 1 and data["data"]["path"] == "scan.nii.gz"  # beside it: relative

    window.scene.focus.iso = 300.0
    camera.Azimuth(-80)
    window.reset_layout()
    changed = view_frame(window)  # another picture (the layout reset may resize the view too)
    assert changed.shape != before.shape or np.abs(changed - before).mean() > 2

    sessions.open_session(window, path)
    qtbot.waitUntil(lambda: not window.opener.busy, timeout=20_000)
    assert window.scene.to_dict() == saved_scene
    assert window.docks["Lighting"].isFloating()
    after = view_frame(window)
    assert np.abs(after - before).mean() < 1.0, "the session did not restore the picture"


@pytest.mark.parametrize(
    "content, message",
    [
        (b"{ not json", "not valid JSON"),
        (json.dumps({"fcvr_session": 99, "scene": {}}).encode(), "newer"),
        (json.dumps({"fcvr_session": 1, "data": {"path": "/x", "series_uid": None},
                     "scene": {"focus": {"iso": "high"}}}).encode(), "scene"),
        (json.dumps({"fcvr_session": 1, "data": {"path": "/x", "series_uid": None}, "scene": {},
                     "view": {"position": [0, 0, 0]}}).encode(), "view"),
    ],
    ids=["corrupt", "newer", "bad-scene", "bad-view"],
)
def test_a_corrupt_or_newer_session_changes_nothing(opened, tmp_path, content, message):
    from fcvr_app import sessions

    window = opened
    path = tmp_path / "bad.json"
    path.write_bytes(content)
    scene, volume = window.scene.to_dict(), window.volume
    position = window.view.renderer.GetActiveCamera().GetPosition()
    sessions.open_session(window, path)
    assert window.scene.to_dict() == scene and window.volume is volume
    assert window.view.renderer.GetActiveCamera().GetPosition() == position
    assert not window.opener.busy
    (shown,) = window.banner.messages()
    assert window.banner.level() == "error" and message in shown and "bad.json" in shown


def test_no_patient_identifier_in_the_session_or_the_title(qtbot, shared_data, tmp_path):
    from fcvr_app import sessions

    window = shown_window(qtbot)
    window.open_path(shared_data / "ct-head-64-dicom")
    qtbot.waitUntil(lambda: window.source is not None, timeout=60_000)
    identity = window.volume.identity
    assert identity.patient_id == "8775070"
    metadata = window.panel("Metadata")
    assert "dimensions:  64 x 64 x 93" in metadata.text.toPlainText()
    shown = lambda: " ".join(label.text() for label in metadata.fields.values())  # noqa: E731
    assert "8775070" not in shown() and "hidden" in shown()
    metadata.reveal.click()
    assert "8775070" in shown()
    from fcvr_app.launch import save_screenshot

    save_screenshot(window, tmp_path / "w.png")  # a picture of the window conceals them first
    assert "8775070" not in shown() and not metadata.reveal.isChecked()
    path = tmp_path / "s.json"
    assert sessions.save(window, path)
    text = path.read_text()
    for value in (identity.patient_id, identity.birth_date, identity.name):
        if value:
            assert value not in text and value not in window.windowTitle()


def _fcvr(*args, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", "fcvr_vtk", "open", *args], capture_output=True, text=True, timeout=timeout
    )


def test_open_screenshot_quit_writes_a_picture_of_the_window(tmp_path):
    import imageio.v3 as iio

    out = tmp_path / "window.png"
    r = _fcvr("--sample", "ct-abdomen", "--screenshot", str(out), "--quit")
    assert r.returncode == 0, r.stderr
    assert str(out.resolve()) in r.stdout
    image = iio.imread(out)
    h, w = image.shape[:2]
    assert w >= 1000 and h >= 700
    assert image[..., :3].std() > 20, "the window picture is blank"


def test_open_refuses_bad_flags_and_sessions_in_one_line(tmp_path):
    r = _fcvr("--sample", "ct-abdomen", "--quit", timeout=60)
    assert r.returncode == 2 and "--screenshot" in r.stderr and r.stderr.count("\n") == 1
    bad = tmp_path / "s.json"
    bad.write_text('{"fcvr_session": 7, "scene": {}}')
    r = _fcvr("--session", str(bad), timeout=60)
    assert r.returncode == 2 and "newer" in r.stderr and r.stderr.count("\n") == 1
    r = _fcvr("--sample", "ct-abdomen", "--screenshot", str(tmp_path / "x.jpg"), timeout=60)
    assert r.returncode == 2 and ".png" in r.stderr


def test_a_mouse_rotation_is_written_back_to_the_scene_camera_and_a_session_keeps_it(
    opened, qtbot, tmp_path
):
    """The interactor turns the vtkCamera (azimuth and elevation about the view's own axes,
    leaving a roll); when the interaction ends ``scene.camera`` is that view, written once
    (no write-back of the write-back) and without moving the view; a session of it opened in a
    fresh window gives the same picture, from its scene alone."""
    from fcvr_app import sessions
    from fcvr_vtk.camera import from_vtk_camera, volume_view

    window = opened
    camera = window.view.renderer.GetActiveCamera()
    style = window.view.iren.interactor.GetInteractorStyle()
    written = []
    window.scene.observe(lambda path: written.append(path) if path.startswith("camera") else None)
    style.InvokeEvent("StartInteractionEvent")
    camera.Elevation(30)
    camera.OrthogonalizeViewUp()
    camera.Azimuth(50)  # about the tilted view-up: the head no longer up in the picture
    camera.Dolly(1.3)
    style.InvokeEvent("InteractionEvent")
    style.InvokeEvent("EndInteractionEvent")
    moved = from_vtk_camera(camera)
    qtbot.waitUntil(lambda: bool(written), timeout=5_000)
    qtbot.wait(400)  # a second write (a loop) would come within the still delay
    assert written == ["camera"]
    said = volume_view(window.scene.camera, window.volume)
    np.testing.assert_allclose(said.position, moved.position, atol=1e-6)
    np.testing.assert_allclose(said.view_up, moved.view_up, atol=1e-9)
    np.testing.assert_allclose(from_vtk_camera(camera).position, moved.position, atol=1e-6)
    assert abs(window.scene.camera.roll) > 1 and window.panel("Python console").namespace["scene"] is window.scene
    before = view_frame(window)
    path = tmp_path / "turned.fcvr.json"
    assert sessions.save(window, path)
    data = json.loads(path.read_text())
    data["view"] = None  # the scene's camera alone restores the view
    path.write_text(json.dumps(data))

    other = shown_window(qtbot, size=(1000, 700))
    sessions.open_session(other, path)
    qtbot.waitUntil(lambda: other.source is not None and not other.opener.busy, timeout=20_000)
    after = view_frame(other)
    assert after.shape == before.shape
    assert np.abs(after - before).mean() < 1.0, "the session did not restore the turned view"


def test_a_scan_folder_named_after_the_patient_stays_out_of_the_session_by_default(
    qtbot, tmp_path, monkeypatch
):
    """Saving asks (leaving the location out is the default answer); the session then holds
    no identifier, and opening it asks where the scan is (here: answered) and shows the same
    picture."""
    from dicom_fixtures import axial_series

    from fcvr_app import sessions

    folder = axial_series(
        tmp_path / "Doe_Jane-8775123" / "ct", n=6, size=(16, 12),
        tags={"0010|0010": "DOE^JANE", "0010|0020": "8775123"},
    )
    window = shown_window(qtbot, size=(400, 300))
    window.open_path(folder)
    qtbot.waitUntil(lambda: window.source is not None, timeout=30_000)
    assert window.volume.identity.patient_id == "8775123"
    asked = []
    monkeypatch.setattr(sessions, "ask_keep_location", lambda w, kinds: asked.append(kinds) or False)
    path = tmp_path / "plan.fcvr.json"
    assert sessions.save(window, path)
    assert asked == [["patient name", "patient ID"]]
    data = json.loads(path.read_text())
    data.pop("layout")
    text = json.dumps(data).lower()
    assert "doe" not in text and "jane" not in text and "8775123" not in text
    assert data["data"]["path"] is None and data["data"]["series_uid"]
    before = view_frame(window)

    other = shown_window(qtbot, size=(400, 300))
    sessions.open_session(other, path, locate=lambda: folder)
    qtbot.waitUntil(lambda: other.source is not None and not other.opener.busy, timeout=30_000)
    assert other.volume.metadata["series_uid"] == data["data"]["series_uid"]
    assert np.abs(view_frame(other) - before).mean() < 1.0
