"""Benchmark ``speed-correction`` (thesis Table 4.4): the correction of adaptive sampling in the
loop against the check after the loop, and no correction, while turning 5° a frame.

In the loop a low-rate ray whose alpha reaches the threshold goes back and continues at the high
rate; after the loop such a ray is cast again from its start at the high rate (a second pass
over those pixels only, see :func:`fcvr_vtk.render.adaptive_check.after_loop_frame`). Each is
compared with the uniform high-rate frame of the same view: missed significant pixels, RMSE
and the frame time (interleaved per view, so the machine's load drifts alike for all three).
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from ..render import OffscreenRenderer
from ..render.adaptive_check import after_loop_frame, rmse
from ..sampling.statistics import CORRECTED, HIGH
from .result import SuiteResult, Table
from .speed_suite import _datasets

MODES = ("loop", "after", "off")


def _renderer(volume, scene, size, correction: str | None) -> OffscreenRenderer:
    s = scene.copy()
    s.adaptive.enabled = correction is not None
    s.adaptive.dilation = 5
    s.adaptive.ratio = 4.0
    s.adaptive.correction = "loop" if correction == "loop" else "off"
    return OffscreenRenderer(volume, s, size)


def _frame(r: OffscreenRenderer, mode: str) -> tuple[float, np.ndarray, np.ndarray]:
    """(seconds, image, pixels at the high rate or corrected) of one frame."""
    if mode == "after":
        image, recast, seconds = after_loop_frame(r)
        high = (r.adaptive.uploaded == 1) | recast
        return seconds, image, high
    t0 = time.perf_counter()
    image = r.render(layers=False).rgba
    seconds = time.perf_counter() - t0
    return seconds, image, np.isin(r.sampling_classes(), (HIGH, CORRECTED))


def _rows(name, volume, scene, size, frames) -> list[dict]:
    renderers = {m: _renderer(volume, scene, size, m) for m in MODES}
    uniform = _renderer(volume, scene, size, None)
    acc: dict[str, list[tuple[float, float, float]]] = {m: [] for m in MODES}
    try:
        for i in range(frames):
            az = 5.0 * i
            uniform.scene.camera.azimuth = az
            t0 = time.perf_counter()
            reference = uniform.render(layers=False).rgba
            t_uniform = time.perf_counter() - t0
            significant = reference[..., 3] / 255.0 > 0.05
            for mode, r in renderers.items():
                r.scene.camera.azimuth = az
                seconds, image, high = _frame(r, mode)
                if i == 0:
                    continue  # no map yet: every pixel important
                missed = 100.0 * float((significant & ~high).sum()) / max(int(significant.sum()), 1)
                acc[mode].append((missed, rmse(image, reference), seconds / t_uniform))
    finally:
        for r in (*renderers.values(), uniform):
            r.close()
    return [
        {
            "dataset": name,
            "correction": mode,
            "missed %": statistics.fmean(a[0] for a in acc[mode]),
            "RMSE vs uniform": statistics.fmean(a[1] for a in acc[mode]),
            "time vs uniform": statistics.fmean(a[2] for a in acc[mode]),
        }
        for mode in MODES
    ]


def run(quick: bool = False) -> SuiteResult:
    size = (256, 256) if quick else (512, 512)
    frames = 3 if quick else 6
    load_before = os.getloadavg()
    rows = []
    for name, volume, scene in _datasets():
        print(f"  {name}", flush=True)
        rows += _rows(name, volume, scene, size, frames)
    load_after = os.getloadavg()
    return SuiteResult(
        suite="speed-correction",
        summary=(
            f"{size[0]}×{size[1]}, {frames} views 5° apart, step 0.5, ratio 4, dilation 5. "
            f"Machine load (1-min average) {load_before[0]:.1f} before, {load_after[0]:.1f} after."
        ),
        tables=[
            Table.of_rows(
                "Table 4.4: correction in the loop, after the loop, none",
                rows,
                note="Against the uniform high-rate frame of each view; the first view (no "
                "map yet) is left out. Time: the frame (after the loop: both passes, the "
                "read-back and the merge) over the uniform frame, same view.",
            )
        ],
    )
