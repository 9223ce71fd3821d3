"""A histogram of the scan's values (log counts) drawn under an editor: the isovalue marker of
the focus panel, the transfer-function points of the context panel.

:class:`HistogramView` maps data values to x and a [0, 1] quantity to y and paints the bars;
subclasses paint their overlay in :meth:`paint_overlay` and take the mouse.
"""

from __future__ import annotations

import numpy as np
from PySide6 import QtCore, QtGui, QtWidgets

from fcvr_vtk.histogram import Histogram

__all__ = ["HistogramView", "IsoHistogram"]

MARGIN = 4
BAR_COLOR = QtGui.QColor(120, 120, 130)
BACKGROUND = QtGui.QColor(28, 28, 32)


class HistogramView(QtWidgets.QWidget):
    """The log-count bars of ``histogram`` over the plot area."""

    def __init__(self, histogram: Histogram, parent=None, *, height: int = 90) -> None:
        super().__init__(parent)
        self.set_histogram(histogram)
        self.setMinimumHeight(height)
        self.setMinimumWidth(200)
        self.setSizePolicy(QtWidgets.QSizePolicy.Policy.Expanding, QtWidgets.QSizePolicy.Policy.Fixed)
        self.bottom_band = 0  # pixels under the plot area (the context editor's colour strip)

    def set_histogram(self, histogram: Histogram) -> None:
        """Show ``histogram`` (another scan's) from now on."""
        self.histogram = histogram
        self.low, self.high = float(histogram.edges[0]), float(histogram.edges[-1])
        self.update()

    # -- coordinates ---------------------------------------------------------------------
    def plot_rect(self) -> QtCore.QRectF:
        r = QtCore.QRectF(self.rect()).adjusted(MARGIN, MARGIN, -MARGIN, -MARGIN)
        r.setBottom(r.bottom() - self.bottom_band)
        return r

    def to_x(self, value: float | np.ndarray):
        r = self.plot_rect()
        return r.left() + (np.asarray(value, float) - self.low) / (self.high - self.low) * r.width()

    def to_value(self, x: float) -> float:
        r = self.plot_rect()
        t = min(max((x - r.left()) / max(r.width(), 1.0), 0.0), 1.0)
        return self.low + t * (self.high - self.low)

    def to_y(self, fraction: float | np.ndarray):
        r = self.plot_rect()
        return r.bottom() - np.asarray(fraction, float) * r.height()

    def to_fraction(self, y: float) -> float:
        r = self.plot_rect()
        return min(max((r.bottom() - y) / max(r.height(), 1.0), 0.0), 1.0)

    # -- painting ------------------------------------------------------------------------
    def paintEvent(self, _event) -> None:  # noqa: N802 (Qt name)
        p = QtGui.QPainter(self)
        p.setRenderHint(QtGui.QPainter.RenderHint.Antialiasing)
        p.fillRect(self.rect(), BACKGROUND)
        self.paint_bars(p)
        self.paint_overlay(p)
        p.end()

    def bar_heights(self) -> np.ndarray:
        """Each bin's height as a fraction of the plot: log counts over the largest."""
        logs = self.histogram.log_counts
        top = logs.max()
        return logs / top if top > 0 else logs

    def paint_bars(self, p: QtGui.QPainter) -> None:
        edges, heights = self.histogram.edges, self.bar_heights()
        x0, x1 = self.to_x(edges[:-1]), self.to_x(edges[1:])
        bottom = self.plot_rect().bottom()
        tops = self.to_y(heights)
        p.setPen(QtCore.Qt.PenStyle.NoPen)
        p.setBrush(BAR_COLOR)
        for a, b, t in zip(x0, x1, tops):
            p.drawRect(QtCore.QRectF(a, t, max(b - a, 1.0), bottom - t))

    def paint_overlay(self, p: QtGui.QPainter) -> None:
        """Drawn over the bars (nothing here)."""


class IsoHistogram(HistogramView):
    """The histogram with the isovalue as a vertical marker; a click or drag moves it
    (``valueChanged``, data units)."""

    valueChanged = QtCore.Signal(float)
    pressed = QtCore.Signal()
    released = QtCore.Signal()

    def __init__(self, histogram: Histogram, parent=None) -> None:
        super().__init__(histogram, parent)
        self.value = self.low
        self.setCursor(QtCore.Qt.CursorShape.SizeHorCursor)

    def set_value(self, value: float) -> None:
        self.value = float(value)
        self.update()

    def paint_overlay(self, p: QtGui.QPainter) -> None:
        x = float(self.to_x(self.value))
        r = self.plot_rect()
        p.setPen(QtGui.QPen(QtGui.QColor(255, 200, 60), 2))
        p.drawLine(QtCore.QPointF(x, r.top()), QtCore.QPointF(x, r.bottom()))

    def mousePressEvent(self, event) -> None:  # noqa: N802
        if event.button() == QtCore.Qt.MouseButton.LeftButton:
            self.pressed.emit()
            self._drag(event)

    def mouseMoveEvent(self, event) -> None:  # noqa: N802
        if event.buttons() & QtCore.Qt.MouseButton.LeftButton:
            self._drag(event)

    def mouseReleaseEvent(self, event) -> None:  # noqa: N802
        if event.button() == QtCore.Qt.MouseButton.LeftButton:
            self.released.emit()

    def _drag(self, event) -> None:
        value = self.to_value(event.position().x())
        self.set_value(value)
        self.valueChanged.emit(value)
