"""Opening scans in the window: bad files, the series chooser, a responsive GUI thread while a
load runs, cancel, drag and drop, recent files."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest

from app_fixtures import window  # noqa: F401 (a fixture)

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


def _small_nifti(path, n=24):
    import SimpleITK as sitk

    g = np.mgrid[:n, :n, :n].astype(np.float32) - (n - 1) / 2
    image = sitk.GetImageFromArray((1200 - 80 * np.sqrt((g**2).sum(0))).astype(np.int16))
    image.SetSpacing((2.0, 2.0, 2.0))
    sitk.WriteImage(image, str(path))
    return path


def test_a_bad_file_shows_the_error_and_the_app_keeps_working(window, qtbot, tmp_path):
    before = window.volume
    bad = tmp_path / "broken.nii.gz"
    bad.write_bytes(b"\x1f\x8b not really gzip" * 20)
    window.open_path(bad)
    qtbot.waitUntil(lambda: not window.opener.busy, timeout=20_000)
    assert window.volume is before
    assert window.banner.level() == "error" and window.banner.isVisibleTo(window)
    (message,) = window.banner.messages()
    assert message.startswith("Could not open:") and "broken.nii.gz" in message
    assert "Traceback" not in message and "\n" not in message
    window.open_path(tmp_path / "missing.nrrd")
    qtbot.waitUntil(lambda: not window.opener.busy, timeout=20_000)
    assert "no such file" in window.banner.messages()[0]
    # still working: the slider edits the scene, a good file opens and clears the error
    slider = window.panel("Focus").iso.slider
    iso = window.scene.focus.iso
    slider.setValue(slider.value() + 100)
    assert window.scene.focus.iso != iso
    good = _small_nifti(tmp_path / "ball.nii.gz")
    window.open_path(good)
    qtbot.waitUntil(lambda: window.volume is not before, timeout=20_000)
    assert window.volume.dimensions == (24, 24, 24) and window.source == good
    assert window.banner.level() != "error"
    assert window.opener.recent()[0] == good.resolve()
    lo, hi = window.volume.value_range
    assert lo <= window.scene.focus.iso <= hi, "the new scan did not get a scene fitted to it"


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # QDragEnterEvent takes only a QPoint
def test_a_dropped_file_is_opened(window, qtbot, tmp_path):
    from PySide6 import QtCore, QtGui

    path = _small_nifti(tmp_path / "dropped.nii.gz")
    mime = QtCore.QMimeData()
    mime.setUrls([QtCore.QUrl.fromLocalFile(str(path))])
    pos = QtCore.QPointF(window.width() / 2, window.height() / 2)
    action = QtCore.Qt.DropAction.CopyAction
    enter = QtGui.QDragEnterEvent(
        pos.toPoint(), action, mime, QtCore.Qt.MouseButton.LeftButton, QtCore.Qt.KeyboardModifier.NoModifier
    )
    window.dragEnterEvent(enter)
    assert enter.isAccepted()
    drop = QtGui.QDropEvent(
        pos, action, mime, QtCore.Qt.MouseButton.LeftButton, QtCore.Qt.KeyboardModifier.NoModifier
    )
    window.dropEvent(drop)
    qtbot.waitUntil(lambda: window.source == path, timeout=20_000)
    assert window.volume.dimensions == (24, 24, 24)


def test_the_multi_series_folder_shows_the_chooser_and_the_gui_thread_stays_free(
    window, qtbot, shared_data, monkeypatch
):
    """The chooser lists the four series with the default (the largest 3-D series) selected;
    the load of the chosen 175-slice series runs on a worker: a 10 ms timer on the GUI thread
    keeps ticking meanwhile. Between two ticks the GUI thread never works 100 ms (its CPU
    time), and 90 % of the ticks come within 100 ms of wall time: on a shared two-core machine
    the wall clock also counts other processes' turns, while a worker holding the GIL, or a
    render on the GUI thread, holds up every tick (before the view stopped re-rendering on
    sibling repaints, every tick waited 1.1-1.6 s). The scan's histogram is counted on that
    worker too, not when the panels take the new scan (on the GUI thread: 0.9 s for a
    512 x 512 x 275 CT)."""
    import threading

    from PySide6 import QtCore

    import fcvr_vtk.histogram as hist

    counted_on = []
    real_count = hist.value_histogram

    def counting(volume, *args, **kwargs):
        counted_on.append(threading.current_thread())
        return real_count(volume, *args, **kwargs)

    monkeypatch.setattr(hist, "value_histogram", counting)

    folder = shared_data / "mr-brain-multiseries-dicom"
    window.open_path(folder)
    qtbot.waitUntil(lambda: window.opener.chooser is not None, timeout=60_000)
    chooser = window.opener.chooser
    rows = chooser.rows()
    assert len(rows) == 4
    assert rows[2][:4] == ("mocoMEMPRAGE_220FOV RMS", "MR", "175", "192 × 192 × 175")
    assert rows[3][:4] == ("AX FSE T2", "MR", "55", "384 × 512 × 55")
    assert "not a 3-D volume" in rows[0][4] and "not a 3-D volume" in rows[1][4]
    assert chooser.table.currentRow() == 3  # the default series, preselected
    chooser.table.selectRow(2)

    gaps, work, last = [], [], [time.perf_counter(), time.thread_time()]

    def tick() -> None:
        now, cpu = time.perf_counter(), time.thread_time()
        if window.opener.busy:
            gaps.append(now - last[0])
            work.append(cpu - last[1])
        last[:] = now, time.thread_time()

    timer = QtCore.QTimer(interval=10)
    timer.timeout.connect(tick)
    timer.start()
    chooser.accept()
    assert window.opener.busy
    qtbot.waitUntil(lambda: not window.opener.busy, timeout=60_000)
    timer.stop()
    assert window.volume.dimensions[:2] == (192, 192) and window.volume.modality == "MR"
    assert counted_on and threading.main_thread() not in counted_on, "the GUI thread counted"
    shown = window.panel("Focus").histogram
    assert shown is hist.histogram_of(window.volume) is window.panel("Context").editor.histogram
    assert shown.total == np.isfinite(window.volume.array).sum()
    assert len(gaps) >= 10, "the load was too quick to measure anything"
    assert max(work) < 0.1, f"the GUI thread worked {max(work) * 1000:.0f} ms at a stretch"
    assert np.quantile(gaps, 0.9) < 0.1, f"ticks held up: {sorted(gaps)[-5:]}"
    assert any("uneven slice spacing" in m for m in window.banner.messages())
    assert any("6 file(s) of the folder skipped" in m for m in window.banner.messages())


def test_cancel_leaves_the_scan_as_it_was(window, qtbot, shared_data):
    before = window.volume
    window.open_path(shared_data / "ct-head-64-dicom")
    assert window.opener.busy and window.opener.cancel_button.isVisibleTo(window)
    window.opener.cancel_button.click()
    assert not window.opener.busy
    qtbot.wait(1500)  # the cancelled worker's result, if any, is dropped
    assert window.volume is before and window.banner.level() != "error"
