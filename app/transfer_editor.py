"""The context transfer-function editor: opacity points over the histogram, the colour map
under it.

Mouse (as in 3D Slicer and ParaView): drag a point to move it (it stays between its
neighbours), double-click to add one, right-click to remove one. The opacity plot's height is
rescaled to the points when they are replaced (a preset, the console), not during a drag. In the
colour strip under the plot the colour stops move the same way; a double-click on a stop
chooses its colour, elsewhere in the strip it adds a stop of the colour there.

Every edit writes ``scene.context``: new transfer functions, uploaded as VTK's lookup tables;
the compiled shader program stays (``tests/test_app_panels.py`` checks it).
"""

from __future__ import annotations

import math

import numpy as np
from PySide6 import QtCore, QtGui, QtWidgets

from fcvr_vtk.histogram import Histogram
from fcvr_vtk.scene import Scene
from fcvr_vtk.transfer_edit import insert_point, move_point, nearest_point, remove_point, value_at

from .histogram_view import HistogramView

__all__ = ["TransferEditor"]

PICK_RADIUS = 7.0
STRIP = 16  # colour strip height in pixels


def display_top(alphas) -> float:
    """The opacity at the top of the plot: 1.5 times the highest point, rounded up to 1, 2 or
    5 times a power of ten, within [0.01, 1]."""
    top = 1.5 * max([0.0, *alphas])
    if top <= 0.01:
        return 0.01
    exp = math.floor(math.log10(top))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0**exp >= top - 1e-12:
            return min(1.0, m * 10.0**exp)
    return 1.0


class TransferEditor(HistogramView):
    """Edits ``scene.context.opacity_points`` and ``color_points`` over ``histogram``."""

    pressed = QtCore.Signal()
    released = QtCore.Signal()

    def __init__(self, scene: Scene, histogram: Histogram, parent=None) -> None:
        super().__init__(histogram, parent, height=150)
        self.scene = scene
        self.bottom_band = STRIP + 2
        self.top = display_top(p[1] for p in scene.context.opacity_points)
        self._drag: tuple[str, int] | None = None  # ("opacity" | "color", index)
        self.setToolTip(
            "drag a point to move it, double-click to add one, right-click to remove one; "
            "in the colour strip: double-click a stop to choose its colour"
        )
        self._unobserve = scene.observe(self._scene_changed)

    # -- geometry ------------------------------------------------------------------------
    def strip_rect(self) -> QtCore.QRectF:
        r = self.plot_rect()
        return QtCore.QRectF(r.left(), r.bottom() + 2, r.width(), STRIP)

    def opacity_xy(self) -> np.ndarray:
        pts = np.array(self.scene.context.opacity_points, float).reshape(-1, 2)
        return np.c_[self.to_x(pts[:, 0]), self.to_y(np.minimum(pts[:, 1] / self.top, 1.0))]

    def color_xy(self) -> np.ndarray:
        xs = np.array([p[0] for p in self.scene.context.color_points], float)
        return np.c_[self.to_x(xs), np.full(len(xs), self.strip_rect().center().y())]

    def _target(self, pos: QtCore.QPointF) -> tuple[str, int | None]:
        """What is under ``pos``: ("opacity" | "color", the point index or None)."""
        if pos.y() > self.plot_rect().bottom():
            return "color", nearest_point(self.color_xy(), (pos.x(), pos.y()), PICK_RADIUS)
        return "opacity", nearest_point(self.opacity_xy(), (pos.x(), pos.y()), PICK_RADIUS)

    # -- painting ------------------------------------------------------------------------
    def paint_overlay(self, p: QtGui.QPainter) -> None:
        xy = self.opacity_xy()
        p.setPen(QtGui.QPen(QtGui.QColor(240, 240, 240), 1.5))
        p.setBrush(QtCore.Qt.BrushStyle.NoBrush)
        p.drawPolyline(QtGui.QPolygonF([QtCore.QPointF(x, y) for x, y in xy]))
        p.setBrush(QtGui.QColor(255, 255, 255))
        for x, y in xy:
            p.drawEllipse(QtCore.QPointF(x, y), 4, 4)
        p.setPen(QtGui.QColor(200, 200, 200))
        p.drawText(self.plot_rect().adjusted(4, 2, -4, 0), QtCore.Qt.AlignmentFlag.AlignRight, f"opacity {self.top:g}")
        strip = self.strip_rect()
        gradient = QtGui.QLinearGradient(strip.left(), 0, strip.right(), 0)
        for value, r, g, b in self.scene.context.color_points:
            t = (value - self.low) / (self.high - self.low)
            if 0.0 <= t <= 1.0:
                gradient.setColorAt(t, QtGui.QColor.fromRgbF(r, g, b))
        for t in (0.0, 1.0):  # the ends take the nearest point's colour (VTK clamps)
            gradient.setColorAt(t, QtGui.QColor.fromRgbF(*value_at(self.scene.context.color_points, self.low + t * (self.high - self.low))))
        p.setPen(QtCore.Qt.PenStyle.NoPen)
        p.fillRect(strip, gradient)
        p.setPen(QtGui.QPen(QtGui.QColor(255, 255, 255), 1))
        for (x, y), point in zip(self.color_xy(), self.scene.context.color_points):
            p.setBrush(QtGui.QColor.fromRgbF(*point[1:]))
            p.drawRect(QtCore.QRectF(x - 4, y - 6, 8, 12))

    # -- mouse ---------------------------------------------------------------------------
    def mousePressEvent(self, event) -> None:  # noqa: N802 (Qt name)
        kind, index = self._target(event.position())
        if index is None:
            return
        if event.button() == QtCore.Qt.MouseButton.RightButton:
            self._remove(kind, index)
        elif event.button() == QtCore.Qt.MouseButton.LeftButton:
            self._drag = (kind, index)
            self.pressed.emit()

    def mouseMoveEvent(self, event) -> None:  # noqa: N802
        if self._drag is None:
            return
        kind, index = self._drag
        pos = event.position()
        ctx = self.scene.context
        if kind == "opacity":
            alpha = self.to_fraction(pos.y()) * self.top
            ctx.opacity_points = move_point(ctx.opacity_points, index, self.to_value(pos.x()), (alpha,))
        else:
            ctx.color_points = move_point(ctx.color_points, index, self.to_value(pos.x()))

    def mouseReleaseEvent(self, _event) -> None:  # noqa: N802
        if self._drag is not None:
            self._drag = None
            self.released.emit()

    def mouseDoubleClickEvent(self, event) -> None:  # noqa: N802
        if event.button() != QtCore.Qt.MouseButton.LeftButton:
            return
        self._drag = None
        pos = event.position()
        kind, index = self._target(pos)
        ctx = self.scene.context
        value = self.to_value(pos.x())
        if kind == "color":
            if index is None:
                ctx.color_points = insert_point(ctx.color_points, value)[0]
            else:
                self._choose_color(index)
        elif index is None:
            alpha = self.to_fraction(pos.y()) * self.top
            ctx.opacity_points = insert_point(ctx.opacity_points, value, (alpha,))[0]

    def _remove(self, kind: str, index: int) -> None:
        ctx = self.scene.context
        if kind == "opacity":
            ctx.opacity_points = remove_point(ctx.opacity_points, index)
        else:
            ctx.color_points = remove_point(ctx.color_points, index)

    def _choose_color(self, index: int) -> None:
        point = self.scene.context.color_points[index]
        chosen = QtWidgets.QColorDialog.getColor(QtGui.QColor.fromRgbF(*point[1:]), self)
        if chosen.isValid():
            ctx = self.scene.context
            rgb = (chosen.redF(), chosen.greenF(), chosen.blueF())
            ctx.color_points = move_point(ctx.color_points, index, point[0], rgb)

    # -- scene -> view -------------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        if path in ("", "context") or path.startswith("context."):
            if self._drag is None and path != "context.color_points":
                self.top = display_top(p[1] for p in self.scene.context.opacity_points)
            self.update()

    def close_editor(self) -> None:
        self._unobserve()
