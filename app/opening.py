"""Opening scans: File → Open file… / Open folder…, the recent files and drag and drop.

A folder is scanned for DICOM series on a worker; when it holds more than one 3-D series the
:class:`~fcvr_app.series_chooser.SeriesChooser` asks which (window-modal, not blocking the event
loop); then the series or file is loaded on a worker, with a progress bar and a Cancel button in
the status bar. The same worker counts the scan's histogram (:func:`fcvr_vtk.histogram.histogram_of`
keeps it for the panels: on a 300 × 512 × 512 scan the count takes seconds, which the GUI thread
would otherwise spend when the panels follow the new scan). A failure is shown in the banner and
leaves the scan on screen as it was.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6 import QtCore, QtWidgets

from fcvr_vtk.errors import FcvrError
from fcvr_vtk.histogram import histogram_of
from fcvr_vtk.io import DicomScan, load, scan_dicom
from fcvr_vtk.volume import Volume

from .series_chooser import SeriesChooser
from .worker import Task

RECENT_KEY = "recent/files"
MAX_RECENT = 10
FILE_FILTER = (
    "Scans (*.nii *.nii.gz *.nrrd *.nhdr *.mha *.mhd *.vti *.dcm);;DICOM (*.dcm *);;All files (*)"
)
_STAGES = {"scan": "Scanning the folder", "read": "Reading", "histogram": "Counting values"}

Loaded = Callable[[Volume, Path], None]


def skipped_files(scan: DicomScan) -> str:
    """The loader warning for the files of a folder that are no readable DICOM image."""
    first, n = scan.unreadable[0], len(scan.unreadable)
    name = first.path.relative_to(scan.folder) if first.path.is_relative_to(scan.folder) else first.path.name
    more = f" and {n - 1} more" if n > 1 else ""
    return f"{n} file(s) of the folder skipped: {name}: {first.reason}{more}"


class Opener(QtCore.QObject):
    """Scans and loads for ``window``; ``loaded(volume, path)`` gets each finished load."""

    def __init__(self, window, loaded: Loaded, settings: Callable[[], QtCore.QSettings]) -> None:
        super().__init__(window)
        self.window = window
        self._loaded = loaded
        self._settings = settings
        self.task: Task | None = None
        self.chooser: SeriesChooser | None = None
        self.label = QtWidgets.QLabel()
        self.bar = QtWidgets.QProgressBar()
        self.bar.setMaximumWidth(240)
        self.cancel_button = QtWidgets.QPushButton("Cancel")
        self.cancel_button.clicked.connect(self.cancel)
        status = window.statusBar()
        for widget in (self.label, self.bar, self.cancel_button):
            status.addPermanentWidget(widget)
        self._show_busy(False)

    # -- entry points ----------------------------------------------------------------------
    def ask_file(self) -> None:
        name, _ = QtWidgets.QFileDialog.getOpenFileName(self.window, "Open a scan", "", FILE_FILTER)
        if name:
            self.open_path(Path(name))

    def ask_folder(self) -> None:
        name = QtWidgets.QFileDialog.getExistingDirectory(self.window, "Open a DICOM folder")
        if name:
            self.open_path(Path(name))

    def open_path(self, path: Path, series: str | None = None, loaded: Loaded | None = None) -> None:
        """Open ``path`` (a file, or a folder: ``series`` by UID, else chosen); the volume goes
        to ``loaded`` (default: the window's own handler)."""
        self.cancel()
        path = Path(path)
        then = loaded or self._loaded
        if path.is_dir() and series is None:
            self._run(f"Scanning {path.name}", lambda report: scan_dicom(path, progress=report),
                      lambda scan: self._choose(scan, path, then))
        else:
            self._load(path, series, path, then)

    @property
    def busy(self) -> bool:
        return self.task is not None

    def cancel(self) -> None:
        if self.task is not None:
            self.task.cancel()
            self._forget()
            self.window.statusBar().showMessage("Cancelled", 3000)

    # -- steps -----------------------------------------------------------------------------
    def _choose(self, scan: DicomScan, path: Path, then: Loaded) -> None:
        try:
            default = scan.select()
        except FcvrError as exc:
            self.window.show_error(str(exc))
            return
        if sum(s.is_volume for s in scan.series) < 2:
            self._load(scan, default.uid, path, then)
            return
        self.chooser = SeriesChooser(scan, default, self.window)
        self.chooser.accepted.connect(lambda: self._load(scan, self.chooser.chosen().uid, path, then))
        self.chooser.finished.connect(self._chooser_closed)
        self.chooser.open()

    def _chooser_closed(self, _result: int) -> None:
        self.chooser.deleteLater()
        self.chooser = None

    def _load(self, source: Path | DicomScan, series: str | None, path: Path, then: Loaded) -> None:
        def work(report):
            volume = load(source, series, progress=report)
            report(0, 1, "histogram")
            histogram_of(volume)  # here, not when the panels first draw it on the GUI thread
            report(1, 1, "histogram")
            return volume

        def done(volume: Volume) -> None:
            if isinstance(source, DicomScan) and source.unreadable:
                volume.metadata.setdefault("warnings", []).append(skipped_files(source))
            self.remember(path)
            then(volume, path)

        self._run(f"Loading {path.name}", work, done)

    def _run(self, what: str, work, done) -> None:
        task = Task(work, self)
        task.progress.connect(self._progress)
        task.finished.connect(lambda result: self._finish(task, done, result))
        task.failed.connect(lambda message: self._fail(task, message))
        task.cancelled.connect(lambda: self._forget(task))
        self.task = task
        self.label.setText(what)
        self.bar.setRange(0, 0)  # busy until the first report
        self._show_busy(True)
        task.start()

    def _progress(self, done: int, total: int, stage: str) -> None:
        if self.task is None:
            return
        self.bar.setRange(0, max(total, 1))
        self.bar.setValue(done)
        self.bar.setFormat(f"{_STAGES.get(stage, stage)} %v / %m")

    def _finish(self, task: Task, done, result) -> None:
        if task is not self.task:
            return  # a cancelled or replaced task
        self._forget()
        try:
            done(result)
        except FcvrError as exc:
            self.window.show_error(str(exc))

    def _fail(self, task: Task, message: str) -> None:
        if task is self.task:
            self._forget()
            self.window.show_error(f"Could not open: {message}")

    def _forget(self, task: Task | None = None) -> None:
        if task is None or task is self.task:
            self.task = None
            self._show_busy(False)

    def _show_busy(self, on: bool) -> None:
        for widget in (self.label, self.bar, self.cancel_button):
            widget.setVisible(on)

    # -- recent files ----------------------------------------------------------------------
    def recent(self) -> list[Path]:
        value = self._settings().value(RECENT_KEY) or []
        return [Path(p) for p in ([value] if isinstance(value, str) else value)]

    def remember(self, path: Path) -> None:
        text = str(Path(path).resolve())
        kept = [p for p in map(str, self.recent()) if p != text]
        self._settings().setValue(RECENT_KEY, [text, *kept][:MAX_RECENT])

    def fill_recent_menu(self, menu: QtWidgets.QMenu) -> None:
        menu.clear()
        paths = self.recent()
        for path in paths:
            menu.addAction(path.name or str(path), lambda p=path: self.open_path(p)).setToolTip(str(path))
        if not paths:
            menu.addAction("(none)").setEnabled(False)
