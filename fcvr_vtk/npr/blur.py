"""Separable Gaussian blur (compiled, row-parallel), matching ``scipy.ndimage.gaussian_filter``.

The kernel is scipy's: radius ``int(truncate * sigma + 0.5)``, weights ``exp(-x² / 2σ²)``
normalised to sum 1. Two borders:

- ``"nearest"`` repeats the edge pixel (scikit-image's ``filters.gaussian`` default);
- ``"renormalised"`` leaves out the taps past the edge and divides by the weight that remains —
  what ``skimage.feature.canny`` computes as ``gaussian(image, mode="constant") /
  gaussian(ones, mode="constant")`` (its "bleed-over" correction), in one pass.
"""

from __future__ import annotations

import numpy as np

from ..jit import kernel, parallel_kernel, prange

__all__ = ["gaussian_weights", "gaussian"]

BORDERS = ("nearest", "renormalised")


def gaussian_weights(sigma: float, truncate: float = 4.0) -> np.ndarray:
    """The 1-D Gaussian taps (float64, odd length, sum 1)."""
    if not sigma > 0:
        raise ValueError(f"sigma must be > 0, got {sigma}")
    radius = int(truncate * sigma + 0.5)
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    w = np.exp(-0.5 * (x / sigma) ** 2)
    return w / w.sum()


@kernel
def _tap(i, n, renormalise):
    """The sample index for tap position ``i`` of ``n`` samples: clamped, or -1 (left out)."""
    if 0 <= i < n:
        return i
    if renormalise:
        return -1
    return 0 if i < 0 else n - 1


@parallel_kernel
def _blur_rows(src, w, renormalise, out):
    h, n = src.shape
    r = (w.size - 1) // 2
    for y in prange(h):
        for x in range(n):
            acc = 0.0
            total = 0.0
            for k in range(-r, r + 1):
                xx = _tap(x + k, n, renormalise)
                if xx >= 0:
                    acc += w[k + r] * src[y, xx]
                    total += w[k + r]
            out[y, x] = acc / total


@parallel_kernel
def _blur_columns(src, w, renormalise, out):
    h, n = src.shape
    r = (w.size - 1) // 2
    for y in prange(h):
        total = 0.0
        for k in range(-r, r + 1):
            if _tap(y + k, h, renormalise) >= 0:
                total += w[k + r]
        for x in range(n):
            out[y, x] = 0.0
        for k in range(-r, r + 1):
            yy = _tap(y + k, h, renormalise)
            if yy >= 0:
                wk = w[k + r] / total
                for x in range(n):
                    out[y, x] += wk * src[yy, x]


def gaussian(image: np.ndarray, sigma: float, border: str = "nearest") -> np.ndarray:
    """``image`` (H, W) blurred by a Gaussian of ``sigma`` pixels, as float32."""
    if border not in BORDERS:
        raise ValueError(f"border must be one of {', '.join(BORDERS)}, got {border!r}")
    src = np.ascontiguousarray(image, dtype=np.float32)
    w = gaussian_weights(sigma)
    tmp = np.empty(src.shape, np.float32)
    out = np.empty(src.shape, np.float32)
    renormalise = border == "renormalised"
    _blur_rows(src, w, renormalise, tmp)
    _blur_columns(tmp, w, renormalise, out)
    return out
