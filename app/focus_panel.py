"""The focus panel: isovalue slider in data units, preset, style and shading choosers, line
toggles. Like every panel it only writes to the scene and follows it (see :mod:`fcvr_app`)."""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

from fcvr_vtk import presets
from fcvr_vtk.initial_scene import in_hounsfield_units, initial_scene
from fcvr_vtk.scene import SHADING_MODELS, Adaptive, Lighting, Lines, Style, TimeCritical
from fcvr_vtk.styles import apply_style, describe_style, style_names

from .controls import ValueSlider, check, combo


class FocusPanel(QtWidgets.QWidget):
    """Edits ``window.scene``'s focus, preset, style and line kinds; the isovalue range follows
    ``window.volume``."""

    def __init__(self, window) -> None:
        super().__init__()
        self.window_ = window
        self.scene = scene = window.scene
        self.iso = ValueSlider(0.0, 1.0)
        self.iso.valueChanged.connect(self._set_iso)
        self.preset = combo(presets.preset_names(), self._set_preset)
        if window.preset_name:
            with QtCore.QSignalBlocker(self.preset):
                self.preset.setCurrentText(window.preset_name)
        self.shading = combo(list(SHADING_MODELS), self._set_shading)
        self.style = combo(style_names(), self._set_style)
        for i, name in enumerate(style_names()):
            self.style.setItemData(i, describe_style(name), QtCore.Qt.ItemDataRole.ToolTipRole)
        self.contours = check("Contours", scene.lines.contours, self._set_line_kind("contours"))
        self.suggestive = check(
            "Suggestive contours", scene.lines.suggestive, self._set_line_kind("suggestive")
        )
        form = QtWidgets.QFormLayout(self)
        form.addRow("Focus isovalue", self.iso)
        form.addRow("Preset", self.preset)
        form.addRow("Style", self.style)
        form.addRow("Shading", self.shading)
        form.addRow("Lines", self.contours)
        form.addRow("", self.suggestive)
        self._volume_changed()
        window.volume_changed.connect(self._volume_changed)
        self._unobserve = scene.observe(self._scene_changed)

    def _volume_changed(self) -> None:
        volume = self.window_.volume
        lo, hi = volume.value_range
        self.iso.set_range(lo, hi, "HU" if in_hounsfield_units(volume) else "")
        speed = self.window_.speed
        self.iso.slider.sliderPressed.connect(speed.begin)
        self.iso.slider.sliderReleased.connect(speed.end)
        with QtCore.QSignalBlocker(self.preset):
            self.preset.setCurrentText(self.window_.preset_name)
        self.follow()

    # -- widgets -> scene ----------------------------------------------------------------
    def _set_iso(self, value: float) -> None:
        self.scene.focus.iso = value

    def _set_shading(self, name: str) -> None:
        self.scene.focus.shading = name

    def _set_line_kind(self, kind: str):
        def set_kind(on: bool) -> None:
            setattr(self.scene.lines, kind, on)

        return set_kind

    def _set_style(self, name: str) -> None:
        apply_style(self.scene, name)

    def _set_preset(self, name: str) -> None:
        """Take the preset's look, fitted to the scan; the view, the line choices, the speed
        settings, the lighting and the style stay."""
        chosen = initial_scene(self.window_.volume, name)
        chosen.lines = Lines.from_dict(self.scene.lines.to_dict())
        chosen.time_critical = TimeCritical.from_dict(self.scene.time_critical.to_dict())
        chosen.adaptive = Adaptive.from_dict(self.scene.adaptive.to_dict())
        chosen.lighting = Lighting.from_dict(self.scene.lighting.to_dict())
        chosen.style = Style.from_dict(self.scene.style.to_dict())
        self.window_.preset_name = name
        self.scene.update_from(chosen, keep_camera=True)

    # -- scene -> widgets ----------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        if path in ("", "focus", "style", "lines") or path.startswith(("focus.", "style.name", "lines.")):
            self.follow()

    def follow(self) -> None:
        """Show the scene's focus, style and line choices."""
        scene = self.scene
        self.iso.set_value(scene.focus.iso)
        for box, text in ((self.shading, scene.focus.shading), (self.style, scene.style.name)):
            with QtCore.QSignalBlocker(box):
                box.setCurrentText(text)
        for box, on in ((self.contours, scene.lines.contours), (self.suggestive, scene.lines.suggestive)):
            with QtCore.QSignalBlocker(box):
                box.setChecked(on)

    def close_panel(self) -> None:
        self._unobserve()
