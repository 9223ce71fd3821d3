"""A form of scene fields: one widget per field, each writing its field and following it.

The panels describe their simple parameters as :class:`Field` rows (section, field, label,
widget kind and range) instead of building and wiring each widget by hand. Like every control
of the window, a widget only writes to the :class:`~fcvr_vtk.scene.Scene` and follows the
scene's observer, so a change from the console, a style or a loaded session shows at once.
Sliders are uniforms for the renderer where the field is one (no shader rebuild while dragging).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

from PySide6 import QtCore, QtGui, QtWidgets

from fcvr_vtk.scene import Scene

from .controls import DragHooks, ValueSlider, bracket_drags

__all__ = ["Field", "SceneForm", "ColorButton"]


@dataclasses.dataclass(frozen=True)
class Field:
    """One row: ``kind`` is "slider" (float in [low, high] with ``decimals``), "float" (a
    numeric field in [low, high] with ``decimals``), "int" (spin box in [low, high]), "check", "choice" (``choices``) or "color". ``enabled_by`` names a boolean
    field of the same section that greys this row out while it is off; ``shown_when`` =
    (field, value) shows the row only while that field of the section has that value (the
    parameters of the chosen edge detector)."""

    section: str
    name: str
    label: str
    kind: str
    low: float = 0.0
    high: float = 1.0
    decimals: int = 2
    unit: str = ""
    choices: tuple[Any, ...] = ()
    enabled_by: str = ""
    shown_when: tuple[str, Any] | None = None
    tip: str = ""


class ColorButton(QtWidgets.QPushButton):
    """A button showing a colour; a click opens the colour dialog. ``colorChanged`` gives
    (r, g, b) in [0, 1]."""

    colorChanged = QtCore.Signal(tuple)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setFixedWidth(60)
        self._rgb = (1.0, 1.0, 1.0)
        self.clicked.connect(self._choose)

    def color(self) -> tuple[float, float, float]:
        return self._rgb

    def set_color(self, rgb: Sequence[float]) -> None:
        """Show ``rgb`` without emitting ``colorChanged``."""
        self._rgb = tuple(float(c) for c in rgb)  # type: ignore[assignment]
        r, g, b = (round(255 * c) for c in self._rgb)
        self.setStyleSheet(f"background-color: rgb({r}, {g}, {b});")

    def _choose(self) -> None:
        chosen = QtWidgets.QColorDialog.getColor(QtGui.QColor.fromRgbF(*self._rgb), self)
        if chosen.isValid():
            self.set_color((chosen.redF(), chosen.greenF(), chosen.blueF()))
            self.colorChanged.emit(self._rgb)


class SceneForm(QtWidgets.QWidget):
    """The rows of ``fields`` in a form layout; :attr:`widgets` maps ``"section.name"`` to its
    widget. ``drags`` (the window's time-critical keeper) brackets every slider drag."""

    def __init__(
        self,
        scene: Scene,
        fields: Sequence[Field],
        parent=None,
        *,
        drags: DragHooks | None = None,
    ) -> None:
        super().__init__(parent)
        self.scene = scene
        self.fields = list(fields)
        self.widgets: dict[str, QtWidgets.QWidget] = {}
        self.layout_ = QtWidgets.QFormLayout(self)
        self.layout_.setContentsMargins(0, 0, 0, 0)
        for f in self.fields:
            widget = self._make(f)
            if f.tip:
                widget.setToolTip(f.tip)
            if isinstance(widget, ValueSlider):
                bracket_drags(drags, (widget.slider.sliderPressed, widget.slider.sliderReleased))
            self.widgets[f"{f.section}.{f.name}"] = widget
            self.layout_.addRow("" if f.kind == "check" else f.label, widget)
        self.follow()
        self._unobserve = scene.observe(self._scene_changed)

    def widget(self, section: str, name: str) -> QtWidgets.QWidget:
        return self.widgets[f"{section}.{name}"]

    # -- widgets -> scene ----------------------------------------------------------------
    def _make(self, f: Field) -> QtWidgets.QWidget:
        write = self._writer(f)
        if f.kind == "slider":
            w = ValueSlider(f.low, f.high, f.unit, decimals=f.decimals)
            w.valueChanged.connect(write)
        elif f.kind in ("int", "float"):
            w = QtWidgets.QSpinBox() if f.kind == "int" else QtWidgets.QDoubleSpinBox()
            if f.kind == "int":
                w.setRange(int(f.low), int(f.high))
            else:
                w.setDecimals(f.decimals)
                w.setRange(f.low, f.high)
                w.setKeyboardTracking(False)  # typed digits apply on Enter
            if f.unit:
                w.setSuffix(f" {f.unit}")
            w.valueChanged.connect(write)
        elif f.kind == "check":
            w = QtWidgets.QCheckBox(f.label)
            w.toggled.connect(write)
        elif f.kind == "choice":
            w = QtWidgets.QComboBox()
            w.addItems([str(c) for c in f.choices])
            w.currentIndexChanged.connect(lambda i, f=f, write=write: write(f.choices[i]))
        elif f.kind == "color":
            w = ColorButton()
            w.colorChanged.connect(write)
        else:
            raise ValueError(f"unknown field kind {f.kind!r}")
        return w

    def _writer(self, f: Field) -> Callable[[Any], None]:
        def write(value: Any) -> None:
            if f.kind == "int":
                value = int(value)
            setattr(getattr(self.scene, f.section), f.name, value)

        return write

    # -- scene -> widgets ----------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        sections = {f.section for f in self.fields}
        if path == "" or path.split(".", 1)[0] in sections:
            self.follow()

    def follow(self) -> None:
        """Show the scene's values (without writing them back)."""
        for f in self.fields:
            section = getattr(self.scene, f.section)
            value = getattr(section, f.name)
            w = self.widgets[f"{f.section}.{f.name}"]
            with QtCore.QSignalBlocker(w):
                if f.kind == "slider":
                    w.set_value(value)
                elif f.kind == "int":
                    w.setValue(int(value))
                elif f.kind == "float":
                    w.setValue(float(value))
                elif f.kind == "check":
                    w.setChecked(bool(value))
                elif f.kind == "choice":
                    w.setCurrentIndex(f.choices.index(value) if value in f.choices else -1)
                elif f.kind == "color":
                    w.set_color(value)
            if f.enabled_by:
                on = bool(getattr(section, f.enabled_by))
                w.setEnabled(on)
                label = self.layout_.labelForField(w)
                if label is not None:
                    label.setEnabled(on)
            if f.shown_when is not None:
                name, wanted = f.shown_when
                self.layout_.setRowVisible(w, getattr(section, name) == wanted)

    def close_form(self) -> None:
        """Stop following the scene."""
        self._unobserve()
