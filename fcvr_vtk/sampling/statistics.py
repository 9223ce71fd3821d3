"""How well adaptive sampling found the pixels that matter (thesis Tables 4.6 / 4.8).

Against a uniform high-rate reference render of the same frame, a pixel is *significant* when
its reference alpha exceeds the threshold (0.05). Each significant pixel was either *detected*
(important in the map: sampled at the high rate from the start), *corrected* (started at the
low rate and switched to the high rate by the correction) or *missed* (sampled at the low rate
throughout). The shader's diagnostics pass writes the class of every ray
(:data:`HIGH`, :data:`CORRECTED`, :data:`LOW`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["HIGH", "CORRECTED", "LOW", "NO_RAY", "AdaptiveStats", "classify_rays", "adaptive_stats"]

#: per-pixel sampling classes, as :func:`classify_rays` reads them from the diagnostics image
NO_RAY, HIGH, CORRECTED, LOW = 0, 1, 2, 3


def classify_rays(rgba: np.ndarray) -> np.ndarray:
    """The sampling class per pixel from the diagnostics pass's image (uint8 (H, W, 3|4)):
    red high rate, green corrected, blue low rate, black no ray (the alpha is the ray's own)."""
    rgb = np.asarray(rgba)[..., :3]
    out = np.full(rgb.shape[:2], NO_RAY, np.uint8)
    out[rgb[..., 0] > 127] = HIGH
    out[rgb[..., 1] > 127] = CORRECTED
    out[rgb[..., 2] > 127] = LOW
    return out


@dataclasses.dataclass(frozen=True)
class AdaptiveStats:
    """Percentages of the significant pixels, and the mean reference alpha of the missed ones."""

    significant: int
    detected_pct: float
    corrected_pct: float
    missed_pct: float
    missed_alpha: float

    def to_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


def adaptive_stats(
    reference_alpha: np.ndarray, classes: np.ndarray, threshold: float = 0.05
) -> AdaptiveStats:
    """Detected / corrected / missed among the pixels with ``reference_alpha > threshold``."""
    significant = np.asarray(reference_alpha) > threshold
    n = int(significant.sum())
    if n == 0:
        return AdaptiveStats(0, 0.0, 0.0, 0.0, 0.0)
    classes = np.asarray(classes)
    missed = significant & ~np.isin(classes, (HIGH, CORRECTED))
    pct = lambda m: 100.0 * float((significant & m).sum()) / n  # noqa: E731
    return AdaptiveStats(
        significant=n,
        detected_pct=pct(classes == HIGH),
        corrected_pct=pct(classes == CORRECTED),
        missed_pct=pct(missed),
        missed_alpha=float(np.asarray(reference_alpha)[missed].mean()) if missed.any() else 0.0,
    )
