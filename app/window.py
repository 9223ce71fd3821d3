"""The main window: the frame of the viewer.

The 3-D view (pyvistaqt) in the centre under a :class:`~fcvr_app.banner.Banner`, the File /
View / Help menus, and the panels as dock widgets the user can move, float, close and restore
(*View → Panels*); their layout is kept in the Qt settings between runs. How a panel plugs in:
see :mod:`fcvr_app` and :mod:`fcvr_app.dock_panels`.

The window owns one observed :class:`~fcvr_vtk.scene.Scene` for its whole life. The renderer's
handle, the line follower and the interaction-speed keeper belong to the volume shown and are
made again when another one is (:meth:`MainWindow.show_volume`), after which
``volume_changed`` tells the panels.
"""

from __future__ import annotations

import dataclasses
import threading
from pathlib import Path

import numpy as np

from PySide6 import QtCore, QtGui, QtWidgets

import fcvr_vtk
from fcvr_vtk.camera import camera_of_view, from_vtk_camera, volume_view
from fcvr_vtk.initial_scene import choose_preset, initial_scene
from fcvr_vtk.npr.warmup import warm_up as npr_warm_up
from fcvr_vtk.scene import Scene, SceneCamera

from . import sessions
from .banner import Banner
from .dock_panels import PANELS, Area
from .export_dialogs import install_exports
from .focus_panel import keep_view_settings
from .interaction_speed import InteractionSpeed
from .line_follow import LineFollower
from .opening import Opener
from .view import SceneView
from .view_actions import fitted_camera
from .view_actions import install as install_view_actions

__all__ = ["MainWindow", "safe_title", "settings"]

#: the key of the saved dock layout; bump when the set of default panels changes shape
LAYOUT_VERSION = 2
MENUS = ("File", "View", "Help")
#: the docks' starting width (px): the view keeps most of the window
DOCK_WIDTH = 400


def settings() -> QtCore.QSettings:
    """The application's persistent settings (layout, recent files)."""
    return QtCore.QSettings("fcvr-vtk", "fcvr-vtk")


def safe_title(volume: fcvr_vtk.Volume) -> str:
    """A window title from what identifies no patient: modality and grid size."""
    nx, ny, nz = volume.dimensions
    return f"fcvr-vtk — {volume.modality or 'volume'} {nx}×{ny}×{nz}"


class MainWindow(QtWidgets.QMainWindow):
    """The scan, rendered focus + context, the menus and the docked panels.

    ``preset`` names the preset ``scene`` was made from, for the preset chooser to show.

    Attributes
    ----------
    scene, volume, handle :
        The observed scene, the scan shown and its renderer handle
        (:func:`fcvr_vtk.add_focus_context`).
    docks : dict
        Dock title → ``QDockWidget``.
    """

    #: emitted after :meth:`show_volume` replaced the scan (``volume``, ``handle``, ``speed``)
    volume_changed = QtCore.Signal()

    def __init__(
        self,
        volume: fcvr_vtk.Volume,
        scene: Scene,
        parent=None,
        *,
        preset: str = "",
        source: Path | None = None,
        fit_camera: bool = True,
    ) -> None:
        """``fit_camera``: frame the view on the visible content (else keep ``scene.camera``,
        e.g. from a session)."""
        super().__init__(parent)
        self.scene = scene
        self.preset_name = preset
        #: the file or folder the scan came from (None: made in memory)
        self.source = source
        self.setAcceptDrops(True)
        self.resize(1280, 800)
        self.setDockOptions(
            QtWidgets.QMainWindow.DockOption.AnimatedDocks
            | QtWidgets.QMainWindow.DockOption.AllowTabbedDocks
            | QtWidgets.QMainWindow.DockOption.AllowNestedDocks
        )

        self.view = SceneView(self)
        self.view.set_background("black")
        self.banner = Banner()
        central = QtWidgets.QWidget()
        column = QtWidgets.QVBoxLayout(central)
        column.setContentsMargins(0, 0, 0, 0)
        column.setSpacing(0)
        column.addWidget(self.banner)
        column.addWidget(self.view, 1)
        self.setCentralWidget(central)
        # the image filters' machine code, loaded (or compiled) before a style first needs it
        threading.Thread(target=npr_warm_up, name="npr-warm-up", daemon=True).start()

        self.volume: fcvr_vtk.Volume | None = None
        self.handle = None
        self._attach(volume, fit_camera)
        self._unobserve = scene.observe(self._scene_changed)

        self.opener = Opener(self, self._show_loaded, settings)
        self._menus: dict[str, QtWidgets.QMenu] = {}
        self._build_menus()
        install_exports(self)
        self.docks: dict[str, QtWidgets.QDockWidget] = {}
        self._panels: list[QtWidgets.QWidget] = []
        for spec in PANELS:
            dock = self.add_panel(spec.title, spec.factory(self), spec.area, tab=spec.tab)
            dock.setVisible(not spec.hidden)
        right = [d for d in self.docks.values() if self.dockWidgetArea(d) == Area.RightDockWidgetArea]
        self.resizeDocks(right, [DOCK_WIDTH] * len(right), QtCore.Qt.Orientation.Horizontal)
        self._default_layout = self.saveState(LAYOUT_VERSION)
        self._restore_layout()

    # -- the scan and its renderer -------------------------------------------------------
    def _attach(self, volume: fcvr_vtk.Volume, fit_camera: bool) -> None:
        self.volume = volume
        self.setWindowTitle(safe_title(volume))
        if fit_camera:
            self.fit_view()
        # the line follower observes the scene before the renderer does, so that its lines are
        # in place when the renderer draws the frame for a change (one frame per slider step)
        self.lines = LineFollower(self.view, volume, self.scene, parent=self)
        # lines come from the follower (threaded, interactive while dragging), not the handle
        self.handle = fcvr_vtk.add_focus_context(self.view, volume, self.scene, follow_lines=False)
        self.speed = InteractionSpeed(self.view, self.handle, parent=self)
        self.speed.on_rest = self.camera_to_scene
        self.lines.attach(self.handle)
        self._show_renderer_warnings()
        self.banner.set_messages("loader", volume.metadata.get("warnings", []))

    def _detach(self) -> None:
        self.speed.close()
        self.lines.close()
        self.handle.remove(render=False)  # the next scan's first frame, or the window closing

    def show_volume(
        self,
        volume: fcvr_vtk.Volume,
        scene: Scene,
        preset: str = "",
        source: Path | None = None,
        fit_camera: bool = True,
    ) -> None:
        """Show ``volume`` with the settings of ``scene`` (copied into the window's scene); its
        camera framed on the visible content when ``fit_camera``."""
        self._detach()
        self.preset_name = preset
        self.source = source
        self.scene.update_from(scene)
        self._attach(volume, fit_camera)
        self.banner.set_messages("error", [])
        self.volume_changed.emit()

    def _show_loaded(self, volume: fcvr_vtk.Volume, path: Path) -> None:
        """A scan opened by the user: its preset, fitted, with the user's view settings kept."""
        preset = choose_preset(volume)
        scene = keep_view_settings(initial_scene(volume, preset), self.scene)
        self.show_volume(volume, scene, preset, source=path)

    def open_path(self, path: str | Path, series: str | None = None) -> None:
        """Open a file or folder as File → Open does (on a worker; errors in the banner)."""
        self.opener.open_path(Path(path), series)

    def show_error(self, message: str) -> None:
        """Tell the user what went wrong (the banner, until dismissed or the next scan)."""
        self.banner.set_messages("error", [message], level="error")
        self.banner.show()

    # -- the camera ---------------------------------------------------------------------
    def fit_view(self, azimuth: float | None = None, elevation: float | None = None) -> None:
        """Look from ``azimuth``/``elevation`` (default: the scene camera's, which follows the
        mouse), the head up, framed on what is visible, at zoom 1."""
        camera = self.scene.camera
        self._fit(
            camera.azimuth if azimuth is None else azimuth,
            camera.elevation if elevation is None else elevation,
            camera.parallel,
        )

    def camera_to_scene(self) -> bool:
        """Write the view as the mouse left it into ``scene.camera`` (so the console, a session
        and every scene observer see it); True when it changed the scene (whose observers drew
        the frame). Runs when an interaction ends, not per mouse event; the renderer then puts
        its camera where the scene says, which is where it is (:func:`camera_of_view` inverts
        the framing exactly), so nothing moves and nothing is written back again."""
        shown = from_vtk_camera(self.view.renderer.GetActiveCamera())
        said = volume_view(self.scene.camera, self.volume)
        if all(
            np.allclose(getattr(shown, f), getattr(said, f), rtol=1e-9, atol=1e-6)
            for f in ("position", "focal_point", "view_up", "view_angle", "parallel_scale", "parallel")
        ):
            return False
        self.scene.camera = SceneCamera(**dataclasses.asdict(camera_of_view(shown)))
        return True

    def set_parallel(self, on: bool) -> None:
        """Parallel or perspective projection, re-framed for it (the direction and the roll
        kept)."""
        camera = self.scene.camera
        self._fit(camera.azimuth, camera.elevation, on, camera.roll)

    def _fit(self, azimuth: float, elevation: float, parallel: bool, roll: float = 0.0) -> None:
        # a view taller than wide needs the width fitted too; a wider one fits the height (so
        # does a view not laid out yet: the docks leave the view wider than high)
        size = self.view.size()
        aspect = min(1.0, size.width() / max(size.height(), 1)) if self.view.isVisible() else 1.0
        self.scene.camera = fitted_camera(
            self.volume, self.scene, azimuth, elevation, parallel, aspect, roll
        )

    # -- drag and drop -------------------------------------------------------------------
    @staticmethod
    def _dropped_path(event) -> Path | None:
        urls = event.mimeData().urls() if event.mimeData().hasUrls() else []
        local = [u.toLocalFile() for u in urls if u.isLocalFile()]
        return Path(local[0]) if local else None

    def dragEnterEvent(self, event) -> None:  # noqa: N802 (Qt name)
        if self._dropped_path(event) is not None:
            event.acceptProposedAction()

    def dropEvent(self, event) -> None:  # noqa: N802 (Qt name)
        path = self._dropped_path(event)
        if path is not None:
            event.acceptProposedAction()
            self.open_path(path)

    # -- panels and menus ----------------------------------------------------------------
    def add_panel(
        self,
        title: str,
        widget: QtWidgets.QWidget,
        area: Area = Area.RightDockWidgetArea,
        *,
        tab: bool = False,
    ) -> QtWidgets.QDockWidget:
        """Dock ``widget`` as the panel ``title`` in ``area`` (tabbed onto the area's first
        panel when ``tab``), listed under *View → Panels*; returns its dock."""
        if title in self.docks:
            raise ValueError(f"a panel called {title!r} is already docked")
        dock = QtWidgets.QDockWidget(title, self)
        dock.setObjectName(f"panel-{title.lower().replace(' ', '-')}")
        scroll = QtWidgets.QScrollArea()
        scroll.setWidgetResizable(True)
        scroll.setFrameShape(QtWidgets.QFrame.Shape.NoFrame)
        scroll.setWidget(widget)
        dock.setWidget(scroll)
        first = next((d for d in self.docks.values() if self.dockWidgetArea(d) == area), None)
        self.addDockWidget(area, dock)
        if tab and first is not None:
            self.tabifyDockWidget(first, dock)
            first.raise_()
        self.docks[title] = dock
        self._panels.append(widget)
        self._panel_menu.addAction(dock.toggleViewAction())
        return dock

    def conceal_identifiers(self) -> None:
        """Hide whatever patient identifiers a panel shows (before a picture of the window)."""
        for widget in self._panels:
            if hasattr(widget, "conceal"):
                widget.conceal()

    def panel(self, title: str) -> QtWidgets.QWidget:
        """The widget of the panel ``title``."""
        return self.docks[title].widget().widget()

    def menu(self, name: str) -> QtWidgets.QMenu:
        """The menu ``"File"``, ``"View"`` or ``"Help"``."""
        return self._menus[name]

    def add_export_action(self, action: QtGui.QAction) -> None:
        """Put ``action`` in the File menu's export section (above Quit)."""
        self._menus["File"].insertAction(self._export_end, action)

    def _action(self, menu: str, text: str, slot, shortcut=None) -> QtGui.QAction:
        action = QtGui.QAction(text, self)
        if shortcut is not None:
            action.setShortcut(shortcut)
        action.triggered.connect(slot)
        self._menus[menu].addAction(action)
        return action

    def _build_menus(self) -> None:
        bar = self.menuBar()
        for name in MENUS:
            self._menus[name] = bar.addMenu(f"&{name}")
        keys = QtGui.QKeySequence.StandardKey
        file_menu = self._menus["File"]
        self._action("File", "&Open file…", self.opener.ask_file, keys.Open)
        self._action("File", "Open &folder…", self.opener.ask_folder, "Ctrl+Shift+O")
        recent = file_menu.addMenu("Open &recent")
        recent.aboutToShow.connect(lambda: self.opener.fill_recent_menu(recent))
        file_menu.addSeparator()
        self._action("File", "&Save session…", lambda: sessions.ask_save(self), keys.Save)
        self._action("File", "Open s&ession…", lambda: sessions.ask_open(self), "Ctrl+Shift+E")
        file_menu.addSeparator()
        self._export_end = file_menu.addSeparator()
        self._action("File", "&Quit", self.close, keys.Quit)
        self._panel_menu = self._menus["View"].addMenu("&Panels")
        self._action("View", "Reset panel &layout", self.reset_layout)
        self.parallel_action = install_view_actions(self)
        self._action("Help", "&About fcvr-vtk", self.show_about)

    # -- layout --------------------------------------------------------------------------
    def _restore_layout(self) -> None:
        saved = settings().value("layout/state")
        if isinstance(saved, QtCore.QByteArray):
            self.restoreState(saved, LAYOUT_VERSION)

    def reset_layout(self) -> None:
        """Every panel back where it starts, shown."""
        self.restoreState(self._default_layout, LAYOUT_VERSION)
        for dock in self.docks.values():
            dock.show()

    def layout_state(self) -> str:
        """The dock layout as text (for a session file)."""
        return bytes(self.saveState(LAYOUT_VERSION).toBase64()).decode("ascii")

    def restore_layout_state(self, text: str) -> bool:
        """Put back a layout from :meth:`layout_state`; False when it does not apply."""
        data = QtCore.QByteArray.fromBase64(text.encode("ascii"))
        return bool(self.restoreState(data, LAYOUT_VERSION))

    # -- help ----------------------------------------------------------------------------
    def show_about(self) -> None:
        from .about import about_text

        QtWidgets.QMessageBox.about(self, "About fcvr-vtk", about_text(self.view.ren_win))

    # -- scene -> frame ------------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        self._show_renderer_warnings()
        if path in ("", "camera", "camera.parallel"):
            with QtCore.QSignalBlocker(self.parallel_action):
                self.parallel_action.setChecked(self.scene.camera.parallel)

    def _show_renderer_warnings(self) -> None:
        self.banner.set_messages("renderer", self.handle.renderer_warnings)

    def closeEvent(self, event) -> None:  # noqa: N802 (Qt name)
        settings().setValue("layout/state", self.saveState(LAYOUT_VERSION))
        self._unobserve()
        for widget in self._panels:
            if hasattr(widget, "close_panel"):
                widget.close_panel()
        self.opener.cancel()
        self._detach()
        self.view.close()
        super().closeEvent(event)
