"""The focus panel: isovalue slider in data units, preset, style and shading choosers.

Widgets only write to the :class:`fcvr_vtk.scene.Scene` and follow it through its observer, so
a change made from the console or a loaded session shows up here the same way.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from PySide6 import QtCore, QtWidgets

SLIDER_STEPS = 1000


class ValueSlider(QtWidgets.QWidget):
    """A horizontal slider over a float range, with the value shown in data units (with
    ``decimals`` decimals)."""

    valueChanged = QtCore.Signal(float)

    def __init__(
        self, low: float, high: float, unit: str = "", parent=None, *, decimals: int = 0
    ) -> None:
        super().__init__(parent)
        self._decimals = decimals
        self.slider = QtWidgets.QSlider(QtCore.Qt.Orientation.Horizontal)
        self.slider.setRange(0, SLIDER_STEPS)
        self.label = QtWidgets.QLabel()
        self.label.setMinimumWidth(80)
        self.label.setAlignment(QtCore.Qt.AlignmentFlag.AlignRight | QtCore.Qt.AlignmentFlag.AlignVCenter)
        layout = QtWidgets.QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.slider, 1)
        layout.addWidget(self.label)
        self.slider.valueChanged.connect(self._on_slider)
        self.set_range(low, high, unit)

    def set_range(self, low: float, high: float, unit: str = "") -> None:
        """Span ``low`` .. ``high`` (a new scan's values) from now on, keeping the value shown."""
        value = self.value() if hasattr(self, "_low") else low
        self._low, self._high = float(low), float(high) if high > low else float(low) + 1.0
        self._unit = unit
        self.set_value(value)

    def value(self) -> float:
        return self._low + (self._high - self._low) * self.slider.value() / SLIDER_STEPS

    def set_value(self, value: float) -> None:
        """Show ``value`` without emitting ``valueChanged``."""
        t = (value - self._low) / (self._high - self._low)
        with QtCore.QSignalBlocker(self.slider):
            self.slider.setValue(round(min(max(t, 0.0), 1.0) * SLIDER_STEPS))
        self._show(value)

    def _show(self, value: float) -> None:
        self.label.setText(f"{value:.{self._decimals}f} {self._unit}".strip())

    def _on_slider(self, _: int) -> None:
        value = self.value()
        self._show(value)
        self.valueChanged.emit(value)


def combo(items: list[str], on_change: Callable[[str], None]) -> QtWidgets.QComboBox:
    box = QtWidgets.QComboBox()
    box.addItems(items)
    box.currentTextChanged.connect(on_change)
    return box


def check(text: str, on: bool, on_change: Callable[[bool], None]) -> QtWidgets.QCheckBox:
    box = QtWidgets.QCheckBox(text)
    box.setChecked(on)
    box.toggled.connect(on_change)
    return box


class DragHooks(Protocol):
    """What brackets a drag (the window's :class:`~.interaction_speed.InteractionSpeed`: the
    time-critical keeper holds the frame rate between ``begin`` and ``end``)."""

    def begin(self, *_) -> None: ...

    def end(self, *_) -> None: ...


def bracket_drags(hooks: DragHooks | None, *pairs) -> None:
    """Connect each (pressed, released) signal pair to ``hooks``' begin and end."""
    if hooks is None:
        return
    for pressed, released in pairs:
        pressed.connect(hooks.begin)
        released.connect(hooks.end)
