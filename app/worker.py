"""Long work (scanning a folder, loading a scan) on a worker thread, with progress and cancel.

The GUI thread only receives queued signals: ``progress(done, total, stage)`` throttled to one
per :data:`PROGRESS_INTERVAL_S`, then ``finished(result)``, ``failed(message)`` or
``cancelled()``. Cancel asks the work to stop at its next progress report (the callback raises
inside it); work that reports no progress runs to its end and its result is dropped — either
way nothing of a cancelled task reaches the window. numpy, SimpleITK and VTK release the GIL
while they work, so the event loop keeps running.
"""

from __future__ import annotations

import threading
import time
import warnings
from collections.abc import Callable
from typing import Any

from PySide6 import QtCore

from fcvr_vtk.errors import FcvrError
from fcvr_vtk.io import LoadWarning

#: least time between two progress signals (a folder of 2000 files reports 2000 times)
PROGRESS_INTERVAL_S = 0.05


class Cancelled(Exception):
    """Raised inside the work by the progress callback once cancel was asked for."""


class Task(QtCore.QObject):
    """Runs ``work(progress)`` once on a daemon thread; ``progress(done, total, stage)``."""

    progress = QtCore.Signal(int, int, str)
    finished = QtCore.Signal(object)
    failed = QtCore.Signal(str)
    cancelled = QtCore.Signal()

    def __init__(self, work: Callable[[Callable[[int, int, str], None]], Any], parent=None) -> None:
        super().__init__(parent)
        self._work = work
        self._cancel = threading.Event()
        self._last = 0.0
        self.thread: threading.Thread | None = None

    def start(self) -> None:
        self.thread = threading.Thread(target=self._run, name="fcvr-task", daemon=True)
        self.thread.start()

    def cancel(self) -> None:
        self._cancel.set()

    @property
    def is_cancelled(self) -> bool:
        return self._cancel.is_set()

    def _report(self, done: int, total: int, stage: str) -> None:
        if self._cancel.is_set():
            raise Cancelled
        now = time.monotonic()
        if now - self._last >= PROGRESS_INTERVAL_S or done >= total:
            self._last = now
            self.progress.emit(int(done), int(total), stage)

    def _run(self) -> None:
        try:
            with warnings.catch_warnings():  # they are in volume.metadata["warnings"]
                warnings.simplefilter("ignore", LoadWarning)
                result = self._work(self._report)
        except Cancelled:
            self.cancelled.emit()
            return
        except FcvrError as exc:
            outcome, value = self.failed, str(exc)
        except MemoryError:
            outcome, value = self.failed, "not enough memory to load this scan"
        except Exception as exc:  # noqa: BLE001 — a reader's own bug must not kill the window
            outcome, value = self.failed, f"unexpected error: {type(exc).__name__}: {exc}"
        else:
            outcome, value = self.finished, result
        if self._cancel.is_set():
            self.cancelled.emit()
        else:
            outcome.emit(value)
