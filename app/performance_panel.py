"""The performance panel: time-critical sampling (thesis §4.2), image-space adaptive sampling
(§4.3), the diagnostic view of the sampling rate, and a live readout of the last frame: its
time, the ray step it used, its image resolution and the share of important pixels in the
adaptive map.

The readout follows the view's render window: the frame time is measured from its StartEvent
to its EndEvent (the time-critical keeper's own measurement, which waits for the GPU, while it
holds the rate), the step and resolution are what the renderer drew that frame with, and the
important share is that of the map the frame sampled (:mod:`fcvr_vtk.sampling`).
"""

from __future__ import annotations

import dataclasses
import time

from PySide6 import QtCore, QtWidgets

from fcvr_vtk.scene import CORRECTION_MODES, Scene

from .controls import DragHooks, check
from .scene_form import Field, SceneForm

__all__ = ["PerformancePanel", "FrameReadout", "FrameFacts"]

#: the readout is redrawn at most this often (a label update per frame would cost a frame)
READOUT_INTERVAL_MS = 250

SPEED_FIELDS = (
    Field("time_critical", "interactive", "Hold the frame rate while interacting", "check"),
    Field("time_critical", "still", "Hold it for still frames too", "check"),
    Field("time_critical", "target_fps", "Target frame rate", "float", 0.1, 120.0, 1, "fps"),
    Field("time_critical", "coarsest_step", "Coarsest step", "slider", 0.5, 16.0, 1, "voxels"),
    Field("time_critical", "min_resolution", "Lowest resolution", "slider", 0.1, 1.0),
    Field("time_critical", "gain", "Controller gain", "slider", 0.05, 1.0),
    Field("sampling", "step", "Still-frame step", "slider", 0.1, 4.0, 2, "voxels"),
    Field("adaptive", "enabled", "Adaptive sampling", "check"),
    Field("adaptive", "threshold", "Importance threshold", "slider", 0.01, 0.5, enabled_by="enabled"),
    Field("adaptive", "dilation", "Dilation", "choice", choices=(0, 3, 5, 7, 9), enabled_by="enabled"),
    Field("adaptive", "ratio", "High / low rate", "slider", 2.0, 16.0, 1, enabled_by="enabled"),
    Field("adaptive", "correction", "Correction", "choice", choices=CORRECTION_MODES, enabled_by="enabled"),
    Field("adaptive", "motion", "Motion-adapted dilation", "check", enabled_by="enabled"),
)


@dataclasses.dataclass(frozen=True)
class FrameFacts:
    """One frame as the readout shows it."""

    seconds: float
    step: float  # voxels
    resolution: float  # fraction of the full size per axis
    important: float | None  # share of important pixels in the adaptive map, None when off

    def text(self) -> str:
        fps = 1.0 / self.seconds if self.seconds > 0 else float("inf")
        parts = [
            f"frame {1000 * self.seconds:.0f} ms ({fps:.1f} fps)",
            f"step {self.step:.3g} voxels",
            f"resolution {100 * self.resolution:.0f} %",
        ]
        if self.important is not None:
            parts.append(f"important pixels {100 * self.important:.1f} %")
        return ", ".join(parts)


class FrameReadout(QtCore.QObject):
    """Measures every frame of ``view`` drawing ``handle``'s volume; ``changed`` gives the
    text at most every :data:`READOUT_INTERVAL_MS`. ``keeper`` is the window's time-critical
    keeper (its timing is used for the frames it holds)."""

    changed = QtCore.Signal(str)

    def __init__(self, view, handle, keeper=None, parent=None) -> None:
        super().__init__(parent)
        self.handle, self.keeper = handle, keeper
        self.window = view.ren_win
        self.last: FrameFacts | None = None
        self._start = 0.0
        self._timer = QtCore.QTimer(self, singleShot=True, interval=READOUT_INTERVAL_MS)
        self._timer.timeout.connect(self._emit)
        self._tags = [
            self.window.AddObserver("StartEvent", self._begin),
            self.window.AddObserver("EndEvent", self._end, -2.0),  # after the keeper's
        ]

    def _begin(self, *_) -> None:
        self._start = time.perf_counter()

    def _end(self, *_) -> None:
        seconds = time.perf_counter() - self._start
        fcv = self.handle.focus_context
        keeper = self.keeper
        if keeper is not None and keeper.holding and keeper.last is not None:
            seconds = keeper.last[0]
        step = fcv.scene.sampling.step * fcv.step_scale  # 1 unless a keeper coarsens the frame
        resolution = 1.0 / max(fcv.mapper.GetImageSampleDistance(), 1e-9)
        adaptive = self.handle.adaptive
        important = (
            float(adaptive.uploaded.mean()) if adaptive.active and adaptive.uploaded is not None else None
        )
        self.last = FrameFacts(seconds, step, resolution, important)
        if not self._timer.isActive():
            self._timer.start()

    def _emit(self) -> None:
        if self.last is not None:
            self.changed.emit(self.last.text())

    def close(self) -> None:
        self._timer.stop()
        for tag in self._tags:
            self.window.RemoveObserver(tag)


class PerformancePanel(QtWidgets.QWidget):
    """Speed settings of ``scene``, the sampling-rate view and the readout of ``view``'s
    frames (``handle``: the focus + context in that view). With the window's ``speed``
    (:class:`~fcvr_app.interaction_speed.InteractionSpeed`) :attr:`state` shows whether the
    frame rate is being held, and the readout takes the keeper's timing of held frames."""

    def __init__(
        self, scene: Scene, view, handle, parent=None, *, speed=None, drags: DragHooks | None = None
    ) -> None:
        super().__init__(parent)
        self.scene, self.view = scene, view
        self.form = SceneForm(scene, SPEED_FIELDS, drags=drags)
        self.show_rate = check(
            "Show the sampling rate (red high, green corrected, blue low)", False, self._show_rate
        )
        self.state = QtWidgets.QLabel()
        self.state.setWordWrap(True)
        self.label = QtWidgets.QLabel("no frame yet")
        self.label.setWordWrap(True)
        self.readout = FrameReadout(view, handle, parent=self)
        self.readout.changed.connect(self.label.setText)
        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.form)
        layout.addWidget(self.show_rate)
        layout.addWidget(self.state)
        layout.addWidget(self.label)
        layout.addStretch(1)
        self.set_handle(handle, speed)

    def set_handle(self, handle, speed=None) -> None:
        """Read out ``handle``'s frames, held by ``speed`` (another scan opened: a new volume
        and keeper in the same view)."""
        self.handle = self.readout.handle = handle
        self.readout.keeper = None if speed is None else speed.keeper
        self.readout.last = None
        if speed is not None:
            speed.readout.connect(self.state.setText)
            self.state.setText(speed.still_text())
        with QtCore.QSignalBlocker(self.show_rate):
            self.show_rate.setChecked(False)

    def _show_rate(self, on: bool) -> None:
        """The diagnostic view (a uniform); meaningful with adaptive sampling on."""
        self.handle.focus_context.set_adaptive_state(view=int(on))
        self.view.render()

    def close_panel(self) -> None:
        self.readout.close()
        self.form.close_form()
