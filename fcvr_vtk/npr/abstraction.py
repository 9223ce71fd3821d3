"""Image-space abstraction of thesis §3.2.2: Kuwahara filter and saturation variation.

Both take colour images (H, W, C) — RGB or premultiplied RGBA, uint8 or float — and return the
same shape and dtype.

- :func:`kuwahara` (Kuwahara et al. 1976, §3.2.2.4): each pixel becomes the mean colour of the
  one of its four overlapping ``(r+1) × (r+1)`` quadrants (the pixel in each corner) whose
  colour variance — the sum of the R, G, B variances — is least; ties go to the first of
  top-left, top-right, bottom-left, bottom-right. Windows past the border repeat the edge
  pixels. Summed-area tables (float64) give every quadrant's sums in O(1), so the cost does not
  grow with ``r``. Alpha, when present, is averaged over the same quadrant.
- :func:`vary_saturation` (§3.2.2.5): HSV saturation scaled by ``factor`` with hue and value
  kept: ``c' = V + factor · (c − V)``, ``V = max(R, G, B)`` (exact in HSV, and linear in the
  colour, so it applies unchanged to premultiplied colour).
"""

from __future__ import annotations

import numpy as np

from .jit import parallel_kernel, prange

__all__ = ["kuwahara", "vary_saturation"]


@parallel_kernel
def _summed_area(padded, colour_channels, sat):
    """``sat[y, x, k]``: sums over ``padded[:y, :x]`` of each channel and (last) of the squares
    of the colour channels; row sums in parallel, then columns in parallel."""
    h, w, c = padded.shape
    for y in prange(h):
        for k in range(c + 1):
            sat[y + 1, 0, k] = 0.0
        for x in range(w):
            sq = 0.0
            for k in range(c):
                v = np.float64(padded[y, x, k])
                sat[y + 1, x + 1, k] = sat[y + 1, x, k] + v
                if k < colour_channels:
                    sq += v * v
            sat[y + 1, x + 1, c] = sat[y + 1, x, c] + sq
    for x in prange(w + 1):
        for k in range(c + 1):
            sat[0, x, k] = 0.0
            for y in range(1, h + 1):
                sat[y, x, k] += sat[y - 1, x, k]


@parallel_kernel
def _quadrant_means(sat, r, colour_channels, h, w, out):
    c = out.shape[2]
    n = float((r + 1) * (r + 1))
    for y in prange(h):
        for x in range(w):
            best = np.inf
            by = 0
            bx = 0
            # quadrant corners in padded coordinates (the pixel is at y + r, x + r)
            for q in range(4):
                y0 = y + r * (q // 2)
                x0 = x + r * (q % 2)
                y1 = y0 + r + 1
                x1 = x0 + r + 1
                var = 0.0
                sq = sat[y1, x1, c] - sat[y0, x1, c] - sat[y1, x0, c] + sat[y0, x0, c]
                for k in range(colour_channels):
                    s = sat[y1, x1, k] - sat[y0, x1, k] - sat[y1, x0, k] + sat[y0, x0, k]
                    var -= s * s
                var = (sq + var / n) / n
                if var < best:
                    best = var
                    by = y0
                    bx = x0
            for k in range(c):
                s = (
                    sat[by + r + 1, bx + r + 1, k]
                    - sat[by, bx + r + 1, k]
                    - sat[by + r + 1, bx, k]
                    + sat[by, bx, k]
                )
                out[y, x, k] = s / n


def _colour(image: np.ndarray, what: str) -> np.ndarray:
    a = np.asarray(image)
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError(f"{what} needs an (H, W, 3) or (H, W, 4) colour image, got {a.shape}")
    return a


def _like(values: np.ndarray, dtype) -> np.ndarray:
    if dtype == np.uint8:
        return np.clip(np.rint(values), 0, 255).astype(np.uint8)
    return values.astype(dtype)


def kuwahara(image: np.ndarray, radius: int = 3) -> np.ndarray:
    """The Kuwahara filter of radius ``radius`` (quadrants of ``(radius+1)²`` pixels)."""
    a = _colour(image, "the Kuwahara filter")
    if isinstance(radius, bool) or not isinstance(radius, (int, np.integer)) or radius < 1:
        raise ValueError(f"the Kuwahara radius must be an integer >= 1, got {radius!r}")
    r = int(radius)
    h, w, c = a.shape
    padded = np.pad(a, ((r, r), (r, r), (0, 0)), mode="edge")
    sat = np.empty((h + 2 * r + 1, w + 2 * r + 1, c + 1), np.float64)
    _summed_area(padded, 3, sat)
    out = np.empty((h, w, c), np.float64)
    _quadrant_means(sat, r, 3, h, w, out)
    return _like(out, a.dtype)


def vary_saturation(image: np.ndarray, factor: float) -> np.ndarray:
    """HSV saturation times ``factor`` (0 grey, 1 unchanged, in [0, 1]), hue and value kept."""
    a = _colour(image, "saturation variation")
    if not 0.0 <= factor <= 1.0:
        raise ValueError(f"the saturation factor must be in [0, 1], got {factor}")
    rgb = a[..., :3].astype(np.float32)
    value = rgb.max(axis=2, keepdims=True)
    out = a.astype(np.float32, copy=True)
    out[..., :3] = value + np.float32(factor) * (rgb - value)
    return _like(out, a.dtype)
