"""The region panel in the window: its 3-D widgets write the region and the clip into the scene
and follow it (a loaded scene moves them), the lens follows the mouse, reset puts the crop box
on the volume's bounds; everything it sets survives the scene's JSON."""

from __future__ import annotations

import os

import numpy as np
import pytest

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


@pytest.fixture
def panel(qtbot):
    from pyvistaqt import QtInteractor

    from fcvr_app.region_panel import RegionPanel
    from fcvr_vtk import Volume
    from fcvr_vtk.scene import Scene

    volume = Volume(np.zeros((20, 30, 40), np.float32), (1.0, 1.5, 2.0), (10.0, -5.0, 0.0),
                    np.eye(3))
    view = QtInteractor()
    view.resize(200, 160)
    qtbot.addWidget(view)
    view.show()
    qtbot.waitExposed(view)
    p = RegionPanel(Scene(), volume, view)
    qtbot.addWidget(p)
    yield p
    p.close_panel()
    view.close()


def test_the_sphere_and_box_widgets_edit_and_follow_the_region(panel) -> None:
    scene = panel.scene
    panel.kind.setCurrentText("sphere")
    assert scene.region.kind == "sphere" and panel.sphere.GetEnabled()
    panel.sphere.SetCenter(12.0, 3.0, 7.0)
    panel.sphere.SetRadius(4.5)
    panel.sphere.InvokeEvent("InteractionEvent")
    assert scene.region.center == (12.0, 3.0, 7.0) and scene.region.radius == 4.5
    scene.region.kind = "box"
    assert not panel.sphere.GetEnabled() and panel.region_box.widget.GetEnabled()
    assert panel.kind.currentText() == "box"
    panel.region_box.place([0.0, 10.0, -4.0, 4.0, 1.0, 3.0])
    panel.region_box.widget.InvokeEvent("InteractionEvent")
    assert np.allclose(scene.region.center, (5.0, 0.0, 2.0))
    assert np.allclose(scene.region.size, (10.0, 8.0, 2.0))
    # the scene moves the widget (a loaded session, the console)
    scene.region.center, scene.region.size = (1.0, 2.0, 3.0), (2.0, 2.0, 2.0)
    assert np.allclose(panel.region_box.bounds(), [0, 2, 1, 3, 2, 4])


def test_crop_box_planes_and_reset(panel) -> None:
    scene = panel.scene
    panel.reset_all()
    b = np.asarray(panel.volume.bounds)
    assert np.allclose(np.asarray(scene.clip.crop_size), b[1::2] - b[0::2])
    panel.crop.setChecked(True)
    assert scene.clip.crop and panel.crop_box.widget.GetEnabled()
    panel.crop_box.place([12.0, 20.0, -5.0, 10.0, 0.0, 30.0])
    panel.crop_box.widget.InvokeEvent("InteractionEvent")
    assert np.allclose(scene.clip.crop_center, (16.0, 2.5, 15.0))
    panel.add_plane.click()
    assert len(scene.clip.planes) == 1 and len(panel.planes) == 1
    widget, rep = panel.planes[0]
    rep.SetNormal(0.0, 0.0, 1.0)
    widget.InvokeEvent("InteractionEvent")
    assert np.allclose(scene.clip.planes[0][3:], (0.0, 0.0, 1.0))
    from fcvr_vtk.scene import Scene

    assert Scene.from_json(scene.to_json()).clip == scene.clip
    panel.remove_planes.click()
    assert scene.clip.planes == () and panel.planes == []
    panel.reset_all()
    assert not scene.clip.crop and not panel.crop_box.widget.GetEnabled()


def test_the_lens_follows_the_mouse(panel) -> None:
    scene = panel.scene
    scene.region.kind = "lens"
    w, h = panel.plotter.render_window.GetSize()
    interactor = panel.plotter.iren.interactor
    interactor.SetEventPosition(w // 4, h // 4)  # VTK's y runs up
    interactor.InvokeEvent("MouseMoveEvent")
    assert np.allclose(scene.region.lens_center, (0.25, 0.75), atol=2 / min(w, h))
    scene.region.kind = "none"
    interactor.SetEventPosition(w // 2, h // 2)
    interactor.InvokeEvent("MouseMoveEvent")
    assert np.allclose(scene.region.lens_center, (0.25, 0.75), atol=2 / min(w, h))


def test_an_unusable_mask_is_shown_and_not_set(panel, tmp_path) -> None:
    panel.set_mask(tmp_path / "missing.nrrd")
    assert panel.scene.region.kind == "none" and "cannot read" in panel.mask_label.text()


def test_the_window_docks_the_panel_and_it_follows_another_scan(qtbot) -> None:
    from fcvr_app.window import MainWindow
    from fcvr_vtk import Volume
    from fcvr_vtk.initial_scene import initial_scene

    g = np.mgrid[:24, :24, :24].astype(np.float32) - 11.5
    volume = Volume((1000 - 60 * np.sqrt((g**2).sum(0))).astype(np.float32), modality="CT")
    w = MainWindow(volume, initial_scene(volume))
    qtbot.addWidget(w)
    panel = w.panel("Region and clipping")
    panel.kind.setCurrentText("box")
    assert w.scene.region.kind == "box" and w.handle.focus_context.focus_active
    other = Volume(np.zeros((10, 12, 14), np.float32), (2.0, 2.0, 2.0), (100.0, 0.0, 0.0))
    w.show_volume(other, initial_scene(other))
    panel.reset_all()
    assert np.allclose(w.scene.clip.crop_center, other.center)
    w.close()
