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

from ..jit import inline, parallel_kernel, prange

__all__ = ["gaussian_weights", "gaussian", "blur_difference"]

BORDERS = ("nearest", "renormalised")


def gaussian_weights(sigma: float, truncate: float = 4.0) -> np.ndarray:
    """The 1-D Gaussian taps (float64, odd length, sum 1)."""
    if not sigma > 0:
        raise ValueError(f"sigma must be > 0, got {sigma}")
    radius = int(truncate * sigma + 0.5)
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    w = np.exp(-0.5 * (x / sigma) ** 2)
    return w / w.sum()


#: output rows per parallel task (the task's blurred rows stay in the core's cache)
_BLOCK_ROWS = 32


@parallel_kernel
def _blur_difference(src, wa, wb, renormalise, out):
    """``out = G_a(src) − G_b(src)`` for the 1-D Gaussians ``wa`` and ``wb`` (an empty ``wb``:
    ``out = G_a(src)``), separable, both in one pass over the data.

    Rows in blocks, one block per task: each source row the block's output needs (its own
    rows and ``r`` more on either side, clamped or left out at the border) is blurred along x
    with both kernels into the task's buffers, then each output row sums those along y. With
    ``renormalise`` taps past the border are left out and each pass divides by the weight
    that remains (the sums of the kernel's taps inside the image, along x and along y).
    """
    h, w = src.shape
    ra = (wa.size - 1) // 2
    rb = (wb.size - 1) // 2 if wb.size > 0 else 0
    two = wb.size > 0
    big = max(ra, rb)
    # the weight left inside the image at each x (and y), when renormalising
    na_x, nb_x = _weight_inside(wa, w, renormalise), _weight_inside(wb, w, renormalise)
    na_y, nb_y = _weight_inside(wa, h, renormalise), _weight_inside(wb, h, renormalise)
    for b in prange((h + _BLOCK_ROWS - 1) // _BLOCK_ROWS):
        y0 = np.int64(b) * _BLOCK_ROWS
        y1 = min(y0 + _BLOCK_ROWS, h)
        lo = max(y0 - big, 0)
        hi = min(y1 + big, h)
        padded = np.zeros(w + 2 * big, np.float32)
        ha = np.empty((hi - lo, w), np.float32)
        hb = np.empty((hi - lo, w), np.float32)
        for yy in range(lo, hi):
            for x in range(w):
                padded[big + x] = src[yy, x]
            if not renormalise:  # repeat the edge pixels (else the zeros stay)
                for p in range(big):
                    padded[p] = src[yy, 0]
                    padded[big + w + p] = src[yy, w - 1]
            _blur_row(padded, wa, big - ra, na_x, ha[yy - lo])
            if two:
                _blur_row(padded, wb, big - rb, nb_x, hb[yy - lo])
        for y in range(y0, y1):
            o = out[y]
            o[:] = 0.0
            _blur_column(ha, wa, y - ra - lo, lo, h, renormalise, na_y[y], 1.0, o)
            if two:
                _blur_column(hb, wb, y - rb - lo, lo, h, renormalise, nb_y[y], -1.0, o)


@inline
def _weight_inside(wk, n, renormalise):
    """Per position along an axis of ``n`` samples: the sum of the taps of ``wk`` that fall
    inside it (all ones without ``renormalise``)."""
    inside = np.ones(n, np.float32)
    r = (wk.size - 1) // 2
    if renormalise and wk.size > 0:
        for i in range(n):
            t = 0.0
            for k in range(wk.size):
                if 0 <= i + k - r < n:
                    t += wk[k]
            inside[i] = t
    return inside


@inline
def _blur_row(padded, wk, offset, inside, out):
    """``out[x] = Σ_k wk[k] · padded[x + offset + k] / inside[x]``."""
    w = out.size
    out[:] = 0.0
    for k in range(wk.size):
        wt = np.float32(wk[k])
        tap = padded[offset + k : offset + k + w]  # a view: the loop vectorises
        for x in range(w):
            out[x] += wt * tap[x]
    for x in range(w):
        out[x] /= inside[x]


@inline
def _blur_column(rows, wk, first, lo, h, renormalise, inside, sign, out):
    """``out += sign · Σ_k wk[k] · rows[first + k] / inside``; rows past the image's border
    (``rows[0]`` is source row ``lo`` of ``h``) repeat the edge row, or are left out."""
    scale = sign / inside
    for k in range(wk.size):
        yy = first + k + lo  # the source row of this tap
        if yy < 0 or yy >= h:
            if renormalise:
                continue
            yy = min(max(yy, 0), h - 1)
        wt = np.float32(wk[k] * scale)
        row = rows[yy - lo]
        for x in range(out.size):
            out[x] += wt * row[x]


def gaussian(image: np.ndarray, sigma: float, border: str = "nearest") -> np.ndarray:
    """``image`` (H, W) blurred by a Gaussian of ``sigma`` pixels, as float32."""
    return blur_difference(image, sigma, None, border)


def blur_difference(
    image: np.ndarray, sigma: float, sigma_b: float | None, border: str = "nearest"
) -> np.ndarray:
    """``G_σ(image) − G_σb(image)`` (H, W) as float32, or ``G_σ(image)`` for ``sigma_b`` None."""
    if border not in BORDERS:
        raise ValueError(f"border must be one of {', '.join(BORDERS)}, got {border!r}")
    src = np.ascontiguousarray(image, dtype=np.float32)
    wa = gaussian_weights(sigma)
    wb = np.zeros(0) if sigma_b is None else gaussian_weights(sigma_b)
    out = np.empty(src.shape, np.float32)
    _blur_difference(src, wa, wb, border == "renormalised", out)
    return out
