"""The main window: the scan in a pyvistaqt view with the focus panel beside it."""

from __future__ import annotations

import threading

from PySide6 import QtCore, QtWidgets
from pyvistaqt import QtInteractor

import fcvr_vtk
from fcvr_vtk import presets
from fcvr_vtk.initial_scene import in_hounsfield_units, initial_scene
from fcvr_vtk.npr.warmup import warm_up as npr_warm_up
from fcvr_vtk.scene import Adaptive, Lighting, Lines, Scene, Style, TimeCritical
from fcvr_vtk.styles import apply_style, describe_style, style_names

from .controls import ValueSlider, check, combo
from .interaction_speed import InteractionSpeed
from .lighting_panel import LightingPanel
from .line_follow import LineFollower

SHADING_MODELS = ["phong", "tone", "cel"]


def safe_title(volume: fcvr_vtk.Volume) -> str:
    """A window title from what identifies no patient: modality and grid size."""
    nx, ny, nz = volume.dimensions
    return f"fcvr-vtk — {volume.modality or 'volume'} {nx}×{ny}×{nz}"


class MainWindow(QtWidgets.QMainWindow):
    """The scan, rendered focus + context, and the controls that edit the scene.

    ``preset`` names the preset ``scene`` was made from, for the preset chooser to show; a
    preset chosen there is fitted to the scan as :func:`fcvr_vtk.initial_scene` fits it.
    """

    def __init__(
        self, volume: fcvr_vtk.Volume, scene: Scene, parent=None, *, preset: str = ""
    ) -> None:
        super().__init__(parent)
        self.volume = volume
        self.scene = scene
        self.setWindowTitle(safe_title(volume))
        self.resize(1100, 760)

        self.view = QtInteractor(self)
        self.view.set_background("black")
        self.setCentralWidget(self.view)
        # the line follower observes the scene before the renderer does, so that its lines are
        # in place when the renderer draws the frame for a change (one frame per slider step)
        self.lines = LineFollower(self.view, volume, scene, parent=self)
        # the image filters' machine code, loaded (or compiled) before a style first needs it
        threading.Thread(target=npr_warm_up, name="npr-warm-up", daemon=True).start()
        self.handle = fcvr_vtk.add_focus_context(self.view, volume, scene)
        self.view.reset_camera()
        self.speed = InteractionSpeed(self.view, self.handle, parent=self)

        lo, hi = volume.value_range
        self.iso = ValueSlider(lo, hi, "HU" if in_hounsfield_units(volume) else "")
        self.iso.set_value(scene.focus.iso)
        self.iso.valueChanged.connect(self._set_iso)
        self.iso.slider.sliderPressed.connect(self.speed.begin)
        self.iso.slider.sliderReleased.connect(self.speed.end)
        self.preset = combo(presets.preset_names(), self._set_preset)
        if preset:
            with QtCore.QSignalBlocker(self.preset):
                self.preset.setCurrentText(preset)
        self.shading = combo(SHADING_MODELS, self._set_shading)
        self.shading.setCurrentText(scene.focus.shading)
        self.style = combo(style_names(), self._set_style)
        for i, name in enumerate(style_names()):
            self.style.setItemData(i, describe_style(name), QtCore.Qt.ItemDataRole.ToolTipRole)
        with QtCore.QSignalBlocker(self.style):
            self.style.setCurrentText(scene.style.name)
        self.contours = check("Contours", scene.lines.contours, self._set_line_kind("contours"))
        self.suggestive = check(
            "Suggestive contours", scene.lines.suggestive, self._set_line_kind("suggestive")
        )

        panel = QtWidgets.QWidget()
        form = QtWidgets.QFormLayout(panel)
        form.addRow("Focus isovalue", self.iso)
        form.addRow("Preset", self.preset)
        form.addRow("Style", self.style)
        form.addRow("Shading", self.shading)
        form.addRow("Lines", self.contours)
        form.addRow("", self.suggestive)
        self.hold_fps = check(
            "Hold the frame rate while interacting",
            scene.time_critical.interactive,
            self._set_hold_fps,
        )
        self.target_fps = QtWidgets.QDoubleSpinBox()
        self.target_fps.setRange(0.1, 120.0)
        self.target_fps.setDecimals(1)
        self.target_fps.setSuffix(" fps")
        self.target_fps.setValue(scene.time_critical.target_fps)
        self.target_fps.valueChanged.connect(self._set_target_fps)
        self.speed_readout = QtWidgets.QLabel(self.speed.still_text())  # updated every frame
        self.speed_readout.setWordWrap(True)
        self.speed.readout.connect(self.speed_readout.setText)
        self.adaptive = check(
            "Adaptive sampling (fewer samples where nothing was seen)",
            scene.adaptive.enabled,
            self._set_adaptive,
        )
        self.show_rate = check("Show the sampling rate", False, self._show_rate)
        form.addRow("Speed", self.hold_fps)
        form.addRow("Target", self.target_fps)
        form.addRow("", self.adaptive)
        form.addRow("", self.show_rate)
        form.addRow(self.speed_readout)
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        form.addRow(self.status)
        dock = QtWidgets.QDockWidget("Focus", self)
        dock.setObjectName("focus-panel")
        dock.setWidget(panel)
        dock.setFeatures(QtWidgets.QDockWidget.DockWidgetFeature.NoDockWidgetFeatures)
        self.addDockWidget(QtCore.Qt.DockWidgetArea.RightDockWidgetArea, dock)
        self.lighting = LightingPanel(scene)
        lighting_dock = QtWidgets.QDockWidget("Lighting", self)
        lighting_dock.setObjectName("lighting-panel")
        lighting_dock.setWidget(self.lighting)
        lighting_dock.setFeatures(QtWidgets.QDockWidget.DockWidgetFeature.NoDockWidgetFeatures)
        self.addDockWidget(QtCore.Qt.DockWidgetArea.RightDockWidgetArea, lighting_dock)

        self.lines.attach(self.handle)
        self._unobserve = scene.observe(self._scene_changed)
        self._show_warnings()

    # -- widgets -> scene ----------------------------------------------------------------
    def _set_iso(self, value: float) -> None:
        self.scene.focus.iso = value

    def _set_shading(self, name: str) -> None:
        self.scene.focus.shading = name

    def _set_line_kind(self, kind: str):
        def set_kind(on: bool) -> None:
            setattr(self.scene.lines, kind, on)

        return set_kind

    def _set_hold_fps(self, on: bool) -> None:
        self.scene.time_critical.interactive = on

    def _set_target_fps(self, fps: float) -> None:
        self.scene.time_critical.target_fps = fps

    def _set_adaptive(self, on: bool) -> None:
        self.scene.adaptive.enabled = on

    def _show_rate(self, on: bool) -> None:
        """The diagnostic view: red high rate, green corrected, blue low rate (a uniform)."""
        self.handle.focus_context.set_adaptive_state(view=int(on))
        self.view.render()

    def _set_style(self, name: str) -> None:
        apply_style(self.scene, name)

    def _set_preset(self, name: str) -> None:
        """Take the preset's look, fitted to the scan; the view, the line choices, the speed
        settings, the lighting and the style stay."""
        chosen = initial_scene(self.volume, name)
        chosen.lines = Lines.from_dict(self.scene.lines.to_dict())
        chosen.time_critical = TimeCritical.from_dict(self.scene.time_critical.to_dict())
        chosen.adaptive = Adaptive.from_dict(self.scene.adaptive.to_dict())
        chosen.lighting = Lighting.from_dict(self.scene.lighting.to_dict())
        chosen.style = Style.from_dict(self.scene.style.to_dict())
        self.scene.update_from(chosen, keep_camera=True)

    # -- scene -> widgets ----------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        """Follow the scene, whoever changed it (a widget, the console, a loaded session)."""
        if path in ("", "focus") or path.startswith("focus.iso"):
            self.iso.set_value(self.scene.focus.iso)
        if path in ("", "focus") or path.startswith("focus.shading"):
            with QtCore.QSignalBlocker(self.shading):
                self.shading.setCurrentText(self.scene.focus.shading)
        if path in ("", "style") or path.startswith("style.name"):
            with QtCore.QSignalBlocker(self.style):
                self.style.setCurrentText(self.scene.style.name)
        tc = self.scene.time_critical
        with QtCore.QSignalBlocker(self.target_fps):
            self.target_fps.setValue(tc.target_fps)
        lines = self.scene.lines
        for box, on in (
            (self.contours, lines.contours),
            (self.suggestive, lines.suggestive),
            (self.hold_fps, tc.interactive),
            (self.adaptive, self.scene.adaptive.enabled),
        ):
            with QtCore.QSignalBlocker(box):
                box.setChecked(on)
        self._show_warnings()

    def _show_warnings(self) -> None:
        self.status.setText("\n".join(self.handle.renderer_warnings))

    def closeEvent(self, event) -> None:  # noqa: N802 (Qt name)
        self._unobserve()
        self.speed.close()
        self.lighting.close_panel()
        self.lines.close()
        self.view.close()
        super().closeEvent(event)
