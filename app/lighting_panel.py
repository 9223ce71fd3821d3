"""The lighting panel: shadows and ambient occlusion toggles, the light's angles and the main
shadow and occlusion parameters, all live (uniforms: a drag re-renders without a shader build).

Like the focus panel, the widgets only write to ``scene.lighting`` and follow it.
"""

from __future__ import annotations

import math

from PySide6 import QtCore, QtWidgets

from fcvr_vtk.scene import Scene, light_direction

from .controls import ValueSlider, check

__all__ = ["LightingPanel", "light_angles"]


def light_angles(direction) -> tuple[float, float]:
    """(degrees left of vertical, degrees above the line of sight) of an eye-space direction;
    the inverse of :func:`fcvr_vtk.scene.light_direction`."""
    x, y, z = direction
    norm = math.sqrt(x * x + y * y + z * z)
    return math.degrees(math.atan2(-x, y)), math.degrees(math.acos(max(-1.0, min(1.0, z / norm))))


class LightingPanel(QtWidgets.QWidget):
    """Shadows / AO check boxes and sliders editing ``scene.lighting``."""

    def __init__(self, scene: Scene, parent=None) -> None:
        super().__init__(parent)
        self.scene = scene
        lighting = scene.lighting
        self.shadows = check("Shadows", lighting.shadows, self._setter("shadows"))
        self.ao = check("Ambient occlusion", lighting.ao, self._setter("ao"))
        self.left = ValueSlider(-180.0, 180.0, "°")
        self.above = ValueSlider(0.0, 90.0, "°")
        self.softness = ValueSlider(1.0, 20.0, "", decimals=0)
        self.quality = ValueSlider(0.0, 0.2, "", decimals=2)
        self.darkening = ValueSlider(0.0, 1.0, "", decimals=2)
        self.left.valueChanged.connect(self._set_angles)
        self.above.valueChanged.connect(self._set_angles)
        self.softness.valueChanged.connect(lambda v: self._set("shadow_transition", round(v)))
        self.quality.valueChanged.connect(lambda v: self._set("shadow_quality", v))
        self.darkening.valueChanged.connect(lambda v: self._set("ao_darkening", v))

        form = QtWidgets.QFormLayout(self)
        form.setContentsMargins(0, 0, 0, 0)
        form.addRow("Light, left of vertical", self.left)
        form.addRow("Light, above the view", self.above)
        form.addRow("", self.shadows)
        form.addRow("Shadow softness (N)", self.softness)
        form.addRow("Shadow quality", self.quality)
        form.addRow("", self.ao)
        form.addRow("Occlusion darkening", self.darkening)
        self.follow()
        self._unobserve = scene.observe(self._scene_changed)

    # -- widgets -> scene ----------------------------------------------------------------
    def _set(self, name: str, value) -> None:
        setattr(self.scene.lighting, name, value)

    def _setter(self, name: str):
        return lambda value: self._set(name, value)

    def _set_angles(self, _value: float) -> None:
        self.scene.lighting.direction = light_direction(self.left.value(), self.above.value())

    # -- scene -> widgets ----------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        if path == "" or path.startswith("lighting"):
            self.follow()

    def follow(self) -> None:
        """Show the scene's lighting section."""
        lighting = self.scene.lighting
        for box, on in ((self.shadows, lighting.shadows), (self.ao, lighting.ao)):
            with QtCore.QSignalBlocker(box):
                box.setChecked(on)
        left, above = light_angles(lighting.direction)
        self.left.set_value(left)
        self.above.set_value(above)
        self.softness.set_value(lighting.shadow_transition)
        self.quality.set_value(lighting.shadow_quality)
        self.darkening.set_value(lighting.ao_darkening)
        for widget in (self.softness, self.quality):
            widget.setEnabled(lighting.shadows)
        self.darkening.setEnabled(lighting.ao)

    def close_panel(self) -> None:
        """Stop following the scene."""
        self._unobserve()
