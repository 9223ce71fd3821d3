"""Start the desktop application."""

from __future__ import annotations

import sys
import traceback
from pathlib import Path

from PySide6 import QtCore, QtWidgets

import fcvr_vtk
from fcvr_vtk.cli.output import write_output
from fcvr_vtk.errors import FcvrError
from fcvr_vtk.scene import Scene
from fcvr_vtk.session import Session

from . import sessions
from .window import MainWindow

#: wait after the window is shown before the screenshot: the first frame, the docks laid out
SCREENSHOT_DELAY_MS = 500
#: longest wait for the line drawing's isosurface (built on a worker) before the screenshot
LINES_WAIT_MS = 120_000


def catch_uncaught(window: MainWindow) -> None:
    """An exception no slot caught is shown in the window's banner (and its traceback on
    stderr) instead of ending the application."""

    def hook(kind, value, tb) -> None:
        traceback.print_exception(kind, value, tb, file=sys.stderr)
        message = str(value) if isinstance(value, FcvrError) else f"{kind.__name__}: {value}"
        window.show_error(f"Something went wrong: {message}")

    sys.excepthook = hook


def save_screenshot(window: MainWindow, path: Path) -> None:
    """The whole main window as a PNG (written atomically), patient identifiers hidden."""
    window.conceal_identifiers()
    window.view.render()
    image = window.grab().toImage()

    def write(tmp: Path) -> None:
        if not image.save(str(tmp), "PNG"):
            raise OSError(f"Qt could not write {tmp.name}")

    write_output(path, write)


def open_window(
    volume: fcvr_vtk.Volume,
    scene: Scene,
    preset: str = "",
    *,
    source: Path | None = None,
    session: Session | None = None,
    screenshot: Path | None = None,
    quit_after: bool = False,
) -> int:
    """Show the main window on ``volume`` (``scene`` made from ``preset``, or ``session``'s)
    and run the Qt event loop until it closes; ``screenshot``: save the window once drawn
    (then close it when ``quit_after``)."""
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication(sys.argv[:1])
    window = MainWindow(volume, scene, preset=preset, source=source, fit_camera=session is None)
    catch_uncaught(window)
    window.show()
    if session is not None:
        sessions.restore_view(window, session)
    status = [0]
    if screenshot is not None:
        waited = [0]

        def shoot() -> None:
            if window.lines.busy and waited[0] < LINES_WAIT_MS:  # the lines belong in the picture
                waited[0] += SCREENSHOT_DELAY_MS
                QtCore.QTimer.singleShot(SCREENSHOT_DELAY_MS, shoot)
                return
            try:
                save_screenshot(window, screenshot)
                print(f"fcvr open: saved the window to {screenshot.resolve()}")
            except FcvrError as exc:
                print(f"fcvr open: {exc}", file=sys.stderr)
                status[0] = 1
            if quit_after:
                window.close()

        QtCore.QTimer.singleShot(SCREENSHOT_DELAY_MS, shoot)
    code = app.exec()
    return code or status[0]
