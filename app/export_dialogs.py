"""Export from the window: a screenshot (PNG at a chosen size, optionally with a transparent
background) and a turntable (PNG sequence, MP4 or GIF) with a progress bar and cancel.

Both render the scene offscreen with :mod:`fcvr_vtk.export` from the view as the mouse left it
(so the picture has the scene's style and lines at any size, not the window's pixels). Both run
wholly on a worker thread (:class:`~fcvr_app.worker.Task`): their offscreen window is made,
rendered into and encoded from there (an EGL context of its own, beside the view's on the GUI
thread; VTK's render and the encoder release the GIL), so the GUI thread only moves the
turntable's progress dialog — one frame of a large scan costs seconds on a machine without a GPU. The
turntable's Cancel stops it at the next frame and removes what was written.
"""

from __future__ import annotations

from pathlib import Path

from PySide6 import QtCore, QtGui, QtWidgets

import fcvr_vtk
from fcvr_vtk.camera import from_vtk_camera
from fcvr_vtk.errors import FcvrError
from fcvr_vtk.export import Turntable, check_screenshot_output, check_turntable_output, save_screenshot
from fcvr_vtk.scene import Scene

from .worker import Task

__all__ = ["ExportOptions", "export_screenshot", "export_turntable", "TurntableRun", "install_exports"]


class ExportOptions(QtWidgets.QDialog):
    """File name, size, transparency (and for a turntable frames and frame rate)."""

    def __init__(self, parent, title: str, size: tuple[int, int], *, turntable: bool) -> None:
        super().__init__(parent)
        self.setWindowTitle(title)
        self.turntable = turntable
        self.path = QtWidgets.QLineEdit(str(Path.cwd() / ("turntable.mp4" if turntable else "screenshot.png")))
        browse = QtWidgets.QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.path, 1)
        row.addWidget(browse)
        self.width_ = QtWidgets.QSpinBox()
        self.height_ = QtWidgets.QSpinBox()
        for box, value in ((self.width_, size[0]), (self.height_, size[1])):
            box.setRange(16, 8192)
            box.setSuffix(" px")
            box.setValue(value - value % 2)  # even: what an MP4 needs
        self.transparent = QtWidgets.QCheckBox("Transparent background (PNG)")
        form = QtWidgets.QFormLayout(self)
        form.addRow("File", row)
        form.addRow("Width", self.width_)
        form.addRow("Height", self.height_)
        self.frames = QtWidgets.QSpinBox()
        self.frames.setRange(1, 3600)
        self.frames.setValue(72)
        self.fps = QtWidgets.QDoubleSpinBox()
        self.fps.setRange(0.1, 120.0)
        self.fps.setValue(24.0)
        self.fps.setSuffix(" fps")
        if turntable:
            form.addRow("Frames per turn", self.frames)
            form.addRow("Frame rate", self.fps)
        form.addRow("", self.transparent)
        buttons = QtWidgets.QDialogButtonBox(
            QtWidgets.QDialogButtonBox.StandardButton.Ok | QtWidgets.QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)

    def _browse(self) -> None:
        filters = "MP4 video (*.mp4);;GIF animation (*.gif);;PNG sequence (*.png)" if self.turntable else "PNG image (*.png)"
        name, _ = QtWidgets.QFileDialog.getSaveFileName(self, self.windowTitle(), self.path.text(), filters)
        if name:
            self.path.setText(name)

    @property
    def size_(self) -> tuple[int, int]:
        return self.width_.value(), self.height_.value()


def _view_of(plotter):
    return from_vtk_camera(plotter.renderer.GetActiveCamera())


def _window_size(plotter) -> tuple[int, int]:
    w, h = plotter.ren_win.GetSize()
    return max(int(w), 16), max(int(h), 16)


def export_screenshot(parent, volume: fcvr_vtk.Volume, scene: Scene, plotter) -> Task | None:
    """Ask for the options, then render and write the screenshot on a worker (its own
    offscreen window, as the turntable; the GUI thread stays free); returns the running task
    (``finished(path)``), None when the user cancelled or the name was refused. Errors are
    shown, not raised."""
    options = ExportOptions(parent, "Export screenshot", _window_size(plotter), turntable=False)
    if options.exec() != QtWidgets.QDialog.DialogCode.Accepted:
        return None
    path, size, transparent = Path(options.path.text()), options.size_, options.transparent.isChecked()
    try:
        check_screenshot_output(path)
    except FcvrError as exc:
        QtWidgets.QMessageBox.warning(parent, "Export screenshot", str(exc))
        return None
    shown, view = scene.copy(), _view_of(plotter)
    task = Task(
        lambda _report: save_screenshot(volume, shown, path, size, view=view, transparent=transparent),
        parent,
    )
    QtWidgets.QApplication.setOverrideCursor(QtCore.Qt.CursorShape.BusyCursor)

    def done(message: str | None = None) -> None:
        QtWidgets.QApplication.restoreOverrideCursor()
        if message is not None:
            QtWidgets.QMessageBox.warning(parent, "Export screenshot", message)

    task.finished.connect(lambda _path: done())
    task.failed.connect(done)
    task.start()
    return task


def export_turntable(parent, volume: fcvr_vtk.Volume, scene: Scene, plotter) -> TurntableRun | None:
    """Ask for the options, then start the turntable (see :class:`TurntableRun`)."""
    options = ExportOptions(parent, "Export turntable", _window_size(plotter), turntable=True)
    if options.exec() != QtWidgets.QDialog.DialogCode.Accepted:
        return None
    try:
        run = TurntableRun(
            parent, volume, scene, Path(options.path.text()), options.frames.value(), options.size_,
            fps=options.fps.value(), transparent=options.transparent.isChecked(),
            view=_view_of(plotter),
        )
    except FcvrError as exc:
        QtWidgets.QMessageBox.warning(parent, "Export turntable", str(exc))
        return None
    run.start()
    return run


class TurntableRun(QtCore.QObject):
    """A :class:`~fcvr_vtk.export.Turntable` of ``scene`` (copied now) run on a worker under a
    progress dialog. The arguments are Turntable's; what it could not write is refused here,
    before anything starts (:class:`FcvrError`). ``finished`` gives the written files once the
    worker is done (an empty list when cancelled — after the worker removed what it wrote — or
    failed; ``error`` then holds the message)."""

    finished = QtCore.Signal(list)

    def __init__(
        self,
        parent,
        volume: fcvr_vtk.Volume,
        scene: Scene,
        path: Path,
        frames: int,
        size: tuple[int, int],
        *,
        fps: float = 24.0,
        transparent: bool = False,
        view=None,
    ) -> None:
        super().__init__(parent)
        path = Path(path)
        check_turntable_output(path, frames, size, transparent, fps)
        self.path, self.frames = path, frames
        self.error = ""
        self.written: list[Path] | None = None
        self.done = 0
        shown = scene.copy()  # the scene as it is now; edits made while it runs do not reach it

        def work(report) -> list[Path]:
            turntable = Turntable(
                volume, shown, path, frames, size, fps=fps, transparent=transparent, view=view
            )
            self._produced = turntable.run(lambda done, total: report(done, total, "frame"))
            return self._produced

        self._produced: list[Path] = []
        self.task = Task(work, self)
        self.task.progress.connect(self._progress)
        self.task.finished.connect(self._end)
        self.task.cancelled.connect(self._cancelled)
        self.task.failed.connect(self._failed)
        self.progress = QtWidgets.QProgressDialog(f"Rendering {path.name}…", "Cancel", 0, frames, parent)
        self.progress.setWindowTitle("Export turntable")
        self.progress.setMinimumDuration(0)
        self.progress.setWindowModality(QtCore.Qt.WindowModality.WindowModal)
        self.progress.canceled.connect(self.cancel)

    @property
    def running(self) -> bool:
        return self.written is None

    def start(self) -> None:
        self.progress.setValue(0)
        self.task.start()

    def _progress(self, done: int, _total: int, _stage: str) -> None:
        self.done = done
        if self.running:
            self.progress.setValue(done)

    def cancel(self) -> None:
        """Stop at the next frame; ``finished([])`` follows once the worker cleaned up."""
        if self.running:
            self.task.cancel()
            self.progress.setLabelText(f"Cancelling {self.path.name}…")

    def _cancelled(self) -> None:
        for written in self._produced:  # cancelled after the last frame, as the files went in
            written.unlink(missing_ok=True)
        self._end([])

    def _failed(self, message: str) -> None:
        self.error = message
        self._end([])
        QtWidgets.QMessageBox.warning(self.parent(), "Export turntable", message)

    def _end(self, written: list[Path]) -> None:
        if not self.running:
            return
        self.written = written
        with QtCore.QSignalBlocker(self.progress):
            self.progress.close()
        self.finished.emit(written)


def install_exports(window) -> None:
    """File → Export screenshot… / Export turntable… in ``window`` (a MainWindow: its
    ``volume``, ``scene`` and ``view`` at the time of the click)."""
    for text, shortcut, export in (
        ("Export &screenshot…", "Ctrl+Shift+S", export_screenshot),
        ("Export &turntable…", "Ctrl+Shift+T", export_turntable),
    ):
        action = QtGui.QAction(text, window)
        action.setShortcut(shortcut)
        action.triggered.connect(
            lambda _=False, export=export: export(window, window.volume, window.scene, window.view)
        )
        window.add_export_action(action)
