"""Per-ray step control, adaptive sampling with correction and the time-critical keeper, on
llvmpipe at small sizes."""

from __future__ import annotations

import numpy as np
import pytest
from render_fixtures import SIZE

from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render import shader_assembly as sa
from fcvr_vtk.render.time_critical import TimeCriticalKeeper
from fcvr_vtk.sampling import dilate
from fcvr_vtk.sampling.statistics import CORRECTED, HIGH, LOW
from fcvr_vtk.scene import Scene
from fcvr_vtk.volume import Volume


def blob_volume(n: int = 48) -> Volume:
    """A soft ball off the centre (y + 14 voxels: in depth at azimuth 0) in an empty box;
    spacing non-cubic."""
    g = np.mgrid[:n, :n, :n].astype(np.float32) - (n - 1) / 2
    r = np.sqrt(g[0] ** 2 + (g[1] - 14) ** 2 + g[2] ** 2)
    return Volume(np.clip(100 * (1 - r / 8), 0, 100).astype(np.float32), spacing=(1.0, 1.2, 0.9))


def blob_scene(focus: bool = False) -> Scene:
    scene = Scene()
    scene.focus.enabled = focus
    scene.focus.iso = 50.0
    scene.sampling.step = 0.5
    scene.context.color_points = ((0.0, 1.0, 0.5, 0.2), (100.0, 1.0, 1.0, 1.0))
    scene.context.opacity_points = ((0.0, 0.0), (5.0, 0.0), (100.0, 0.4))
    scene.camera.elevation = 20.0
    return scene


def alpha(rgba: np.ndarray) -> np.ndarray:
    return rgba[..., 3].astype(np.float32) / 255.0


def test_step_control_is_absent_when_off_and_exact_at_scale_one() -> None:
    off = "".join(r.code for r in sa.replacements(sa.ShaderFeatures()))
    assert "fc_setRayStep" not in off and "fc_importance" not in off
    on = "".join(r.code for r in sa.replacements(sa.ShaderFeatures(step_control=True)))
    assert "fc_setRayStep(fc_stepScale)" in on and "fc_importance" not in on
    with OffscreenRenderer(blob_volume(), blob_scene(focus=True), SIZE) as r:
        plain = r.render(layers=False).rgba.astype(int)
        r.focus_context.step_control = True
        assert np.array_equal(r.render(layers=False).rgba.astype(int), plain)
        # the shader's step x4 against VTK's own sample distance x4 (both opacity-corrected)
        r.focus_context.step_scale = 4.0
        scaled = r.render(layers=False).rgba.astype(int)
        r.focus_context.step_scale = 1.0
        r.scene.sampling.step = 2.0
        coarse = r.render(layers=False).rgba.astype(int)
    # the samples lie elsewhere along each ray (VTK starts one fine step into the box), which
    # moves a few silhouette pixels of the focus
    diff = np.abs(scaled - coarse).max(axis=2)
    assert diff.mean() < 0.5 and np.percentile(diff, 99) <= 4
    assert np.abs(scaled - plain).max() > 0  # the step did change


@pytest.mark.parametrize("focus", [False, True])
def test_correction_renders_newly_important_pixels_at_the_high_rate(focus: bool) -> None:
    """The ball moves into pixels that were unimportant in the previous frame (dilation 0, no
    motion adaptation): with correction their rays switch to the high rate; without, they stay
    at the low rate."""
    volume = blob_volume()
    results = {}
    for correction in ("loop", "off"):
        scene = blob_scene(focus)
        scene.adaptive.enabled = True
        scene.adaptive.dilation = 0
        scene.adaptive.motion = False
        scene.adaptive.ratio = 8.0
        scene.adaptive.correction = correction
        with OffscreenRenderer(volume, scene, SIZE) as r:
            first = r.render(layers=False)
            assert r.adaptive.last_reset == "first frame"
            scene.camera.azimuth = 12.0
            second = r.render(layers=False)
            assert r.adaptive.last_reset == ""
            classes = r.sampling_classes()
            scene.adaptive.enabled = False
            reference = r.render(layers=False).rgba
        results[correction] = (second.rgba, classes)
    was = alpha(first.rgba) > 0.05
    new = (alpha(reference) > 0.05) & ~was
    assert new.sum() >= 10
    rgba, classes = results["loop"]
    assert (classes[new] == CORRECTED).all()
    assert (classes[was & (alpha(reference) > 0)] == HIGH).all()
    error_corrected = np.abs(rgba[new].astype(int) - reference[new]).mean()
    rgba_off, classes_off = results["off"]
    assert (classes_off[new] == LOW).all()
    error_off = np.abs(rgba_off[new].astype(int) - reference[new]).mean()
    assert error_corrected < 0.5 * error_off
    assert error_corrected < 3.0


def test_importance_map_follows_the_previous_frame_and_resets() -> None:
    scene = blob_scene()
    scene.adaptive.enabled = True
    scene.adaptive.dilation = 3
    scene.adaptive.motion = False
    with OffscreenRenderer(blob_volume(), scene, SIZE) as r:
        first = r.render(layers=False)
        assert r.adaptive.uploaded.all()  # first frame: every pixel important
        r.render(layers=False)
        expected = dilate(alpha(first.rgba) > 0.05, 3)
        assert np.array_equal(r.adaptive.uploaded.astype(bool), expected)
        scene.camera.azimuth = 90.0  # a jump
        r.render(layers=False)
        assert r.adaptive.last_reset == "camera jump" and r.adaptive.uploaded.all()
        r.render(layers=False)
        r.window.SetSize(SIZE[0] + 16, SIZE[1])
        r.render(layers=False)
        assert r.adaptive.last_reset == "resize" and r.adaptive.uploaded.shape == (96, 112)
        r.render(layers=False)
        scene.context.opacity_scale = 2.0  # a transfer-function change
        r.render(layers=False)
        assert r.adaptive.last_reset == "scene change" and r.adaptive.uploaded.all()


def test_keeper_coarsens_on_slow_frames_and_restores_full_quality() -> None:
    scene = blob_scene(focus=True)
    scene.time_critical.target_fps = 10.0
    scene.time_critical.coarsest_step = 4.0
    clock = [0.0]

    with OffscreenRenderer(blob_volume(), scene, SIZE) as r:
        fcv = r.focus_context
        keeper = TimeCriticalKeeper(fcv, r.window, clock=lambda: clock[0], finish=lambda: None)

        def slow_frame(*_) -> None:  # a fake GPU: 0.6 s per sample per voxel at full resolution
            clock[0] += 0.6 * (1.0 / (scene.sampling.step * fcv.step_scale)) / (
                fcv.mapper.GetImageSampleDistance() ** 2
            )

        r.window.AddObserver("EndEvent", slow_frame, 0.5)
        keeper.start_interaction()
        seen = []
        for _ in range(20):
            r.render(layers=False)
            seen.append((fcv.step_scale, fcv.mapper.GetImageSampleDistance()))
        assert max(s for s, _ in seen) == pytest.approx(8.0)  # the coarsest step, 4 voxels
        assert max(d for _, d in seen) > 1.0  # then the resolution
        assert keeper.last is not None and abs(1 / keeper.last[0] - 10.0) <= 1.0
        keeper.stop_interaction()
        still = r.render(layers=False)
        assert (fcv.step_scale, fcv.mapper.GetImageSampleDistance()) == (1.0, 1.0)
        keeper.close()
        assert not fcv.step_control
    assert still.rgba[..., 3].max() == 255


def test_check_after_the_loop_recasts_the_rays_that_ended_above_the_threshold() -> None:
    from fcvr_vtk.render.adaptive_check import after_loop_frame

    scene = blob_scene()
    scene.adaptive.enabled = True
    scene.adaptive.dilation = 0
    scene.adaptive.motion = False
    scene.adaptive.ratio = 8.0
    scene.adaptive.correction = "off"
    with OffscreenRenderer(blob_volume(), scene, SIZE) as r:
        first = r.render(layers=False)
        scene.camera.azimuth = 12.0
        merged, recast, _ = after_loop_frame(r)
        scene.adaptive.enabled = False
        reference = r.render(layers=False).rgba
    new = (alpha(reference) > 0.05) & ~(alpha(first.rgba) > 0.05)
    assert new.sum() >= 10 and recast[new].mean() > 0.9
    # the recast rays are the uniform high-rate rays: the same pixels
    assert np.abs(merged[recast].astype(int) - reference[recast]).max() <= 1
    assert (merged[~recast] != 0).any()  # the other pixels come from the first pass
