"""One view rendered with adaptive sampling and checked against its uniform high-rate frame.

:func:`adaptive_frame` resets the importance map, so the first frame has every pixel important:
it is the uniform high-rate reference of the same view (same step, same window). The second
frame samples from the first one's map, as the frame after a still view would; its diagnostics
pass gives each ray's sampling class, hence the detected / corrected / missed statistics.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..sampling import AdaptiveStats, adaptive_stats
from ..sampling.statistics import CORRECTED, HIGH, LOW
from .layers import RenderResult
from .offscreen_renderer import OffscreenRenderer

__all__ = ["AdaptiveFrame", "adaptive_frame", "after_loop_frame", "diagnostic_images", "rmse"]


@dataclasses.dataclass
class AdaptiveFrame:
    result: RenderResult  # the adaptive frame
    reference: RenderResult  # the uniform high-rate frame of the same view
    classes: np.ndarray  # per-pixel sampling class (fcvr_vtk.sampling.statistics)
    importance: np.ndarray  # the map the adaptive frame sampled (uint8, 1 important)
    stats: AdaptiveStats
    threshold: float  # the alpha of a significant pixel

    @property
    def rmse(self) -> float:
        return rmse(self.result.rgba, self.reference.rgba)


def rmse(a: np.ndarray, b: np.ndarray) -> float:
    """Root-mean-square difference of two uint8 RGBA images, in 8-bit units."""
    return float(np.sqrt(np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)))


def adaptive_frame(renderer: OffscreenRenderer) -> AdaptiveFrame:
    """Render the renderer's view twice with ``scene.adaptive`` on (see the module doc)."""
    scene = renderer.scene
    if not scene.adaptive.enabled:
        raise ValueError("adaptive_frame needs scene.adaptive.enabled")
    renderer.adaptive.reset()
    reference = renderer.render(layers=False)
    result = renderer.render(layers=False)
    importance = renderer.adaptive.uploaded
    assert importance is not None
    classes = renderer.sampling_classes()
    alpha = reference.rgba[..., 3].astype(np.float32) / 255.0
    stats = adaptive_stats(alpha, classes, scene.adaptive.threshold)
    return AdaptiveFrame(
        result, reference, classes, importance.copy(), stats, scene.adaptive.threshold
    )


def after_loop_frame(renderer: OffscreenRenderer) -> tuple[np.ndarray, np.ndarray, float]:
    """The check-after-the-loop variant of the correction (thesis Table 4.4) for the view of
    the renderer, whose scene has adaptive sampling on and ``correction="off"``.

    One frame marches every ray at the rate the carried map gives it; the rays that were at the
    low rate and still ended above the threshold are then cast again from the start at the high
    rate, in a second pass that ends every other ray at once, and replace the first pass's
    pixels. Returns the merged image (uint8 RGBA), the recast pixels and the seconds of both
    passes with the read-back and the merge.
    """
    scene = renderer.scene
    if not scene.adaptive.enabled or scene.adaptive.correction != "off":
        raise ValueError("the after-the-loop check needs adaptive sampling with correction off")
    fcv = renderer.focus_context
    t0 = time.perf_counter()
    first = renderer.render(layers=False).rgba
    importance = renderer.adaptive.uploaded
    assert importance is not None
    recast = (importance == 0) & (first[..., 3] / 255.0 > scene.adaptive.threshold)
    with renderer.same_frame():
        renderer.adaptive.use_map(recast.astype(np.uint8))
        fcv.set_adaptive_state(recast=True)
        try:
            second = renderer.render(layers=False).rgba
        finally:
            fcv.set_adaptive_state(recast=False)
            renderer.adaptive.use_map(importance)
    merged = np.where(recast[..., None], second, first)
    return merged, recast, time.perf_counter() - t0


def diagnostic_images(frame: AdaptiveFrame) -> dict[str, np.ndarray]:
    """The diagnostic views as RGB uint8 images: ``importance`` (white: important), ``rate``
    (red: high rate from the start, green: corrected, blue: low rate; Fig 4.7) and
    ``classification`` of the significant pixels (Fig 4.9: white detected, green corrected,
    red missed; grey the other pixels of the image)."""
    importance = np.repeat((frame.importance * 255)[..., None], 3, axis=2).astype(np.uint8)
    colours = {HIGH: (255, 0, 0), CORRECTED: (0, 255, 0), LOW: (0, 0, 255)}
    rate = np.zeros((*frame.classes.shape, 3), np.uint8)
    for cls, rgb in colours.items():
        rate[frame.classes == cls] = rgb
    significant = frame.reference.rgba[..., 3] / 255.0 > frame.threshold
    classification = np.full_like(rate, 40)
    classification[significant & (frame.classes == HIGH)] = (255, 255, 255)
    classification[significant & (frame.classes == CORRECTED)] = (0, 255, 0)
    classification[significant & ~np.isin(frame.classes, (HIGH, CORRECTED))] = (255, 0, 0)
    return {"importance": importance, "rate": rate, "classification": classification}
