"""The desktop window under a real (virtual) X display: it shows the scan and follows the slider."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from app_fixtures import view_frame

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


@pytest.fixture(scope="module")
def sample_volume():
    from fcvr_vtk.io import load
    from fcvr_vtk.samples import sample_path

    return load(sample_path("ct-abdomen"))


@pytest.fixture
def window(qtbot, sample_volume):
    from fcvr_app.window import MainWindow
    from fcvr_vtk.initial_scene import initial_scene

    scene = initial_scene(sample_volume, sample="ct-abdomen")
    w = MainWindow(sample_volume, scene)
    w.resize(640, 480)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    return w


def test_window_shows_the_scan_and_the_slider_changes_it(window):
    first = view_frame(window)
    assert first.std() > 10, "the view looks blank"
    background = np.all(first < 8, axis=-1)
    assert background.mean() < 0.95, "almost nothing but background is drawn"

    iso_before = window.scene.focus.iso
    slider = window.panel("Focus").iso.slider
    slider.setValue(slider.value() + 150)
    assert window.scene.focus.iso > iso_before, "the slider did not edit the scene"
    second = view_frame(window)
    assert np.abs(second - first).mean() > 1.0, "moving the isovalue slider changed nothing"


def test_scene_changes_from_the_console_reach_the_widgets(window):
    window.scene.focus.iso = 500.0
    assert abs(window.panel("Focus").iso.value() - 500.0) < (np.ptp(window.volume.value_range) / 900)
    window.scene.focus.shading = "cel"
    assert window.panel("Focus").form.widget("focus", "shading").currentText() == "cel"


def test_title_names_no_file_or_patient(window):
    title = window.windowTitle()
    assert title.startswith("fcvr-vtk") and "nii" not in title


def test_open_without_display_renders_a_png(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    out = tmp_path / "shot.png"
    r = subprocess.run(
        [sys.executable, "-m", "fcvr_vtk", "open", "--sample", "ct-abdomen", "--png", str(out)],
        capture_output=True, text=True, env=env, timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("\n") == 1 and "no display" in r.stdout and str(out) in r.stdout
    assert out.stat().st_size > 10_000


def test_lines_follow_the_camera(window, qtbot):
    window.scene.focus.iso = 300.0
    window.panel("Lines & styles").form.widget("lines", "contours").setChecked(True)
    assert window.scene.lines.contours
    # the isosurface is built on a worker thread; the window stays live meanwhile
    qtbot.waitUntil(lambda: window.lines.current is not None, timeout=30_000)
    first = window.lines.current
    assert first is not None and first.n_points > 100
    camera = window.view.renderer.GetActiveCamera()
    style = window.lines._style
    style.InvokeEvent("StartInteractionEvent")
    camera.Azimuth(40)
    style.InvokeEvent("InteractionEvent")
    qtbot.wait(150)  # the throttled interactive refresh
    moving = window.lines.current
    style.InvokeEvent("EndInteractionEvent")
    still = window.lines.current
    assert moving is not first and still is not moving
    assert not np.allclose(first.bounds, still.bounds), "the lines did not follow the camera"
    window.panel("Lines & styles").form.widget("lines", "contours").setChecked(False)
    assert window.lines.current is None


def test_a_line_result_arriving_after_the_view_closed_is_dropped(window, qtbot):
    """A worker's queued result can outlive close() (seen as a teardown error): it draws nothing."""
    window.scene.lines.contours = True
    qtbot.waitUntil(lambda: window.lines.current is not None, timeout=30_000)
    extractor, drawn = window.lines._extractor, window.lines.current
    window.view.close()
    assert window.view.render_window is None
    window.lines._on_built(extractor)  # as the queued signal delivers it
    window.lines._on_viewed(extractor, drawn, ("full", 0.01))
    assert window.lines.current is drawn


def test_isovalue_drag_with_lines_on_ends_with_lines_of_the_last_value(window, qtbot):
    window.scene.lines.contours = True
    for iso in (250.0, 300.0, 350.0, 400.0):  # faster than the isosurface can be built
        window.scene.focus.iso = iso
    qtbot.waitUntil(
        lambda: window.lines.current is not None and not window.lines.busy, timeout=60_000
    )
    assert window.lines._extractor.iso == 400.0
    assert window.lines.current.n_points > 100


def test_a_preset_chosen_in_the_window_is_fitted_to_the_scan(window):
    from fcvr_vtk.initial_scene import initial_scene
    from fcvr_vtk.scene import Scene

    window.panel("Context").preset.setCurrentText("mr-head")
    fitted = initial_scene(window.volume, "mr-head").focus.iso
    assert window.scene.focus.iso == fitted != Scene.from_preset("mr-head").focus.iso


def test_the_preset_chooser_shows_the_scene_preset(qtbot, sample_volume):
    from fcvr_app.window import MainWindow
    from fcvr_vtk.initial_scene import initial_scene

    w = MainWindow(sample_volume, initial_scene(sample_volume, "ct-skin"), preset="ct-skin")
    qtbot.addWidget(w)
    assert w.panel("Context").preset.currentText() == "ct-skin" and w.scene.focus.iso == -400.0


@pytest.mark.parametrize("offset, modality, unit", [(0, "", "HU"), (1024, "CT", "")])
def test_the_isovalue_is_labelled_hu_only_when_the_values_are_hu(qtbot, offset, modality, unit):
    """A NIfTI CT (no modality) is in HU; a DICOM CT stored as HU + 1024 is not."""
    from fcvr_app.window import MainWindow
    from fcvr_vtk import Volume
    from fcvr_vtk.initial_scene import initial_scene

    values = np.concatenate([np.full(8000, -1000.0), np.linspace(-100, 1500, 24768)]) + offset
    volume = Volume.from_array(values.astype(np.int16).reshape(32, 32, 32), modality=modality)
    w = MainWindow(volume, initial_scene(volume))
    qtbot.addWidget(w)
    assert w.panel("Focus").iso.label.text().endswith("HU") == (unit == "HU")


def test_a_replaced_focus_section_reaches_the_widgets(window):
    from fcvr_vtk.scene import Focus

    window.scene.focus = Focus(iso=700.0, shading="tone")
    assert abs(window.panel("Focus").iso.value() - 700.0) < (np.ptp(window.volume.value_range) / 900)
    assert window.panel("Focus").form.widget("focus", "shading").currentText() == "tone"


def test_choosing_a_preset_keeps_the_view_and_the_line_choices(window):
    window.scene.camera.azimuth = 35.0
    window.panel("Lines & styles").form.widget("lines", "contours").setChecked(True)
    window.panel("Context").preset.setCurrentText("ct-skin")
    assert window.scene.focus.opacity < 1.0, "the ct-skin preset was not applied"
    assert window.scene.camera.azimuth == 35.0 and window.scene.lines.contours
    assert window.panel("Lines & styles").form.widget("lines", "contours").isChecked()


def _renders(window):
    """A counter of the view's frames."""
    count = [0]
    window.view.ren_win.AddObserver("EndEvent", lambda *_: count.__setitem__(0, count[0] + 1))
    return count


@pytest.mark.parametrize("lines_on", [False, True])
def test_an_isovalue_change_draws_one_frame(window, qtbot, lines_on):
    """The slider's hot path: one frame per change, lines on or off (not one for the volume and
    another for the line overlay)."""
    window.scene.lines.contours = lines_on
    iso = window.scene.focus.iso
    if lines_on:  # let the first isosurface build, then change nothing that needs a rebuild
        qtbot.waitUntil(lambda: window.lines.current is not None, timeout=30_000)
    frames = _renders(window)
    window.scene.focus.color = (0.9, 0.5, 0.5)
    assert frames[0] == 1
    window.scene.focus.iso = iso  # unchanged value: lines stay valid
    window.scene.camera.azimuth = 20.0  # lines are re-extracted for the new view
    assert frames[0] == 2
    if lines_on:  # ... the view as the renderer then shows it, not the one before
        fresh = window.lines._extractor.extract(window.view.renderer.GetActiveCamera(), kinds="contours")
        shown = window.lines.current
        assert shown.n_points == fresh.n_points and np.allclose(shown.points, fresh.points, atol=1e-4)


def test_lighting_toggles_and_sliders_edit_the_scene_live(window):
    """Shadows and AO check boxes rebuild the shader once; the light and parameter sliders are
    uniforms: they re-render without a rebuild. The panel follows console changes."""
    panel = window.panel("Lighting")
    fcv = window.handle.focus_context
    first = view_frame(window)
    panel.shadows.setChecked(True)
    panel.ao.setChecked(True)
    assert window.scene.lighting.shadows and window.scene.lighting.ao
    lit = view_frame(window)
    assert np.abs(lit - first).mean() > 0.2, "shadows and occlusion changed nothing"
    builds = fcv.shader_builds
    panel.left.slider.setValue(panel.left.slider.value() - 200)  # the light swings right
    assert window.scene.lighting.direction[0] > 0.0
    panel.softness.slider.setValue(500)
    assert window.scene.lighting.shadow_transition == 10
    panel.darkening.slider.setValue(1000)
    assert window.scene.lighting.ao_darkening == 1.0
    moved = view_frame(window)
    assert fcv.shader_builds == builds, "a lighting slider rebuilt the shader"
    assert np.abs(moved - lit).mean() > 0.2, "moving the light changed nothing"
    window.scene.lighting.shadows = False  # from the console
    assert not panel.shadows.isChecked() and not panel.softness.isEnabled()
    window.scene.lighting.direction = (0.0, 1.0, 1.0)
    assert abs(panel.above.value() - 45.0) < 0.1 and abs(panel.left.value()) < 0.4


def test_light_angles_invert_light_direction():
    from fcvr_app.lighting_panel import light_angles
    from fcvr_vtk.scene import light_direction

    for left, above in ((16.7, 26.6), (-120.0, 80.0), (170.0, 5.0)):
        assert np.allclose(light_angles(light_direction(left, above)), (left, above))


def _drag_camera(window, qtbot, steps: int):
    """A mouse drag turning the view's camera 3° per step, the throttled line refresh firing
    in between; returns the camera."""
    camera, style = window.view.renderer.GetActiveCamera(), window.lines._style
    style.InvokeEvent("StartInteractionEvent")
    for _ in range(steps):
        camera.Azimuth(3)
        style.InvokeEvent("InteractionEvent")
        qtbot.wait(80)
    style.InvokeEvent("EndInteractionEvent")
    return camera


def test_following_the_camera_with_lines_keeps_the_gui_thread_free(window, qtbot):
    """While the camera moves, the only line work on the GUI thread is one extraction per
    throttled refresh (the view-independent stage runs on a worker, the kernels
    were compiled at start-up): each takes under 100 ms of the thread's CPU. Stand-in: the
    embedded abdomen CT (a test may not load the 144 MB chest CT; BENCHMARKS.md times the
    per-view stage there). CPU time, not wall time, is asserted: on a shared machine the wall
    clock also counts other users' processes; and llvmpipe's own frames (about 1 s each without
    a GPU) stall the thread whatever the lines do."""
    import time

    window.scene.focus.iso = 220.0
    window.scene.lines.contours = window.scene.lines.suggestive = True
    qtbot.waitUntil(
        lambda: window.lines.current is not None and not window.lines.busy, timeout=60_000
    )
    extractor = window.lines._extractor
    spent, original = [], extractor.extract

    def timed(*args, **kwargs):
        c0 = time.thread_time()
        out = original(*args, **kwargs)
        spent.append((time.thread_time() - c0, kwargs.get("mode")))
        return out

    extractor.extract = timed
    _drag_camera(window, qtbot, 6)
    moving = [cpu for cpu, _ in spent[:-1]]
    assert len(moving) >= 3, "the lines did not follow the moving camera"
    assert max(moving) < 0.1
    assert spent[-1][1] == "full" and spent[-1][0] < 0.1  # the still frame's full extraction


@pytest.mark.parametrize("costs, expected", [
    ({"interactive": 0.005, "full": 0.01}, ["interactive"] * 4),
    ({"interactive": 0.02, "full": 0.01}, ["interactive", "full", "full", "full"]),
])
def test_auto_mode_drags_in_interactive_mode_only_while_it_costs_less(
    window, qtbot, costs, expected
):
    """Mode "auto" times each view: after an interactive view dearer than the surface's full view
    the drag goes on in full mode (on real scans interactive views cost more: BENCHMARKS.md).
    The views' costs are stubbed so that the choice does not hang on the machine's noise."""
    window.scene.focus.iso = 220.0
    window.scene.lines.contours = True
    qtbot.waitUntil(
        lambda: window.lines.current is not None and not window.lines.busy, timeout=60_000
    )
    assert window.scene.lines.mode == "auto"
    extractor = window.lines._extractor
    modes, original = [], extractor.extract

    def stubbed(*args, **kwargs):
        out = original(*args, **kwargs)
        modes.append(kwargs["mode"])
        extractor.timings["view_dependent_s"] = costs[kwargs["mode"]]
        return out

    extractor.extract = stubbed
    window.lines.view_seconds = {"full": costs["full"]}  # the still frame's, as drawn
    _drag_camera(window, qtbot, 4)
    assert len(modes) >= 3 and modes[-1] == "full"  # at rest: every line
    moving = modes[:-1]
    assert moving == expected[: len(moving)]


def test_lines_of_a_large_surface_are_extracted_off_the_gui_thread(window, qtbot, monkeypatch):
    """On a full-size CT a full-mode view costs about 85 ms of CPU (BENCHMARKS.md), close to
    the 100 ms the GUI thread may stall, and more on a slower or busier machine: surfaces above
    WORKER_FACES faces are extracted on the view worker, for the latest camera, and drawn when
    they arrive. Stand-in: the embedded abdomen CT with the threshold at 0 (a test may not load
    the 144 MB chest CT). Asserted: no extraction runs on the GUI thread while the camera moves
    or after it stops, and the lines shown at rest are those of the last camera."""
    import threading

    from fcvr_app import line_follow

    monkeypatch.setattr(line_follow, "WORKER_FACES", 0)
    window.scene.focus.iso = 220.0
    window.scene.lines.contours = True
    qtbot.waitUntil(
        lambda: window.lines.current is not None and not window.lines.busy, timeout=60_000
    )
    extractor = window.lines._extractor
    threads, original = [], extractor.extract

    def recorded(*args, **kwargs):
        threads.append((threading.current_thread() is threading.main_thread(), kwargs["mode"]))
        return original(*args, **kwargs)

    extractor.extract = recorded
    camera = _drag_camera(window, qtbot, 4)
    before = window.lines.current
    qtbot.waitUntil(
        lambda: window.lines._viewing is None and window.lines.current is not before,
        timeout=30_000,
    )
    assert threads and not any(on_gui for on_gui, _ in threads)
    assert threads[-1][1] == "full"
    fresh = original(camera, kinds=("contours",))
    shown = window.lines.current
    assert shown.n_points == fresh.n_points > 100
    assert np.array_equal(np.asarray(shown.points), np.asarray(fresh.points))


def test_the_style_chooser_styles_the_view(window):
    """Two styles chosen in the window give different frames (every frame is styled)."""
    window.panel("Lines & styles").style.setCurrentText("No style")
    plain = view_frame(window)
    window.panel("Lines & styles").style.setCurrentText("Canny")
    assert window.scene.style.edges == "canny" and window.scene.style.name == "Canny"
    canny = view_frame(window)
    window.panel("Lines & styles").style.setCurrentText("Saturation variation")
    grey = view_frame(window)
    changed = lambda a, b: np.mean(np.abs(a - b).max(axis=-1) > 24)  # noqa: E731
    assert changed(plain, canny) > 0.005 and changed(canny, grey) > 0.005
    # lines are drawn darker than the surface they mark
    assert canny.sum(axis=-1).mean() < plain.sum(axis=-1).mean()
    window.scene.style.name = "Kuwahara"  # from the console: the chooser follows
    assert window.panel("Lines & styles").style.currentText() == "Kuwahara"


def test_choosing_a_preset_keeps_the_style(window):
    window.panel("Lines & styles").style.setCurrentText("DoG")
    window.panel("Context").preset.setCurrentText("ct-skin")
    assert window.scene.style.name == "DoG" and window.scene.style.edges == "dog"
