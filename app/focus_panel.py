"""The focus panel: the isovalue over the histogram of the scan (log counts, data units: HU
for a CT) with a slider and a numeric field; focus on/off, shading model, colour, opacity and
the hit refinement.

The isovalue, colour, opacity and refinement steps are uniforms (a drag re-renders without a
shader build); focus on/off, the shading model and the refinement method are feature switches.
"""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

import fcvr_vtk
from fcvr_vtk.histogram import Histogram, histogram_of
from fcvr_vtk.initial_scene import in_hounsfield_units
from fcvr_vtk.scene import (
    REFINEMENT_METHODS, SHADING_MODELS, Adaptive, Lighting, Lines, Scene, Style, TimeCritical,
)

from .controls import DragHooks, ValueSlider, bracket_drags
from .histogram_view import IsoHistogram
from .scene_form import Field, SceneForm

__all__ = ["FocusPanel", "keep_view_settings"]

FOCUS_FIELDS = (
    Field("focus", "enabled", "Focus surface", "check"),
    Field("focus", "shading", "Shading", "choice", choices=SHADING_MODELS, enabled_by="enabled"),
    Field("focus", "color", "Colour", "color", enabled_by="enabled"),
    Field(
        "focus", "opacity", "Opacity", "slider", 0.01, 1.0, enabled_by="enabled",
        tip="below 1 the rays go on behind the surface through the context",
    ),
    Field(
        "focus", "refinement", "Refinement", "choice", choices=REFINEMENT_METHODS,
        enabled_by="enabled",
        tip="secant: regula falsi (Illinois); bisection: the thesis's halving",
    ),
    Field("focus", "bisection", "Refinement steps", "int", 0, 32, enabled_by="enabled"),
)





def keep_view_settings(chosen: Scene, current: Scene) -> Scene:
    """``chosen`` (a preset's scene) with the line choices, speed settings, lighting and style
    of ``current``: what the user set up stays when the preset or the scan changes."""
    chosen.lines = Lines.from_dict(current.lines.to_dict())
    chosen.time_critical = TimeCritical.from_dict(current.time_critical.to_dict())
    chosen.adaptive = Adaptive.from_dict(current.adaptive.to_dict())
    chosen.lighting = Lighting.from_dict(current.lighting.to_dict())
    chosen.style = Style.from_dict(current.style.to_dict())
    return chosen


class FocusPanel(QtWidgets.QWidget):
    """Edits ``scene.focus`` of ``volume``.
    ``drags`` (the window's time-critical keeper) brackets every drag."""

    def __init__(
        self,
        scene: Scene,
        volume: fcvr_vtk.Volume,
        parent=None,
        *,
        drags: DragHooks | None = None,
    ) -> None:
        super().__init__(parent)
        self.scene = scene
        self.plot = IsoHistogram(histogram_of(volume))
        self.plot.setToolTip("voxel count per value (log scale); click or drag to set the isovalue")
        self.iso = ValueSlider(0.0, 1.0)
        self.field = QtWidgets.QDoubleSpinBox()
        self.field.setDecimals(1)
        self.field.setKeyboardTracking(False)  # typed digits apply on Enter, not one by one
        self.set_volume(volume)
        for signal in (self.plot.valueChanged, self.iso.valueChanged, self.field.valueChanged):
            signal.connect(self._set_iso)
        bracket_drags(
            drags,
            (self.plot.pressed, self.plot.released),
            (self.iso.slider.sliderPressed, self.iso.slider.sliderReleased),
        )
        self.form = SceneForm(scene, FOCUS_FIELDS, drags=drags)

        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.plot)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.iso, 1)
        row.addWidget(self.field)
        iso_row = QtWidgets.QFormLayout()
        iso_row.addRow("Isovalue", row)
        layout.addLayout(iso_row)
        layout.addWidget(self.form)
        layout.addStretch(1)
        self.follow()
        self._unobserve = scene.observe(self._scene_changed)

    @property
    def histogram(self) -> Histogram:
        return self.plot.histogram

    def set_volume(self, volume: fcvr_vtk.Volume) -> None:
        """Edit the isovalue of ``volume`` (another scan opened) from now on."""
        self.plot.set_histogram(histogram_of(volume))
        self.unit = "HU" if in_hounsfield_units(volume) else ""
        lo, hi = volume.value_range
        self.iso.set_range(lo, hi, self.unit)
        with QtCore.QSignalBlocker(self.field):
            self.field.setRange(lo, hi)
            self.field.setSuffix(f" {self.unit}" if self.unit else "")
        self.follow()

    def _set_iso(self, value: float) -> None:
        self.scene.focus.iso = value

    def _scene_changed(self, path: str) -> None:
        if path in ("", "focus") or path == "focus.iso":
            self.follow()

    def follow(self) -> None:
        """Show the scene's isovalue in the marker, the slider and the field."""
        iso = self.scene.focus.iso
        self.plot.set_value(iso)
        self.iso.set_value(iso)
        with QtCore.QSignalBlocker(self.field):
            self.field.setValue(iso)

    def close_panel(self) -> None:
        self._unobserve()
        self.form.close_form()
