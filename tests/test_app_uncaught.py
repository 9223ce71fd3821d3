"""`fcvr open`'s window shows an exception that no slot caught in its banner, with its specific
message, and keeps working (no traceback in the window, the application not ended)."""

from __future__ import annotations

import os
import sys

import pytest

from app_fixtures import window  # noqa: F401 (a fixture)

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


@pytest.mark.qt_no_exception_capture
def test_an_uncaught_exception_in_a_slot_goes_to_the_banner(window, qtbot, monkeypatch, capsys):
    from PySide6 import QtCore

    from fcvr_app.launch import catch_uncaught
    from fcvr_vtk.errors import FcvrError

    monkeypatch.setattr(sys, "excepthook", sys.excepthook)  # put back after the test
    catch_uncaught(window)

    def broken() -> None:
        raise RuntimeError("the panel's slot broke")

    QtCore.QTimer.singleShot(0, broken)
    qtbot.waitUntil(lambda: window.banner.level() == "error", timeout=5_000)
    (message,) = window.banner.messages()
    assert message == "Something went wrong: RuntimeError: the panel's slot broke"
    assert "Traceback" in capsys.readouterr().err  # the details go to stderr, not the window

    def refused() -> None:
        raise FcvrError("the isovalue must be a number")

    QtCore.QTimer.singleShot(0, refused)
    qtbot.waitUntil(lambda: "isovalue" in " ".join(window.banner.messages()), timeout=5_000)
    assert window.banner.messages() == ["Something went wrong: the isovalue must be a number"]
    window.scene.focus.iso = window.scene.focus.iso + 10  # the window keeps working
    window.view.render()
    assert window.view.screenshot(return_img=True).max() > 0
