"""Benchmark ``speed``: time-critical sampling and image-space adaptive sampling (thesis ch. 4).

- Table 4.2 analogue: a 360° turn on three shared scans, frame time mean and σ at a fixed rate,
  with time-critical sampling (target 1.5x the fixed rate's mean frame rate, so the controller
  must coarsen) and with VTK's ``AutoAdjustSampleDistances`` + ``DesiredUpdateRate`` at the same
  target, and the image error of each against the fixed-rate frame of the same view;
- Table 4.5: the sampling rate in important pixels at equal frame time, adaptive against
  uniform, both rates chosen by the time-critical controller for the fixed rate's frame time;
- Tables 4.6 / 4.8: detected / corrected / missed pixels and the mean alpha of the missed ones
  while turning 5° a frame, for dilation 0 / 3 / 5 / 7, motion-adapted dilation and no
  correction, against the uniform frame of each view;
- Fig 4.12: the overhead of adaptive sampling when every pixel is important;
- speed against error: RMSE against a 0.25-voxel uniform frame, uniform and adaptive, a plot.

Frame times are wall-clock seconds of one offscreen render (VTK render, the GPU finished —
llvmpipe renders synchronously — and the colour read-back), the same for every mode.
"""

from __future__ import annotations

import os
import statistics
import time
from pathlib import Path

import numpy as np

from ..initial_scene import initial_scene
from ..render import OffscreenRenderer
from ..render.adaptive_check import rmse
from ..sampling import adaptive_stats
from ..scene import Scene
from ..volume import Volume
from .load_suite import shared_data
from .result import Plot, Series, SuiteResult, Table

DATASETS = {
    "ct-abdomen": "ct-abdomen-nifti/example_ct.nii.gz",
    "ct-lung": "ct-lung-mha/3DCT_lung.mha",
    "engine": "classic/engine.vti",
}
STEP = 0.5
TARGET_SPEEDUP = 1.5
DILATIONS = (0, 3, 5, 7)


def _datasets() -> list[tuple[str, Volume, Scene]]:
    from ..io import load

    out = []
    for name, rel in DATASETS.items():
        path = Path(shared_data()) / rel
        if path.exists():
            volume = load(path)
            scene = initial_scene(volume)
            scene.sampling.step = STEP
            scene.camera.elevation = 15.0
            out.append((name, volume, scene))
    return out


def _timed(r: OffscreenRenderer) -> tuple[float, np.ndarray]:
    t0 = time.perf_counter()
    rgba = r.render(layers=False).rgba
    return time.perf_counter() - t0, rgba


def _turn(r: OffscreenRenderer, frames: int) -> tuple[list[float], list[np.ndarray]]:
    times, images = [], []
    for i in range(frames):
        r.scene.camera.azimuth = 360.0 * i / frames
        t, rgba = _timed(r)
        times.append(t)
        images.append(rgba)
    return times, images


def _turn_row(name, mode, target, times, errors, fixed_sd) -> dict:
    mean, sd = statistics.fmean(times), statistics.pstdev(times)
    return {
        "dataset": name,
        "mode": mode,
        "target fps": target,
        "mean frame (s)": mean,
        "σ (s)": sd,
        "mean fps": 1.0 / mean,
        "mean vs target": mean * target if target else float("nan"),
        "σ reduction": fixed_sd / sd if sd > 0 else float("inf"),
        "RMSE vs fixed": statistics.fmean(errors) if errors else 0.0,
    }


def _table_turn(name, volume, scene, size, frames, rows) -> float:
    """Fixed, time-critical and VTK's auto-adjust over one turn; returns the fixed mean time."""
    scene = scene.copy()
    with OffscreenRenderer(volume, scene, size) as r:
        r.render(layers=False)  # compile
        fixed, references = _turn(r, frames)
        fixed_sd = statistics.pstdev(fixed)
        target = TARGET_SPEEDUP / statistics.fmean(fixed)
        rows.append(_turn_row(name, f"fixed step {STEP:g}", None, fixed, [], fixed_sd))
        scene.time_critical.still = True
        scene.time_critical.target_fps = target
        scene.time_critical.coarsest_step = 8.0
        scene.camera.azimuth = 0.0
        for _ in range(8):  # the controller settles on the first view
            r.render(layers=False)
        times, images = _turn(r, frames)
        errors = [rmse(a, b) for a, b in zip(images, references, strict=True)]
        rows.append(_turn_row(name, "time-critical", target, times, errors, fixed_sd))
        scene.time_critical.still = False
        assert r.keeper is not None
        r.keeper.close()  # VTK's scheme on our shader without the per-ray step code
        r.keeper = None
        r.focus_context.mapper.SetAutoAdjustSampleDistances(1)
        r.window.SetDesiredUpdateRate(target)
        scene.camera.azimuth = 0.0
        for _ in range(4):
            r.render(layers=False)
        times, images = _turn(r, frames)
        errors = [rmse(a, b) for a, b in zip(images, references, strict=True)]
        rows.append(_turn_row(name, "VTK AutoAdjustSampleDistances", target, times, errors, fixed_sd))
    return statistics.fmean(fixed)


def _settled_step(r: OffscreenRenderer, frames: int) -> tuple[float, float]:
    """(step in voxels, seconds) the controller settles on for the current view: medians of
    the last half of ``frames`` frames."""
    steps, seconds = [], []
    for _ in range(frames):
        t, _ = _timed(r)
        steps.append(r.scene.sampling.step * r.focus_context.step_scale)
        seconds.append(t)
    half = frames // 2
    return statistics.median(steps[half:]), statistics.median(seconds[half:])


def _rate_row(name, volume, scene, size, frames) -> dict:
    scene = scene.copy()
    scene.camera.azimuth = 30.0
    with OffscreenRenderer(volume, scene, size) as r:
        r.render(layers=False)
        base = statistics.median(_timed(r)[0] for _ in range(3))
        scene.sampling.step = 0.1  # the finest the controller may pick
        scene.time_critical.still = True
        scene.time_critical.target_fps = 1.0 / base
        uniform_step, uniform_s = _settled_step(r, frames)
        scene.adaptive.enabled = True
        adaptive_step, adaptive_s = _settled_step(r, frames)
        important = 100.0 * float(r.adaptive.uploaded.mean())
    return {
        "dataset": name,
        "frame time held (s)": base,
        "uniform step (voxels)": uniform_step,
        "uniform frame (s)": uniform_s,
        "adaptive high step (voxels)": adaptive_step,
        "adaptive frame (s)": adaptive_s,
        "important pixels %": important,
        "rate increase %": 100.0 * (uniform_step / adaptive_step - 1.0),
    }


def _classification_rows(name, volume, scene, size, frames, rows) -> None:
    views = [5.0 * i for i in range(frames)]
    reference_alpha, uniform_s = [], []
    with OffscreenRenderer(volume, scene.copy(), size) as r:
        r.render(layers=False)
        for az in views:
            r.scene.camera.azimuth = az
            t, rgba = _timed(r)
            reference_alpha.append(rgba[..., 3] / 255.0)
            uniform_s.append(t)
    configs = [(f"dilation {k}", k, False, "loop") for k in DILATIONS]
    configs += [("dilation 5, motion-adapted", 5, True, "loop"), ("dilation 5, no correction", 5, False, "off")]
    for label, k, motion, correction in configs:
        s = scene.copy()
        s.adaptive.enabled = True
        s.adaptive.dilation = k
        s.adaptive.motion = motion
        s.adaptive.correction = correction
        acc = []
        with OffscreenRenderer(volume, s, size) as r:
            for i, az in enumerate(views):
                s.camera.azimuth = az
                t, _ = _timed(r)
                if i == 0:
                    continue  # the first frame has no map: everything important
                acc.append((adaptive_stats(reference_alpha[i], r.sampling_classes()), t, uniform_s[i]))
        rows.append(
            {
                "dataset": name,
                "configuration": label,
                "detected %": statistics.fmean(a.detected_pct for a, _, _ in acc),
                "corrected %": statistics.fmean(a.corrected_pct for a, _, _ in acc),
                "missed %": statistics.fmean(a.missed_pct for a, _, _ in acc),
                "missed alpha": statistics.fmean(a.missed_alpha for a, _, _ in acc),
                "time vs uniform": statistics.fmean(t / u for _, t, u in acc),
            }
        )


def _overhead_row(name, volume, scene, size, repeats) -> dict:
    """Every pixel important (the map just reset) against the shader without adaptive code,
    one frame each in turn."""
    plain_scene, adaptive_scene = scene.copy(), scene.copy()
    adaptive_scene.adaptive.enabled = True
    with OffscreenRenderer(volume, plain_scene, size) as plain, OffscreenRenderer(
        volume, adaptive_scene, size
    ) as adaptive:
        plain.render(layers=False)
        adaptive.render(layers=False)
        ratios = []
        for _ in range(repeats):
            tp, _ = _timed(plain)
            adaptive.adaptive.reset()
            ta, _ = _timed(adaptive)
            assert adaptive.adaptive.uploaded is not None and adaptive.adaptive.uploaded.all()
            ratios.append(ta / tp)
    return {"dataset": name, "all important / plain": statistics.median(ratios), "repeats": repeats}


def _speed_error_series(name, volume, scene, size, steps, series) -> None:
    scene = scene.copy()
    scene.camera.azimuth = 30.0
    with OffscreenRenderer(volume, scene, size) as r:
        scene.sampling.step = 0.25
        r.render(layers=False)
        reference = r.render(layers=False).rgba
        for adaptive in (False, True):
            scene.adaptive.enabled = adaptive
            xs, ys = [], []
            for step in steps:
                scene.sampling.step = step
                r.render(layers=False)  # the map of this view for the next frame
                t, rgba = min((_timed(r) for _ in range(2)), key=lambda p: p[0])
                xs.append(t)
                ys.append(rmse(rgba, reference))
            series.append(Series(f"{name}, {'adaptive' if adaptive else 'uniform'}", xs, ys))


CHEST = "ct-chest-512-dicom"
DRAG_SIZE = (1000, 700)


def _drag_row(frames: int, views_checked: int) -> dict | None:
    """The issue's goal on llvmpipe: a scripted drag (one full turn) of the 512×512×275 chest CT
    in a 1000×700 view with the window's settings (target 10 fps), then the still frame."""
    from ..io import load
    from ..render.time_critical import TimeCriticalKeeper

    path = Path(shared_data()) / CHEST
    if not path.exists():
        return None
    volume = load(path)
    scene = initial_scene(volume)
    target = scene.time_critical.target_fps
    with OffscreenRenderer(volume, scene, DRAG_SIZE) as r:
        keeper = TimeCriticalKeeper(r.focus_context, r.window)
        t0 = time.perf_counter()
        r.render(layers=False)
        first_s = time.perf_counter() - t0
        keeper.start_interaction()
        times, images, decisions = [], {}, []
        every = max(frames // views_checked, 1)
        for i in range(frames):
            scene.camera.azimuth = 360.0 * i / frames
            t, rgba = _timed(r)
            times.append(t)
            decisions.append(keeper.applied)
            if i % every == 0:
                images[i] = rgba
        keeper.stop_interaction()
        still_s, _ = _timed(r)  # the frame after the last event, at full quality
        errors = []
        for i, rgba in images.items():
            scene.camera.azimuth = 360.0 * i / frames
            errors.append(rmse(rgba, _timed(r)[1]))
        keeper.close()
    settled = times[frames // 4 :]
    return {
        "frames": frames,
        "target fps": target,
        "mean fps (after the first quarter)": 1.0 / statistics.fmean(settled),
        "σ (s)": statistics.pstdev(settled),
        "frames ≥ 8 fps %": 100.0 * sum(t <= 1 / 8 for t in settled) / len(settled),
        "median step (voxels)": statistics.median(d.step for d in decisions[frames // 4 :]),
        "median resolution": statistics.median(d.resolution for d in decisions[frames // 4 :]),
        "still frame (s)": still_s,
        "first frame (s)": first_s,
        "RMSE vs still": statistics.fmean(errors),
    }


def run(quick: bool = False) -> SuiteResult:
    size = (256, 256) if quick else (512, 512)
    turn_frames = 8 if quick else 36
    datasets = _datasets()
    load_before = os.getloadavg()
    turn_rows, rate_rows, class_rows, overhead_rows, series = [], [], [], [], []
    for name, volume, scene in datasets:
        print(f"  {name}: turn", flush=True)
        _table_turn(name, volume, scene, size, turn_frames, turn_rows)
        print(f"  {name}: rate at equal time", flush=True)
        rate_rows.append(_rate_row(name, volume, scene, size, 8 if quick else 14))
        print(f"  {name}: classification", flush=True)
        _classification_rows(name, volume, scene, size, 3 if quick else 6, class_rows)
        overhead_rows.append(_overhead_row(name, volume, scene, size, 3 if quick else 7))
        print(f"  {name}: speed against error", flush=True)
        _speed_error_series(name, volume, scene, size, (0.5, 1.0, 2.0) if quick else (0.5, 1.0, 2.0, 4.0), series)
    drag = None if quick else _drag_row(36, 4)
    load_after = os.getloadavg()
    tc = [r for r in turn_rows if r["mode"] == "time-critical"]
    reductions = ", ".join(f"{r['σ reduction']:.1f}x" for r in tc)
    of_target = ", ".join(f"{r['mean vs target']:.2f}" for r in tc)
    increases = [r["rate increase %"] for r in rate_rows]
    summary = (
        f"{size[0]}×{size[1]}, {turn_frames}-frame turns. Time-critical: σ reduced {reductions} "
        f"against the fixed rate, mean frame time {of_target} of the target's; rate increase in "
        f"important pixels at equal time {', '.join(f'{x:+.0f} %' for x in increases)} (median "
        f"{statistics.median(increases) if increases else float('nan'):+.0f} %). Machine load "
        f"(1-min average) {load_before[0]:.1f} before, {load_after[0]:.1f} after: other sessions "
        "shared the 2 cores."
    )
    return SuiteResult(
        suite="speed",
        summary=summary,
        tables=[
            Table.of_rows(
                "Table 4.2 analogue: frame time over a 360° turn",
                turn_rows,
                note="Target: 1.5x the fixed rate's mean frame rate. Goal: σ reduced ≥ 5x, mean "
                "within 5 % of the target. RMSE (0–255) against the fixed-rate frame of each view.",
            ),
            Table.of_rows(
                "Table 4.5: sampling rate in important pixels at equal frame time",
                rate_rows,
                note="Both steps chosen by the time-critical controller for the frame time of a "
                f"uniform step {STEP:g} frame (view azimuth 30°); adaptive: ratio 4, dilation 5. "
                "Goal ≥ +40 % median.",
            ),
            Table.of_rows(
                "Tables 4.6 / 4.8: significant pixels detected, corrected, missed while turning",
                class_rows,
                note="5° per frame, step 0.5, ratio 4, threshold 0.05; against the uniform frame "
                "of each view; mean over the frames after the first. Goal: missed ≤ 1 % with 5×5.",
            ),
            Table.of_rows(
                "Fig 4.12: overhead when every pixel is important",
                overhead_rows,
                note="Median of interleaved frames: the adaptive shader with a reset (all-ones) "
                "map, its upload and read-back, against the shader without adaptive code. "
                "Goal ≤ 1.03.",
            ),
        ]
        + (
            [
                Table(
                    "Dragging the 512×512×275 chest CT in a 1000×700 view (llvmpipe)",
                    list(drag),
                    [drag],
                    note="A scripted full turn with the window's time-critical settings, then the "
                    "full-quality frame that follows the last event. Goal: ≥ 8 fps held, still "
                    "frame ≤ 3 s. RMSE (0–255) of interactive frames against the still frame of "
                    "the same view.",
                )
            ]
            if drag
            else []
        ),
        plots=[
            Plot(
                "speed_vs_error",
                "RMSE against a 0.25-voxel frame, uniform and adaptive (steps 0.5-4)",
                "frame time (s)",
                "RGBA RMSE (0-255)",
                series,
            )
        ],
    )
