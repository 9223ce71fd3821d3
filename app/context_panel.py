"""The context panel: presets with a shift along the data range, the transfer-function
editor, opacity scale, desaturation and ambient occlusion.

A preset gives the scene its look fitted to the scan (as :func:`fcvr_vtk.initial_scene` fits
it: isovalue and transfer functions); the view, line choices, speed settings, lighting and
style stay. The shift slider (3D Slicer's volume rendering module has the same) slides the
current transfer functions along the data range, from the points they had when the shift
started: a preset, an edit in the editor or a change from elsewhere sets that origin anew and
the slider back to 0. Opacity scale, desaturation and the AO parameters are uniforms; moving
points or the shift gives VTK new transfer functions (table uploads, the compiled shader kept).
"""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

import fcvr_vtk
from fcvr_vtk import presets
from fcvr_vtk.histogram import histogram_of
from fcvr_vtk.initial_scene import in_hounsfield_units, initial_scene
from fcvr_vtk.scene import Context, Scene
from fcvr_vtk.transfer_edit import shift_points

from .controls import DragHooks, ValueSlider, bracket_drags, combo
from .focus_panel import keep_view_settings
from .scene_form import Field, SceneForm
from .transfer_editor import TransferEditor

__all__ = ["ContextPanel", "apply_preset"]

CONTEXT_FIELDS = (
    Field(
        "context", "opacity_scale", "Opacity scale", "slider", 0.0, 5.0,
        tip="multiplies the context opacity (step-invariant); 1 keeps the transfer function",
    ),
    Field("context", "desaturation", "Desaturation", "slider", 0.0, 1.0),
    Field("lighting", "ao", "Ambient occlusion", "check"),
    Field("lighting", "ao_darkening", "Occlusion darkening", "slider", 0.0, 1.0, enabled_by="ao"),
    Field("lighting", "ao_opacity", "Occlusion opacity", "slider", 0.0, 1.0, enabled_by="ao"),
    Field("lighting", "ao_radius", "Occlusion radius", "slider", 1.0, 8.0, 1, "voxels", enabled_by="ao"),
)


def apply_preset(scene: Scene, volume: fcvr_vtk.Volume, name: str) -> None:
    """Give ``scene`` preset ``name``'s look fitted to ``volume``; the camera, the line
    choices, the speed settings, the lighting and the style stay (observers told once)."""
    scene.update_from(keep_view_settings(initial_scene(volume, name), scene), keep_camera=True)


class ContextPanel(QtWidgets.QWidget):
    """Edits ``scene.context`` (and the AO fields of ``scene.lighting``) for ``volume``;
    ``preset_chosen`` names each preset the user picks."""

    preset_chosen = QtCore.Signal(str)

    def __init__(
        self,
        scene: Scene,
        volume: fcvr_vtk.Volume,
        parent=None,
        *,
        preset: str = "",
        drags: DragHooks | None = None,
    ) -> None:
        super().__init__(parent)
        self.scene, self.volume = scene, volume
        self.preset = combo(presets.preset_names(), self._set_preset)
        for i, name in enumerate(presets.preset_names()):
            self.preset.setItemData(i, presets.describe(name), QtCore.Qt.ItemDataRole.ToolTipRole)
        self.show_preset(preset)
        self.shift = ValueSlider(-1.0, 1.0)
        self.shift.setToolTip("slides the transfer functions along the data range")
        self.shift.valueChanged.connect(self._set_shift)
        self.editor = TransferEditor(scene, histogram_of(volume))
        self.form = SceneForm(scene, CONTEXT_FIELDS, drags=drags)
        bracket_drags(
            drags,
            (self.shift.slider.sliderPressed, self.shift.slider.sliderReleased),
            (self.editor.pressed, self.editor.released),
        )

        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        top = QtWidgets.QFormLayout()
        top.addRow("Preset", self.preset)
        top.addRow("Shift", self.shift)
        layout.addLayout(top)
        layout.addWidget(self.editor)
        layout.addWidget(self.form)
        layout.addStretch(1)
        self._shifting = False
        self.set_volume(volume)
        self._unobserve = scene.observe(self._scene_changed)

    def set_volume(self, volume: fcvr_vtk.Volume) -> None:
        """Edit the context of ``volume`` (another scan opened) from now on."""
        self.volume = volume
        self.editor.set_histogram(histogram_of(volume))
        lo, hi = volume.value_range
        span = max(hi - lo, 1.0)
        self.shift.set_range(-span, span, "HU" if in_hounsfield_units(volume) else "")
        self._origin = self._points()
        self.shift.set_value(0.0)

    def show_preset(self, name: str) -> None:
        """Show ``name`` as the chosen preset (none when it is not one) without applying it."""
        with QtCore.QSignalBlocker(self.preset):
            self.preset.setCurrentIndex(self.preset.findText(name) if name else -1)

    def _points(self) -> tuple:
        ctx = self.scene.context
        return ctx.color_points, ctx.opacity_points

    # -- widgets -> scene ----------------------------------------------------------------
    def _set_preset(self, name: str) -> None:
        apply_preset(self.scene, self.volume, name)
        self.preset_chosen.emit(name)

    def _set_shift(self, offset: float) -> None:
        colors, opacities = self._origin
        self._shifting = True
        try:
            # one new section: one notification, one new pair of transfer functions
            fields = self.scene.context.to_dict()
            fields.update(
                color_points=shift_points(colors, offset), opacity_points=shift_points(opacities, offset)
            )
            self.scene.context = Context.from_dict(fields)
        finally:
            self._shifting = False

    # -- scene -> widgets ----------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        if self._shifting:
            return
        if path in ("", "context", "context.color_points", "context.opacity_points"):
            self._origin = self._points()
            self.shift.set_value(0.0)

    def close_panel(self) -> None:
        self._unobserve()
        self.editor.close_editor()
        self.form.close_form()
