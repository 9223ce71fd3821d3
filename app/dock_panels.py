"""The panels the main window docks at start-up, in order (see :mod:`fcvr_app` for the rules).

Each entry is a :class:`PanelSpec`: a factory taking the :class:`~fcvr_app.window.MainWindow`
and returning the panel's widget, the dock title (also its entry under *View → Panels* and,
lower-cased, the key its place is saved under) and the dock area it starts in. Panels sharing an
area after the first start as tabs of the first (``tab=True``) or stacked under it.

The panels themselves take the scene and the scan (and the view and its handle where they need
them), so they work outside the window too; the factories connect them to the window: slider
drags to its time-critical keeper, another opened scan to their ``set_volume`` / ``set_handle``.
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
    hidden: bool = False  # starts closed (View → Panels opens it)


class WindowDrags:
    """Drag hooks (:class:`~fcvr_app.controls.DragHooks`) forwarding to the window's current
    :class:`~fcvr_app.interaction_speed.InteractionSpeed` (a new one comes with each scan)."""

    def __init__(self, window) -> None:
        self.window = window

    def begin(self, *_) -> None:
        self.window.speed.begin()

    def end(self, *_) -> None:
        self.window.speed.end()


def _focus(window):
    from .focus_panel import FocusPanel

    panel = FocusPanel(window.scene, window.volume, drags=WindowDrags(window))
    window.volume_changed.connect(lambda: panel.set_volume(window.volume))
    return panel


def _context(window):
    from .context_panel import ContextPanel

    panel = ContextPanel(
        window.scene, window.volume, preset=window.preset_name, drags=WindowDrags(window)
    )
    panel.preset_chosen.connect(lambda name: setattr(window, "preset_name", name))

    def follow() -> None:
        panel.set_volume(window.volume)
        panel.show_preset(window.preset_name)

    window.volume_changed.connect(follow)
    return panel


def _styles(window):
    from .styles_panel import StylesPanel

    return StylesPanel(window.scene, drags=WindowDrags(window))


def _lighting(window):
    from .lighting_panel import LightingPanel

    return LightingPanel(window.scene)


def _performance(window):
    from .performance_panel import PerformancePanel

    panel = PerformancePanel(
        window.scene, window.view, window.handle, speed=window.speed, drags=WindowDrags(window)
    )
    window.volume_changed.connect(lambda: panel.set_handle(window.handle, window.speed))
    return panel


def _console(window):
    from .console import PythonConsole, console_namespace

    console = PythonConsole(console_namespace(window.scene, window.volume, window.view, window.handle))
    window.volume_changed.connect(
        lambda: console.namespace.update(volume=window.volume, handle=window.handle)
    )
    return console


def _region(window):
    from .region_panel import RegionPanel

    panel = RegionPanel(window.scene, window.volume, window.view)
    window.volume_changed.connect(lambda: panel.set_volume(window.volume))
    return panel
def _metadata(window):
    from .metadata_panel import MetadataPanel

    return MetadataPanel(window)


PANELS: list[PanelSpec] = [
    PanelSpec("Focus", _focus),
    PanelSpec("Context", _context, tab=True),
    PanelSpec("Lines & styles", _styles, tab=True),
    PanelSpec("Lighting", _lighting, tab=True),
    PanelSpec("Performance", _performance, tab=True),
    PanelSpec("Python console", _console, Area.BottomDockWidgetArea, hidden=True),
    PanelSpec("Region and clipping", _region, tab=True),
    PanelSpec("Metadata", _metadata, tab=True),
]
