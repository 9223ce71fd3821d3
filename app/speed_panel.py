"""The performance panel: holding a frame rate while interacting, adaptive sampling, the
sampling-rate view and the live readout of :class:`~fcvr_app.interaction_speed.InteractionSpeed`."""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

from .controls import check


class SpeedPanel(QtWidgets.QWidget):
    def __init__(self, window) -> None:
        super().__init__()
        self.window_ = window
        self.scene = scene = window.scene
        self.hold_fps = check(
            "Hold the frame rate while interacting", scene.time_critical.interactive, self._set_hold_fps
        )
        self.target_fps = QtWidgets.QDoubleSpinBox()
        self.target_fps.setRange(0.1, 120.0)
        self.target_fps.setDecimals(1)
        self.target_fps.setSuffix(" fps")
        self.target_fps.valueChanged.connect(self._set_target_fps)
        self.adaptive = check(
            "Adaptive sampling (fewer samples where nothing was seen)",
            scene.adaptive.enabled,
            self._set_adaptive,
        )
        self.show_rate = check("Show the sampling rate", False, self._show_rate)
        self.readout = QtWidgets.QLabel()  # updated every frame
        self.readout.setWordWrap(True)
        form = QtWidgets.QFormLayout(self)
        form.addRow("Speed", self.hold_fps)
        form.addRow("Target", self.target_fps)
        form.addRow("", self.adaptive)
        form.addRow("", self.show_rate)
        form.addRow(self.readout)
        self._volume_changed()
        window.volume_changed.connect(self._volume_changed)
        self._unobserve = scene.observe(self._scene_changed)

    def _volume_changed(self) -> None:
        speed = self.window_.speed
        speed.readout.connect(self.readout.setText)
        self.readout.setText(speed.still_text())
        with QtCore.QSignalBlocker(self.show_rate):
            self.show_rate.setChecked(False)
        self.follow()

    def _set_hold_fps(self, on: bool) -> None:
        self.scene.time_critical.interactive = on

    def _set_target_fps(self, fps: float) -> None:
        self.scene.time_critical.target_fps = fps

    def _set_adaptive(self, on: bool) -> None:
        self.scene.adaptive.enabled = on

    def _show_rate(self, on: bool) -> None:
        """The diagnostic view: red high rate, green corrected, blue low rate (a uniform)."""
        self.window_.handle.focus_context.set_adaptive_state(view=int(on))
        self.window_.view.render()

    def _scene_changed(self, path: str) -> None:
        if path in ("", "time_critical", "adaptive") or path.startswith(("time_critical.", "adaptive.")):
            self.follow()

    def follow(self) -> None:
        tc = self.scene.time_critical
        with QtCore.QSignalBlocker(self.target_fps):
            self.target_fps.setValue(tc.target_fps)
        for box, on in ((self.hold_fps, tc.interactive), (self.adaptive, self.scene.adaptive.enabled)):
            with QtCore.QSignalBlocker(box):
                box.setChecked(on)

    def close_panel(self) -> None:
        self._unobserve()
