"""The window holds its frame rate while the user drags: a fake slow frame on a fake clock."""

from __future__ import annotations

import os

import pytest

from app_fixtures import ball_volume, shown_window

pytestmark = pytest.mark.gui

if not os.environ.get("DISPLAY"):
    pytest.skip("needs an X display (make test runs under Xvfb)", allow_module_level=True)


def _window(qtbot):
    return shown_window(qtbot, ball_volume(40, spacing=(1.0, 1.0, 2.0)), size=(400, 300))


def test_adaptive_sampling_and_its_rate_view_in_the_window(qtbot):
    w = _window(qtbot)
    w.panel("Performance").form.widget("adaptive", "enabled").setChecked(True)
    assert w.scene.adaptive.enabled
    w.view.render()
    w.view.render()  # samples from the first frame's map
    assert not w.handle.adaptive.uploaded.all(), "nothing was unimportant"
    w.panel("Performance").show_rate.setChecked(True)
    shot = w.view.screenshot(return_img=True)
    red = (shot[..., 0] > 200) & (shot[..., 1] < 60) & (shot[..., 2] < 60)
    blue = (shot[..., 2] > 200) & (shot[..., 0] < 60) & (shot[..., 1] < 60)
    assert red.mean() > 0.01 and blue.mean() > 0.01, "the rate view shows no high and low rays"
    w.panel("Performance").show_rate.setChecked(False)
    w.panel("Performance").form.widget("adaptive", "enabled").setChecked(False)
    assert not w.scene.adaptive.enabled


def test_a_drag_with_slow_frames_coarsens_then_a_still_frame_restores_quality(qtbot):
    w = _window(qtbot)
    w.panel("Performance").form.widget("time_critical", "target_fps").setValue(12.0)
    assert w.scene.time_critical.target_fps == 12.0

    fcv, keeper = w.handle.focus_context, w.speed.keeper
    clock = [0.0]
    keeper.loop.clock = lambda: clock[0]
    keeper.finish = lambda: None
    base = w.scene.sampling.step

    frames = []

    def slow_frame(*_) -> None:  # a frame costs 1 s x samples per voxel x pixel fraction
        rate = 1.0 / (base * fcv.step_scale)
        clock[0] += 1.0 * rate / fcv.mapper.GetImageSampleDistance() ** 2
        frames.append((fcv.step_scale, fcv.mapper.GetImageSampleDistance()))

    w.view.ren_win.AddObserver("EndEvent", slow_frame, 0.5)
    style = w.view.iren.interactor.GetInteractorStyle()
    camera = w.view.renderer.GetActiveCamera()
    style.InvokeEvent("StartInteractionEvent")
    seen = []
    for _ in range(16):
        camera.Azimuth(5)
        style.InvokeEvent("InteractionEvent")
        w.view.render()
        seen.append((fcv.step_scale, fcv.mapper.GetImageSampleDistance()))
    assert max(s for s, _ in seen) * base == pytest.approx(w.scene.time_critical.coarsest_step)
    assert max(d for _, d in seen) > 1.0, "the resolution never dropped"
    readout = w.panel("Performance").state.text()
    assert "Interactive:" in readout and "resolution" in readout
    seconds, _ = keeper.last
    assert abs(1.0 / seconds - 12.0) <= 1.2, "the target was not held"
    style.InvokeEvent("EndInteractionEvent")
    qtbot.waitUntil(lambda: w.panel("Performance").state.text().startswith("Still"), timeout=5_000)
    assert frames[-1] == (1.0, 1.0), "the last frame drawn is not a full-quality one"
