"""Time-critical sampling while the user interacts with the view, and its live readout.

Mouse drags and wheel steps arrive as the interactor style's Start/EndInteractionEvent (a wheel
step is a whole interaction of its own), slider drags as the slider's press and release. While
any of them lasts the :class:`~fcvr_vtk.render.time_critical.TimeCriticalKeeper` holds
``scene.time_critical.target_fps``; :data:`STILL_DELAY_MS` after the last one ends it puts full
quality back and draws one still frame — so a run of wheel steps stays interactive, and a still
view is never left coarse (the interactor's own frame at the end of a drag is still a coarse
one; the full-quality frame follows the delay). At that moment :attr:`InteractionSpeed.on_rest`
runs first (the window writes the camera back into the scene there); when it says it drew the
frame, no second one is drawn.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6 import QtCore

from fcvr_vtk.render.time_critical import FrameReport, TimeCriticalKeeper

STILL_DELAY_MS = 150


class InteractionSpeed(QtCore.QObject):
    """Owns the keeper of ``handle``'s volume in ``view`` and reports its decisions."""

    readout = QtCore.Signal(str)

    def __init__(self, view, handle, parent=None) -> None:
        super().__init__(parent)
        self.view = view
        self.scene = handle.scene
        self.keeper = TimeCriticalKeeper(handle.focus_context, view.ren_win)
        self.keeper.on_frame.append(self._report)
        self._still = QtCore.QTimer(self, singleShot=True, interval=STILL_DELAY_MS)
        self._still.timeout.connect(self._go_still)
        self._style = view.iren.interactor.GetInteractorStyle()
        self._tags = [
            self._style.AddObserver("StartInteractionEvent", self.begin),
            self._style.AddObserver("EndInteractionEvent", self.end),
        ]
        self.text = ""
        #: called when the view comes to rest, before the still frame; returns True when it
        #: drew that frame itself (a scene change renders)
        self.on_rest: Callable[[], bool] | None = None

    def begin(self, *_) -> None:
        """An interaction starts (or goes on: a wheel step within the still delay)."""
        self._still.stop()
        if not self.keeper.interacting:
            self.keeper.start_interaction()

    def end(self, *_) -> None:
        self._still.start()

    def _go_still(self) -> None:
        self.keeper.stop_interaction()
        if not (self.on_rest is not None and self.on_rest()):
            self.view.render()
        self._show(self.still_text())

    def still_text(self) -> str:
        return f"Still frame: full quality (step {self.scene.sampling.step:g} voxels, full size)"

    def _report(self, report: FrameReport) -> None:
        seconds, d = report
        tc = self.scene.time_critical
        self._show(
            f"Interactive: {1.0 / seconds:.1f} fps (target {tc.target_fps:g}), "
            f"step {d.step:.2g} voxels, resolution {100 * d.resolution:.0f} %"
        )

    def _show(self, text: str) -> None:
        self.text = text
        self.readout.emit(text)

    def close(self) -> None:
        self._still.stop()
        for tag in self._tags:
            self._style.RemoveObserver(tag)
        self.keeper.close()
