"""The window's frame: menus, docks that move, close and come back, the panel hook, About."""

from __future__ import annotations

import os

import pytest

from app_fixtures import ball_volume, window  # noqa: F401 (a fixture)

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


def _menu_texts(menu) -> list[str]:
    return [a.text().replace("&", "") for a in menu.actions() if not a.isSeparator()]


def test_menus_and_panels_close_and_come_back_from_the_view_menu(window, qtbot):
    assert [m.title().replace("&", "") for m in (window.menu(n) for n in ("File", "View", "Help"))] == [
        "File", "View", "Help"
    ]
    assert "Quit" in _menu_texts(window.menu("File"))
    panels = window._panel_menu
    assert {"Focus", "Lighting", "Performance"} <= set(_menu_texts(panels))
    dock = window.docks["Lighting"]
    features = dock.features()
    Feature = type(features)
    for needed in (Feature.DockWidgetClosable, Feature.DockWidgetMovable, Feature.DockWidgetFloatable):
        assert features & needed
    dock.close()
    assert not dock.isVisible()
    toggle = next(a for a in panels.actions() if a.text() == "Lighting")
    assert not toggle.isChecked()
    toggle.trigger()
    assert dock.isVisible()
    dock.close()
    window.reset_layout()
    assert dock.isVisible()


def test_a_panel_plugs_in_and_its_layout_round_trips(window):
    from PySide6 import QtCore, QtGui, QtWidgets

    label = QtWidgets.QLabel("extra")
    dock = window.add_panel("Extra", label, QtCore.Qt.DockWidgetArea.LeftDockWidgetArea)
    assert window.panel("Extra") is label
    assert window.dockWidgetArea(dock) == QtCore.Qt.DockWidgetArea.LeftDockWidgetArea
    with pytest.raises(ValueError, match="already"):
        window.add_panel("Extra", QtWidgets.QLabel())
    export = QtGui.QAction("Export something…", window)
    window.add_export_action(export)
    texts = _menu_texts(window.menu("File"))
    assert texts.index("Export something…") < texts.index("Quit")

    state = window.layout_state()
    window.addDockWidget(QtCore.Qt.DockWidgetArea.RightDockWidgetArea, dock)
    assert window.dockWidgetArea(dock) == QtCore.Qt.DockWidgetArea.RightDockWidgetArea
    assert window.restore_layout_state(state)
    assert window.dockWidgetArea(dock) == QtCore.Qt.DockWidgetArea.LeftDockWidgetArea


def test_the_layout_is_kept_for_the_next_window(qtbot):
    from fcvr_app.window import MainWindow
    from fcvr_vtk.initial_scene import initial_scene

    volume = ball_volume()
    first = MainWindow(volume, initial_scene(volume))
    qtbot.addWidget(first)
    first.show()
    first.docks["Lighting"].setFloating(True)
    first.close()
    second = MainWindow(volume, initial_scene(volume))
    qtbot.addWidget(second)
    second.show()
    assert second.docks["Lighting"].isFloating()
    second.reset_layout()
    assert not second.docks["Lighting"].isFloating()
    second.close()


def test_about_names_the_version_the_sample_licences_and_the_gl_renderer(window):
    import fcvr_vtk
    from fcvr_app.about import about_text

    window.view.render()
    text = about_text(window.view.ren_win)
    assert fcvr_vtk.__version__ in text
    assert "Apache-2.0" in text and "CC BY 4.0" in text and "volvis" in text
    assert "llvmpipe" in text.lower() or "mesa" in text.lower() or "nvidia" in text.lower()


def test_renderer_warnings_show_in_the_banner(window):
    lo, hi = window.volume.value_range
    window.scene.focus.iso = hi + 1000.0  # outside the data: the renderer says so
    assert window.banner.isVisibleTo(window) and window.banner.messages()
    window.scene.focus.iso = (lo + hi) / 2
    assert not window.banner.messages()
