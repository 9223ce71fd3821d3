"""The window follows the camera with lines on a surface of full-size-CT scale (issue 12's
acceptance: "without stalling the UI thread for more than 100 ms at a time").

The surface is built in the test, not loaded (CI has no shared data): a noisy gyroid, CT-like
values, 176³ voxels of 0.8 mm, whose isosurface has 4.2 M faces (the chest CT's bone
surface at 220 HU: 3.9 M). A 10 ms timer on the GUI thread measures the thread's CPU time
between two ticks while the camera turns for a few seconds with both kinds of lines on (the
view worker extracts them, the GUI thread only hands them to the renderer). The CPU time of
frames drawn meanwhile is left out: llvmpipe's software frames stall the thread whatever the
lines do; with the lines on, no frame is drawn until the drag ends anyway (the interactor draws
them on mouse moves, which the test does not send). CPU time alone would miss a GUI thread that
waits (for the extractor's pool, for the GIL), so the wall time between ticks is bounded too, as
in the load test (test_app_open): 90 % of the ticks come within 100 ms (frames left out). With
the per-view extraction on the GUI thread (WORKER_FACES above the surface), the thread's own CPU
stays low (38 ms: the pool does the work) but the ticks stall (p90 0.97 s). Measured (load 7,
4.2 M faces, σ 2 mm): at most 6 ms of CPU between two ticks, p90 gap 16 ms (at most 46 ms), the
lines updated twice during the 4 s turn.
"""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
from app_fixtures import shown_window

pytestmark = pytest.mark.gui

#: voxels per side and gyroid period (voxels): 4.2 M faces at the isovalue 0
SIDE, PERIOD = 176, 12.0
#: the least a "full-size" surface has
FULL_SIZE_FACES = 3_500_000
DRAG_S = 4.0


def gyroid_ct():
    """A triply periodic gyroid, ±400 "HU" around the isovalue 0, with white noise of 20."""
    from fcvr_vtk import Volume

    g = np.arange(SIDE, dtype=np.float32) * np.float32(2 * np.pi / PERIOD)
    z, y, x = g[:, None, None], g[None, :, None], g[None, None, :]
    field = np.sin(x) * np.cos(y) + np.sin(y) * np.cos(z) + np.sin(z) * np.cos(x)
    noise = np.random.default_rng(12).normal(0.0, 20.0, field.shape).astype(np.float32)
    return Volume(400 * field + noise, spacing=(0.8, 0.8, 0.8), modality="CT")


def test_turning_the_camera_with_lines_on_a_full_size_surface_keeps_the_gui_thread_free(qtbot):
    window = shown_window(qtbot, gyroid_ct(), size=(320, 240))
    follower = window.lines
    window.scene.focus.iso = 0.0
    window.scene.lines.contours = window.scene.lines.suggestive = True
    qtbot.waitUntil(
        lambda: follower.current is not None and not follower.busy and follower._viewing is None,
        timeout=120_000,
    )
    assert len(follower._extractor.surface.faces) >= FULL_SIZE_FACES

    main = threading.main_thread()
    render = {"cpu": 0.0, "wall": 0.0, "start": None}

    def frame_start(*_) -> None:
        if threading.current_thread() is main:
            render["start"] = (time.thread_time(), time.perf_counter())

    def frame_end(*_) -> None:
        if render["start"] is not None:
            render["cpu"] += time.thread_time() - render["start"][0]
            render["wall"] += time.perf_counter() - render["start"][1]
            render["start"] = None

    window_ = window.view.ren_win
    tags = [
        window_.AddObserver("StartEvent", frame_start),
        window_.AddObserver("EndEvent", frame_end),
    ]
    work, gaps, shown = [], [], []
    last = {"cpu": time.thread_time(), "now": time.perf_counter(), "lines": follower.current}
    last.update(render_cpu=0.0, render_wall=0.0)

    def tick() -> None:
        cpu, now = time.thread_time(), time.perf_counter()
        work.append(cpu - last["cpu"] - (render["cpu"] - last["render_cpu"]))
        gaps.append(now - last["now"] - (render["wall"] - last["render_wall"]))
        if follower.current is not last["lines"]:
            shown.append(now)
        last.update(cpu=time.thread_time(), now=time.perf_counter(), lines=follower.current)
        last.update(render_cpu=render["cpu"], render_wall=render["wall"])

    from PySide6 import QtCore

    timer = QtCore.QTimer(interval=10)
    timer.timeout.connect(tick)
    timer.start()
    camera, style = window.view.renderer.GetActiveCamera(), follower._style
    style.InvokeEvent("StartInteractionEvent")
    end = time.perf_counter() + DRAG_S
    while time.perf_counter() < end:
        camera.Azimuth(2)
        style.InvokeEvent("InteractionEvent")
        qtbot.wait(40)
    moving = len(shown)
    style.InvokeEvent("EndInteractionEvent")
    qtbot.waitUntil(lambda: follower._viewing is None and follower._pending is None, timeout=60_000)
    qtbot.wait(50)
    timer.stop()
    for tag in tags:
        window_.RemoveObserver(tag)

    assert moving >= 2, "the lines did not follow the turning camera"
    assert len(shown) > moving  # and the still frame got its full-mode lines
    assert len(work) >= 50
    assert max(work) < 0.1, f"the GUI thread worked {max(work) * 1000:.0f} ms at a stretch"
    assert np.quantile(gaps, 0.9) < 0.1, f"ticks held up: {sorted(gaps)[-5:]}"
