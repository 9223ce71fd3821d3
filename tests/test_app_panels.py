"""The window's panels under a real (virtual) X display: each edits the scene, the view changes,
and the panel follows changes made elsewhere (the console)."""

from __future__ import annotations

import os

import numpy as np
import pytest

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


from test_app import sample_volume, window  # noqa: E402, F401  (the window fixtures)
from app_fixtures import view_frame  # noqa: E402


def _changed(a: np.ndarray, b: np.ndarray) -> float:
    """Share of pixels that changed visibly."""
    return float(np.mean(np.abs(a - b).max(axis=-1) > 24))


def test_focus_panel_isovalue_slider_field_and_histogram(window, qtbot):
    panel = window.panel("Focus")
    fcv = window.handle.focus_context
    first = view_frame(window)
    builds = fcv.shader_builds
    panel.iso.slider.setValue(panel.iso.slider.value() + 150)
    assert window.scene.focus.iso > 300
    moved = view_frame(window)
    assert fcv.shader_builds == builds, "the isovalue slider rebuilt the shader"
    assert _changed(first, moved) > 0.01
    assert panel.field.value() == pytest.approx(window.scene.focus.iso, abs=0.05)
    panel.field.setValue(150.0)  # the numeric field
    assert window.scene.focus.iso == 150.0
    assert panel.plot.value == 150.0 and abs(panel.iso.value() - 150.0) < 5
    window.scene.focus.iso = 500.0  # from the console: all three follow
    assert panel.field.value() == 500.0 and panel.plot.value == 500.0
    assert panel.field.suffix() == " HU"
    # the plotted histogram is the scan's
    counts = np.histogram(window.volume.array, bins=panel.histogram.edges)[0]
    assert np.array_equal(panel.histogram.counts, counts)
    assert panel.histogram.edges[0] == window.volume.value_range[0]
    panel.form.widget("focus", "shading").setCurrentText("cel")
    assert window.scene.focus.shading == "cel"
    panel.form.widget("focus", "enabled").setChecked(False)
    assert not window.scene.focus.enabled and not panel.form.widget("focus", "opacity").isEnabled()


def test_focus_histogram_click_sets_the_isovalue(window, qtbot):
    from PySide6 import QtCore

    from fcvr_app.focus_panel import FocusPanel

    panel = FocusPanel(window.scene, window.volume)
    qtbot.addWidget(panel)
    panel.resize(400, 300)
    panel.show()
    qtbot.waitExposed(panel)
    x = float(panel.plot.to_x(1000.0))
    qtbot.mouseClick(panel.plot, QtCore.Qt.MouseButton.LeftButton, pos=QtCore.QPoint(round(x), 40))
    step = np.ptp(window.volume.value_range) / panel.plot.plot_rect().width()
    assert abs(window.scene.focus.iso - 1000.0) <= step
    panel.close_panel()


def test_context_preset_and_shift_change_the_image(window, qtbot):
    panel = window.panel("Context")
    first = view_frame(window)
    window.scene.context.desaturation = 0.1  # switches the desaturation code in (a rebuild)
    view_frame(window)
    builds = window.handle.focus_context.shader_builds
    panel.form.widget("context", "desaturation").slider.setValue(1000)  # then a uniform
    assert window.scene.context.desaturation == 1.0
    grey = view_frame(window)
    assert window.handle.focus_context.shader_builds == builds, "desaturation rebuilt the shader"
    saturation = lambda im: float(np.mean(im.max(-1) - im.min(-1)))  # noqa: E731
    assert saturation(grey) < 0.8 * saturation(first), "the context kept its colours"
    window.scene.context.desaturation = 0.0
    panel.preset.setCurrentText("ct-skin")
    assert window.scene.focus.iso == -400.0
    skin = view_frame(window)
    assert _changed(first, skin) > 0.05, "the ct-skin preset changed nothing"
    before = window.scene.context.opacity_points
    panel.shift.set_value(0.0)
    panel.shift.slider.setValue(panel.shift.slider.value() + 50)  # +1/20 of the slider
    offset = window.scene.context.opacity_points[0][0] - before[0][0]
    assert offset == pytest.approx(2 * np.ptp(window.volume.value_range) / 20, rel=1e-3)
    assert all(
        a[0] - b[0] == pytest.approx(offset) and a[1:] == b[1:]
        for a, b in zip(window.scene.context.opacity_points, before)
    )
    panel.shift.slider.setValue(panel.shift.slider.value() - 50)  # back to the origin
    assert np.allclose(window.scene.context.opacity_points, before)
    window.scene.context.opacity_scale = 2.0  # from elsewhere: the slider follows
    assert panel.form.widget("context", "opacity_scale").value() == pytest.approx(2.0, abs=0.01)
    assert window.preset_name == "ct-skin"


def test_transfer_function_edits_keep_the_compiled_shader_program(window, qtbot):
    """A point dragged in the Context editor, the preset shift and a colour stop moved: VTK
    regenerates the shader source (its property's MTime includes the transfer functions) but
    the source is the same, so its shader cache hands back the same compiled program — no
    GLSL compile; the new tables are texture uploads. The image changes each time."""
    from PySide6 import QtCore
    from vtkmodules.vtkCommonCore import vtkCommand

    fcv = window.handle.focus_context
    cache = window.view.ren_win.GetShaderCache()
    programs = []
    tag = fcv.mapper.AddObserver(
        vtkCommand.VolumeMapperRenderEndEvent,
        lambda *_: programs.append(cache.GetLastShaderBound().GetAddressAsString("vtkObject")),
    )
    panel = window.panel("Context")
    window.docks["Context"].raise_()
    editor = panel.editor
    qtbot.waitExposed(editor)
    frames = [view_frame(window)]
    colors = window.scene.context.color_points
    window.scene.context.color_points = tuple((v, 1.0, 0.1, 0.1) for v, *_ in colors)  # all red
    frames.append(view_frame(window))
    points = window.scene.context.opacity_points
    i = max(range(len(points)), key=lambda k: points[k][1])  # the most opaque point
    at = lambda v, a: QtCore.QPoint(round(float(editor.to_x(v))), round(float(editor.to_y(a / editor.top))))  # noqa: E731
    Left = QtCore.Qt.MouseButton.LeftButton
    qtbot.mousePress(editor, Left, pos=at(*points[i]))
    qtbot.mouseMove(editor, pos=at(points[i][0], editor.top))
    qtbot.mouseRelease(editor, Left, pos=at(points[i][0], editor.top))
    assert window.scene.context.opacity_points[i][1] > 1.2 * points[i][1]
    frames.append(view_frame(window))
    panel.shift.slider.setValue(panel.shift.slider.value() + 100)
    frames.append(view_frame(window))
    fcv.mapper.RemoveObserver(tag)
    assert len(set(programs)) == 1, "a transfer-function edit compiled a new shader program"
    changes = [float(np.abs(a - b).mean()) for a, b in zip(frames, frames[1:])]
    assert min(changes) > 0.5, f"an edit did not change the image: {changes}"


def test_transfer_editor_mouse_edits(window, qtbot):
    from PySide6 import QtCore

    from fcvr_app.transfer_editor import TransferEditor
    from fcvr_vtk.histogram import value_histogram

    ctx = window.scene.context
    ctx.opacity_points = ((-1000.0, 0.0), (0.0, 0.05), (1000.0, 0.0))
    editor = TransferEditor(window.scene, value_histogram(window.volume))
    qtbot.addWidget(editor)
    editor.resize(500, 150)
    editor.show()
    qtbot.waitExposed(editor)
    Left, Right = QtCore.Qt.MouseButton.LeftButton, QtCore.Qt.MouseButton.RightButton

    def at(value: float, alpha: float) -> QtCore.QPoint:
        return QtCore.QPoint(round(float(editor.to_x(value))), round(float(editor.to_y(alpha / editor.top))))

    qtbot.mouseDClick(editor, Left, pos=at(500.0, 0.04))  # add
    points = ctx.opacity_points
    assert len(points) == 4 and points[2][0] == pytest.approx(500.0, abs=10) and points[2][1] == pytest.approx(0.04, abs=0.003)
    qtbot.mousePress(editor, Left, pos=at(0.0, 0.05))  # drag the middle point
    qtbot.mouseMove(editor, pos=at(200.0, 0.02))
    qtbot.mouseRelease(editor, Left, pos=at(200.0, 0.02))
    assert ctx.opacity_points[1][0] == pytest.approx(200.0, abs=10)
    assert ctx.opacity_points[1][1] == pytest.approx(0.02, abs=0.003)
    qtbot.mouseClick(editor, Right, pos=at(200.0, 0.02))  # remove it
    assert len(ctx.opacity_points) == 3 and ctx.opacity_points[1][0] == pytest.approx(500.0, abs=10)
    strip_y = round(editor.strip_rect().center().y())
    n = len(ctx.color_points)
    qtbot.mouseDClick(editor, Left, pos=QtCore.QPoint(round(float(editor.to_x(2000.0))), strip_y))
    assert len(ctx.color_points) == n + 1
    editor.close_editor()


def test_styles_panel_style_and_parameters(window, qtbot):
    panel = window.panel("Lines & styles")
    plain = view_frame(window)
    panel.style.setCurrentText("Canny")
    assert window.scene.style.edges == "canny"
    canny = view_frame(window)
    assert _changed(plain, canny) > 0.005, "the Canny style changed nothing"
    form = panel.form
    assert form.widget("style", "canny_low").isVisibleTo(panel)
    assert not form.widget("style", "sobel_threshold").isVisibleTo(panel)
    assert form.widget("style", "canny_low").value() == pytest.approx(0.08, abs=0.01)  # the style's
    form.widget("style", "canny_high").slider.setValue(500)
    assert window.scene.style.canny_high == pytest.approx(0.5)
    window.scene.style.edges = "sobel"  # from the console: the rows follow
    assert form.widget("style", "sobel_threshold").isVisibleTo(panel)
    assert not form.widget("style", "canny_low").isVisibleTo(panel)
    form.widget("lines", "suggestive").setChecked(True)
    assert window.scene.lines.suggestive
    window.scene.style.name = "DoG"
    assert panel.style.currentText() == "DoG"


def test_performance_panel_settings_and_readout(window, qtbot):
    panel = window.panel("Performance")
    form = panel.form
    form.widget("time_critical", "target_fps").setValue(60.0)
    assert window.scene.time_critical.target_fps == 60.0
    assert not form.widget("adaptive", "ratio").isEnabled()
    form.widget("adaptive", "enabled").setChecked(True)
    assert window.scene.adaptive.enabled and form.widget("adaptive", "ratio").isEnabled()
    form.widget("adaptive", "dilation").setCurrentText("3")
    assert window.scene.adaptive.dilation == 3
    view_frame(window)
    view_frame(window)  # the second frame samples the first one's importance map
    facts = panel.readout.last
    assert facts is not None and facts.seconds > 0 and facts.resolution == 1.0
    assert facts.step == window.scene.sampling.step
    important = window.handle.adaptive.uploaded
    assert 0.0 < facts.important < 1.0 and facts.important == pytest.approx(important.mean())
    qtbot.waitUntil(lambda: "important pixels" in panel.label.text(), timeout=2000)
    assert "ms" in panel.label.text() and "resolution 100 %" in panel.label.text()
    before = view_frame(window)
    panel.show_rate.setChecked(True)  # the diagnostic view
    assert _changed(before, view_frame(window)) > 0.05
    assert panel.state.text().startswith("Still frame")


def test_console_command_changes_scene_view_and_slider(window, qtbot):
    panel, console = window.panel("Focus"), window.panel("Python console")
    assert {"scene", "volume", "plotter", "handle", "fc", "pv", "np"} <= set(console.namespace)
    window.scene.focus.iso = 150.0
    first = view_frame(window)
    console.execute("scene.focus.iso = 300")
    qtbot.waitUntil(lambda: window.scene.focus.iso == 300.0, timeout=5000)
    assert panel.field.value() == 300.0 and abs(panel.iso.value() - 300.0) < 5
    assert _changed(first, view_frame(window)) > 0.01
    console.execute("n = plotter.add_mesh(pv.Sphere(radius=30, center=volume.center), color='red')")
    qtbot.waitUntil(lambda: "n" in console.namespace, timeout=5000)
    assert window.view.renderer.GetActors().GetNumberOfItems() >= 1


def test_turntable_export_runs_on_a_worker_under_a_progress_dialog_and_cancels(window, qtbot, tmp_path):
    """The frames are rendered and encoded on a worker: a 10 ms timer on the GUI thread keeps
    ticking, the GUI thread never working 100 ms (its CPU time) between two ticks (rendered
    on the GUI thread, one frame per event-loop turn, each tick waited for a whole frame);
    Cancel removes what was written."""
    import time

    from PySide6 import QtCore, QtWidgets

    from fcvr_app.export_dialogs import TurntableRun
    from fcvr_vtk.camera import from_vtk_camera

    view = from_vtk_camera(window.view.renderer.GetActiveCamera())
    run = TurntableRun(window, window.volume, window.scene, tmp_path / "t.gif", 6, (96, 64), view=view)
    work, last = [], [time.thread_time()]

    def tick() -> None:
        work.append(time.thread_time() - last[0])
        last[0] = time.thread_time()

    timer = QtCore.QTimer(interval=10)
    timer.timeout.connect(tick)
    timer.start()
    with qtbot.waitSignal(run.finished, timeout=60_000) as done:
        run.start()
    timer.stop()
    assert done.args == [[tmp_path / "t.gif"]] and (tmp_path / "t.gif").stat().st_size > 100
    assert run.done == 6 and len(work) >= 10
    assert max(work) < 0.1, f"the GUI thread worked {max(work) * 1000:.0f} ms at a stretch"

    run = TurntableRun(window, window.volume, window.scene, tmp_path / "c.png", 40, (96, 64))
    run.start()
    qtbot.waitUntil(lambda: run.done >= 1, timeout=30_000)
    with qtbot.waitSignal(run.finished, timeout=30_000) as done:
        run.progress.findChild(QtWidgets.QPushButton).click()  # the dialog's Cancel button
    assert done.args == [[]] and run.written == [] and run.done < 40
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.gif"]


def test_a_turntable_it_could_not_write_is_refused_before_it_starts(window, tmp_path):
    from fcvr_app.export_dialogs import TurntableRun
    from fcvr_vtk.errors import FcvrError

    with pytest.raises(FcvrError, match="transparent background needs PNG"):
        TurntableRun(window, window.volume, window.scene, tmp_path / "t.mp4", 4, (64, 64), transparent=True)
    with pytest.raises(FcvrError, match="frame rate"):
        TurntableRun(window, window.volume, window.scene, tmp_path / "t.gif", 4, (64, 64), fps=500)


def test_screenshot_export_writes_the_chosen_size(window, qtbot, tmp_path, monkeypatch):
    from PySide6 import QtWidgets

    import fcvr_app.export_dialogs as ed

    def accept(dialog):
        dialog.path.setText(str(tmp_path / "shot.png"))
        dialog.width_.setValue(96)
        dialog.height_.setValue(64)
        dialog.transparent.setChecked(True)
        return QtWidgets.QDialog.DialogCode.Accepted

    monkeypatch.setattr(ed.ExportOptions, "exec", accept)
    task = ed.export_screenshot(window, window.volume, window.scene, window.view)
    assert task is not None and task.thread is not None  # rendered on a worker
    path = tmp_path / "shot.png"
    qtbot.waitUntil(path.exists, timeout=60_000)  # written atomically: there means complete
    import imageio.v2 as imageio

    image = imageio.imread(path)
    assert image.shape == (64, 96, 4) and image[0, 0, 3] == 0 and image[..., 3].max() == 255
    warned = []
    monkeypatch.setattr(QtWidgets.QMessageBox, "warning", lambda *a: warned.append(a[-1]))
    monkeypatch.setattr(ed.ExportOptions, "exec", lambda d: (d.path.setText(str(tmp_path / "x.jpg")), 1)[1])
    assert ed.export_screenshot(window, window.volume, window.scene, window.view) is None
    assert warned and "PNG" in warned[0]
