"""Image-space abstraction of thesis §3.2.2: Kuwahara filter and saturation variation.

Both take colour images (H, W, C) — RGB or premultiplied RGBA, uint8 or float — and return the
same shape and dtype.

- :func:`kuwahara` (Kuwahara et al. 1976, §3.2.2.4): each pixel becomes the mean colour of the
  one of its four overlapping ``(r+1) × (r+1)`` quadrants (the pixel in each corner) whose
  colour variance — the sum of the R, G, B variances — is least; ties go to the first of
  top-left, top-right, bottom-left, bottom-right. Windows past the border repeat the edge
  pixels. Summed-area tables (float64) give every window's mean and variance in O(1) (each
  window once: it is a quadrant of four pixels), so the cost does not grow with ``r``. Alpha, when present, is averaged over the same quadrant.
- :func:`vary_saturation` (§3.2.2.5): HSV saturation scaled by ``factor`` with hue and value
  kept: ``c' = V + factor · (c − V)``, ``V = max(R, G, B)`` (exact in HSV, and linear in the
  colour, so it applies unchanged to premultiplied colour).
"""

from __future__ import annotations

import numpy as np

from ..jit import parallel_kernel, prange

__all__ = ["kuwahara", "vary_saturation"]


@parallel_kernel
def _summed_area(padded, colour_channels, sat):
    """``sat[y, x, k]``: sums over ``padded[:y, :x]`` of each channel and (last) of the squares
    of the colour channels; rows in parallel, then the columns in parallel blocks (contiguous
    along the rows, cache-friendly)."""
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
    n = (w + 1) * (c + 1)
    flat = sat.reshape(h + 1, n)
    block = 512
    for b in prange((n + block - 1) // block):
        lo = b * block
        hi = min(lo + block, n)
        for i in range(lo, hi):
            flat[0, i] = 0.0
        for y in range(1, h + 1):
            for i in range(lo, hi):
                flat[y, i] += flat[y - 1, i]

@parallel_kernel
def _boxes(sat, r, colour_channels, box):
    """box[y, x]: the means of each channel over the (r+1)^2 window with its top-left corner
    at padded (y, x), then (last) the window's colour variance."""
    hb, wb, c1 = box.shape
    c = c1 - 1
    inv = 1.0 / ((r + 1) * (r + 1))
    for y in prange(hb):
        for x in range(wb):
            y1 = y + r + 1
            x1 = x + r + 1
            var = (sat[y1, x1, c] - sat[y, x1, c] - sat[y1, x, c] + sat[y, x, c]) * inv
            for k in range(c):
                m = (sat[y1, x1, k] - sat[y, x1, k] - sat[y1, x, k] + sat[y, x, k]) * inv
                box[y, x, k] = m
                if k < colour_channels:
                    var -= m * m
            box[y, x, c] = var

@parallel_kernel
def _pick(box, r, out):
    """Each pixel takes the means of its least-variance quadrant (ties: the first)."""
    h, w, c = out.shape
    for yy in prange(h):
        y = np.int64(yy)  # prange's index is unsigned: mixed with signed it would become float
        for x in range(w):
            by = y
            bx = x
            best = box[y, x, c]
            for q in range(1, 4):
                qy = y + r * (q // 2)
                qx = x + r * (q % 2)
                v = box[qy, qx, c]
                if v < best:
                    best = v
                    by = qy
                    bx = qx
            for k in range(c):
                out[y, x, k] = box[by, bx, k]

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
    box = np.empty((h + r, w + r, c + 1), np.float64)
    _boxes(sat, r, 3, box)
    out = np.empty((h, w, c), np.float64)
    _pick(box, r, out)
    return _like(out, a.dtype)


def vary_saturation(image: np.ndarray, factor: float) -> np.ndarray:
    """HSV saturation times ``factor`` (0 grey, 1 unchanged, in [0, 1]), hue and value kept."""
    a = _colour(image, "saturation variation")
    if not 0.0 <= factor <= 1.0:
        raise ValueError(f"the saturation factor must be in [0, 1], got {factor}")
    out = np.empty(a.shape, np.float32)
    _saturate(np.ascontiguousarray(a), np.float32(factor), out)
    return _like(out, a.dtype)


@parallel_kernel
def _saturate(src, factor, out):
    h, w, c = src.shape
    for y in prange(h):
        for x in range(w):
            v = max(np.float32(src[y, x, 0]), np.float32(src[y, x, 1]), np.float32(src[y, x, 2]))
            for k in range(c):
                s = np.float32(src[y, x, k])
                out[y, x, k] = v + factor * (s - v) if k < 3 else s
