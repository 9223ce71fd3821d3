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

from ..jit import get_num_threads, inline, overload, parallel_kernel, prange, types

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


@parallel_kernel
def _blur_difference(src, luma, wa, wb, renormalise, threshold, tasks, out):
    """``G_a(src) − G_b(src)`` for the 1-D Gaussians ``wa`` and ``wb`` (an empty ``wb``:
    ``G_a(src)``), separable, both in one pass over the data, into ``out``: float32 (H, W), or
    bool (H, W) for the edge pixels ``|G_a − G_b| >= threshold``. ``src`` is grey (H, W) or a
    colour layer ((H, W, 3 or 4), or uint8 RGBA as uint32 words (H, W)) whose weighted sum
    ``luma · (R, G, B)`` is blurred (computed as each row is read: no grey image in memory).

    The rows are split in ``tasks`` contiguous bands (one per thread). A task blurs each
    source row its band needs once along x, with both kernels, into two rings of the last
    ``2 r + 1`` blurred rows (``r`` the larger radius: a few rows, they stay in the core's
    cache), and sums each output row along y from the ring. Rows past the border repeat the
    edge row, or with ``renormalise`` are left out and each pass divides by the weight that
    remains (the sums of the kernel's taps inside the image, along x and along y).
    """
    h, w = out.shape
    ra = (wa.size - 1) // 2
    rb = (wb.size - 1) // 2 if wb.size > 0 else 0
    two = wb.size > 0
    big = max(ra, rb)
    ring = 2 * big + 1
    # the weight left inside the image at each x (and y), when renormalising
    na_x, nb_x = _weight_inside(wa, w, renormalise), _weight_inside(wb, w, renormalise)
    na_y, nb_y = _weight_inside(wa, h, renormalise), _weight_inside(wb, h, renormalise)
    band = (h + tasks - 1) // tasks
    for t in prange(tasks):
        y0 = np.int64(t) * band
        y1 = min(y0 + band, h)
        padded = np.zeros(w + 2 * big, np.float32)
        ha = np.empty((ring, w), np.float32)
        hb = np.empty((ring if two else 0, w), np.float32)
        o = np.empty(w, np.float32)
        loaded = max(y0 - big, 0)  # the next source row to blur along x
        for y in range(y0, y1):
            while loaded <= min(y + big, h - 1):
                _read_row(src, loaded, luma, padded[big : big + w])
                if not renormalise:  # repeat the edge pixels (else the zeros stay)
                    for p in range(big):
                        padded[p] = padded[big]
                        padded[big + w + p] = padded[big + w - 1]
                _blur_row(padded, wa, big - ra, na_x, ha[loaded % ring])
                if two:
                    _blur_row(padded, wb, big - rb, nb_x, hb[loaded % ring])
                loaded += 1
            o[:] = 0.0
            _blur_column(ha, wa, y - ra, h, renormalise, na_y[y], 1.0, o)
            if two:
                _blur_column(hb, wb, y - rb, h, renormalise, nb_y[y], -1.0, o)
            _write_row(o, threshold, out[y])


def _read_row(src, y, luma, dst):
    """``dst[x]`` = row ``y`` of a grey ``src``, or ``luma · (R, G, B)`` of a colour one ((H, W,
    3 or 4), or uint8 RGBA packed in uint32 words), as float32 (the compiled versions below;
    this is the same for a Python caller)."""
    if src.dtype == np.uint32:
        dst[:] = src[y].view(np.uint8).reshape(-1, 4)[:, :3].astype(np.float32) @ luma
    elif src.ndim == 2:
        dst[:] = src[y]
    else:
        dst[:] = src[y, :, :3].astype(np.float32) @ luma


def _write_row(row, threshold, out):
    """A blurred row into ``out``: as it is (float32), or ``|row| >= threshold`` (bool)."""
    if out.dtype == np.bool_:
        out[:] = np.abs(row) >= threshold
    else:
        out[:] = row


@overload(_read_row)
def _read_row_compiled(src, y, luma, dst):
    if src.ndim == 2 and isinstance(src.dtype, types.Float):

        def grey(src, y, luma, dst):
            row = src[y]
            for x in range(dst.size):
                dst[x] = row[x]

        return grey

    if src.ndim == 2:  # uint8 RGBA, a pixel one uint32 word: shifts instead of strided loads

        def packed(src, y, luma, dst):
            row = src[y]
            for x in range(dst.size):
                p = row[x]
                dst[x] = (
                    luma[0] * np.float32(p & 255)
                    + luma[1] * np.float32((p >> 8) & 255)
                    + luma[2] * np.float32((p >> 16) & 255)
                )

        return packed

    def colour(src, y, luma, dst):
        row = src[y]
        for x in range(dst.size):  # the float32 sum of edges.luminance, term by term
            dst[x] = (
                luma[0] * np.float32(row[x, 0])
                + luma[1] * np.float32(row[x, 1])
                + luma[2] * np.float32(row[x, 2])
            )

    return colour


@overload(_write_row)
def _write_row_compiled(row, threshold, out):
    if isinstance(out.dtype, types.Boolean):

        def edges(row, threshold, out):
            for x in range(out.size):
                out[x] = abs(row[x]) >= threshold

        return edges

    def values(row, threshold, out):
        for x in range(out.size):
            out[x] = row[x]

    return values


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
def _blur_column(ring, wk, first, h, renormalise, inside, sign, out):
    """``out += sign · Σ_k wk[k] · (source row first + k) / inside``, source row ``yy`` held
    in ``ring[yy % len(ring)]``; rows past the image's border (``h`` rows) repeat the edge
    row, or are left out."""
    scale = sign / inside
    for k in range(wk.size):
        yy = first + k  # the source row of this tap
        if yy < 0 or yy >= h:
            if renormalise:
                continue
            yy = min(max(yy, 0), h - 1)
        wt = np.float32(wk[k] * scale)
        row = ring[yy % ring.shape[0]]
        for x in range(out.size):
            out[x] += wt * row[x]


def gaussian(image: np.ndarray, sigma: float, border: str = "nearest") -> np.ndarray:
    """``image`` (H, W) blurred by a Gaussian of ``sigma`` pixels, as float32."""
    return blur_difference(image, sigma, None, border)


def blur_difference(
    image: np.ndarray,
    sigma: float,
    sigma_b: float | None,
    border: str = "nearest",
    threshold: float | None = None,
    luma: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """``G_σ(image) − G_σb(image)`` (H, W) as float32, or ``G_σ(image)`` for ``sigma_b`` None;
    with a ``threshold``, the bool edge pixels ``|…| >= threshold`` (the comparison in float32,
    as numpy makes it for a float32 image and a Python float).

    ``image`` is grey (H, W), or a colour image (H, W, 3 or 4) blurred as the weighted sum
    ``luma · (R, G, B)`` of its channels in float32. ``out`` (float32, or bool with a
    threshold; C-contiguous (H, W)) is written and returned instead of a new array.
    """
    if border not in BORDERS:
        raise ValueError(f"border must be one of {', '.join(BORDERS)}, got {border!r}")
    a = np.asarray(image)
    if a.ndim == 3 and luma is not None:
        src = np.ascontiguousarray(a)
        if src.dtype == np.uint8 and src.shape[2] == 4:  # one pixel a word (little-endian)
            src = src.view(np.uint32)[..., 0]
        weights = np.ascontiguousarray(luma, np.float32)
    elif a.ndim == 2:
        src = np.ascontiguousarray(a, dtype=np.float32)
        weights = np.zeros(3, np.float32)
    else:
        raise ValueError(
            f"blur_difference needs a grey (H, W) image, or a colour one and luma, got {a.shape}"
        )
    dtype = np.float32 if threshold is None else np.bool_
    if out is None:
        out = np.empty(a.shape[:2], dtype)
    elif out.shape != a.shape[:2] or out.dtype != dtype or not out.flags.c_contiguous:
        raise ValueError(f"out must be a C-contiguous {np.dtype(dtype)} array of {a.shape[:2]}")
    wa = gaussian_weights(sigma)
    wb = np.zeros(0) if sigma_b is None else gaussian_weights(sigma_b)
    limit = np.float32(0.0 if threshold is None else threshold)
    tasks = max(min(get_num_threads(), a.shape[0]), 1)  # (not cacheable inside the kernel)
    _blur_difference(src, weights, wa, wb, border == "renormalised", limit, tasks, out)
    return out
