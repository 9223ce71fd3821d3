"""The panels the main window docks at start-up, in order (see :mod:`fcvr_app` for the rules).

Each entry is a :class:`PanelSpec`: a factory taking the :class:`~fcvr_app.window.MainWindow`
and returning the panel's widget, the dock title (also its entry under *View → Panels* and,
lower-cased, the key its place is saved under) and the dock area it starts in. Panels sharing an
area after the first start as tabs of the first (``tab=True``) or stacked under it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from PySide6 import QtCore, QtWidgets

Area = QtCore.Qt.DockWidgetArea


@dataclasses.dataclass(frozen=True)
class PanelSpec:
    title: str
    factory: Callable[..., QtWidgets.QWidget]
    area: Area = Area.RightDockWidgetArea
    tab: bool = False


def _focus(window):
    from .focus_panel import FocusPanel

    return FocusPanel(window)


def _lighting(window):
    from .lighting_panel import LightingPanel

    return LightingPanel(window.scene)


def _speed(window):
    from .speed_panel import SpeedPanel

    return SpeedPanel(window)


PANELS: list[PanelSpec] = [
    PanelSpec("Focus", _focus),
    PanelSpec("Lighting", _lighting),
    PanelSpec("Performance", _speed, tab=True),
]
