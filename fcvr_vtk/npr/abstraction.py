"""Image-space abstraction of thesis §3.2.2: Kuwahara filter and saturation variation.

Both take colour images (H, W, C) — RGB or premultiplied RGBA, uint8 or float — and return the
same shape and dtype.

- :func:`kuwahara` (Kuwahara et al. 1976, §3.2.2.4): each pixel becomes the mean colour of the
  one of its four overlapping ``(r+1) × (r+1)`` quadrants (the pixel in each corner) whose
  colour variance — the sum of the R, G, B variances — is least; ties go to the first of
  top-left, top-right, bottom-left, bottom-right. Windows past the border repeat the edge
  pixels. Running window sums (down the columns, then along the rows: O(1) per pixel, the cost
  does not grow with ``r``) give every window's mean and variance, each window once (it is a
  quadrant of four pixels); integer sums for uint8, so equal variances tie exactly. Alpha, when
  present, is averaged over the same quadrant. ``keep`` leaves chosen pixels (the visible
  focus) as they were.
- :func:`vary_saturation` (§3.2.2.5): HSV saturation scaled by ``factor`` with hue and value
  kept: ``c' = V + factor · (c − V)``, ``V = max(R, G, B)`` (exact in HSV, and linear in the
  colour, so it applies unchanged to premultiplied colour).
"""

from __future__ import annotations

import numpy as np

from ..jit import inline, overload, parallel_kernel, prange

__all__ = ["kuwahara", "vary_saturation"]


#: output rows per parallel task of the Kuwahara kernel (its buffers stay in the core's cache)
_BLOCK_ROWS = 32


@parallel_kernel
def _kuwahara_rows(src, r, keep, acc, lut, out):
    """Each pixel of ``out`` the mean of its least-variance quadrant of the RGBA ``src`` (ties:
    the first of top-left, top-right, bottom-left, bottom-right), or ``src`` itself where
    ``keep`` (an empty ``keep`` keeps none). ``src`` and ``out``: (H, W) uint32 (uint8 RGBA,
    one pixel a word: a quarter of the loads and stores) or (H, W, 4) float.

    Rows in blocks, one block per task. Window sums are running sums: down the columns (a
    column's sum over ``r + 1`` rows gains the next row and loses the first) and then along
    the row, in ``acc``'s dtype (int32/int64 for uint8 input: exact; float64 otherwise); the
    border repeats the edge pixels, so the ``r`` padded columns on each side have the edge
    column's sums. A ring of the last ``r + 1`` rows of windows holds both windows a pixel's
    quadrants need (window rows ``y`` and ``y + r``). The variance is compared as
    ``n · Σc² − Σ(Σc)²`` (``n`` times the sum of the colour variances; exact for integer sums);
    the chosen mean is ``Σc / n``: ``lut[Σc]`` (that mean rounded half to even) for uint8, else
    a division.
    """
    h, w = src.shape[0], src.shape[1]
    n = (r + 1) * (r + 1)
    wb = w + r  # window columns; window column x covers padded columns x .. x + r
    use_keep = keep.shape[0] > 0
    zero = acc[0]
    for b in prange((h + _BLOCK_ROWS - 1) // _BLOCK_ROWS):
        y0 = np.int64(b) * _BLOCK_ROWS
        y1 = min(y0 + _BLOCK_ROWS, h)
        col = np.empty((5, w + 2 * r), acc.dtype)  # sums over r + 1 rows: R, G, B, A, Σc²
        sums = np.empty((r + 1, 4, wb), acc.dtype)  # window sums, a ring of r + 1 rows
        score = np.empty((r + 1, wb), acc.dtype)  # n · Σc² − Σ(Σc)² per window
        flat = sums.reshape(-1)
        running = np.zeros(w + 2 * r + 1, acc.dtype)  # running[p]: Σ col[:p] of one channel
        squares = np.empty(wb, acc.dtype)  # the window sums of Σc²
        plane = 4 * wb  # a ring row of flat
        chosen = np.empty(w, np.int64)
        nothing = np.zeros_like(src[0])
        # window row wy covers padded rows wy .. wy + r: source rows wy - r .. wy (clamped)
        for wy in range(y0, y1 + r):
            if wy == y0:
                col[:] = zero
                for j in range(wy - r, wy + 1):
                    _add_row(src[min(max(j, 0), h - 1)], nothing, r, col)
            else:  # add source row wy, drop row wy - r - 1
                _add_row(src[min(wy, h - 1)], src[min(max(wy - r - 1, 0), h - 1)], r, col)
            for k in range(5):
                for p in range(r):
                    col[k, p] = col[k, r]
                    col[k, r + w + p] = col[k, r + w - 1]
            # the window sums along the row: differences of the running sums (vectorised)
            slot = wy % (r + 1)
            for k in range(5):
                ck = col[k]
                total = zero
                for p in range(w + 2 * r):
                    running[p + 1] = total = total + ck[p]
                upper = running[r + 1 : r + 1 + wb]
                lower = running[:wb]
                dst = sums[slot, k] if k < 4 else squares
                for x in range(wb):
                    dst[x] = upper[x] - lower[x]
            s0 = sums[slot, 0]
            s1 = sums[slot, 1]
            s2 = sums[slot, 2]
            sc = score[slot]
            for x in range(wb):
                sc[x] = n * squares[x] - (s0[x] * s0[x] + s1[x] * s1[x] + s2[x] * s2[x])
            y = wy - r  # its quadrants' windows are rows y and wy: both in the ring
            if y < y0:
                continue
            # the chosen window per pixel as an offset into the flat ring (a loop of selects,
            # which vectorises), then the means gathered from there
            top = y % (r + 1)
            st = score[top]
            sb = score[slot]
            for x in range(w):
                best = st[x]
                off = top * plane + x
                v = st[x + r]
                off = top * plane + x + r if v < best else off
                best = v if v < best else best
                v = sb[x]
                off = slot * plane + x if v < best else off
                best = v if v < best else best
                off = slot * plane + x + r if sb[x + r] < best else off
                chosen[x] = off
            o = out[y]
            for x in range(w):
                if use_keep and keep[y, x]:
                    o[x] = src[y, x]
                else:
                    _put_mean(o, x, flat, chosen[x], wb, n, lut)


@inline
def _add_row(add, drop, r, col):
    """``col[:, r:r+w] +=`` row ``add`` ``−`` row ``drop``: the four channels and (last) the
    sum of the colour channels' squares."""
    w = add.shape[0]
    zero = col[0, 0] - col[0, 0]
    # views, so that the loops index with the loop variable (and vectorise)
    c0 = col[0, r : r + w]
    c1 = col[1, r : r + w]
    c2 = col[2, r : r + w]
    c3 = col[3, r : r + w]
    c4 = col[4, r : r + w]
    for x in range(w):
        a0, a1, a2, a3 = _pixel(add, x, zero)
        d0, d1, d2, d3 = _pixel(drop, x, zero)
        c0[x] += a0 - d0
        c1[x] += a1 - d1
        c2[x] += a2 - d2
        c3[x] += a3 - d3
        c4[x] += (a0 * a0 + a1 * a1 + a2 * a2) - (d0 * d0 + d1 * d1 + d2 * d2)


def _pixel(row, x, zero):
    """The four channels of pixel ``x`` of a row (packed uint32 or (W, 4)), as ``zero``'s type."""
    if row.ndim == 1:
        p = int(row[x])
        return p & 255, (p >> 8) & 255, (p >> 16) & 255, p >> 24
    return tuple(zero + row[x, k] for k in range(4))


def _put_mean(row, x, sums, offset, stride, n, lut):
    """Pixel ``x`` of a row: the means ``sums[offset + k · stride] / n``, packed from ``lut``
    (those means rounded, half to even) for a uint32 row."""
    if row.ndim == 1:
        row[x] = sum(int(lut[int(sums[offset + k * stride])]) << (8 * k) for k in range(4))
    else:
        for k in range(4):
            row[x, k] = sums[offset + k * stride] / n


@overload(_pixel)
def _pixel_compiled(row, x, zero):
    if row.ndim == 1:

        def packed(row, x, zero):
            p = np.int32(row[x])  # the word's bits (alpha's top bit makes it negative)
            return p & 255, (p >> 8) & 255, (p >> 16) & 255, (p >> 24) & 255

        return packed

    def channels(row, x, zero):
        return zero + row[x, 0], zero + row[x, 1], zero + row[x, 2], zero + row[x, 3]

    return channels


@overload(_put_mean)
def _put_mean_compiled(row, x, sums, offset, stride, n, lut):
    if row.ndim == 1:

        def packed(row, x, sums, offset, stride, n, lut):
            row[x] = (
                np.uint32(lut[np.int64(sums[offset])])
                | (np.uint32(lut[np.int64(sums[offset + stride])]) << 8)
                | (np.uint32(lut[np.int64(sums[offset + 2 * stride])]) << 16)
                | (np.uint32(lut[np.int64(sums[offset + 3 * stride])]) << 24)
            )

        return packed

    def channels(row, x, sums, offset, stride, n, lut):
        for k in range(4):
            row[x, k] = np.float64(sums[offset + k * stride]) / n

    return channels


def _colour(image: np.ndarray, what: str) -> np.ndarray:
    a = np.asarray(image)
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError(f"{what} needs an (H, W, 3) or (H, W, 4) colour image, got {a.shape}")
    return a


def _keep_mask(keep: np.ndarray | None, shape: tuple[int, ...]) -> np.ndarray:
    """The kernels' ``keep``: bool (H, W), or (0, 0) for none."""
    if keep is None:
        return np.zeros((0, 0), np.bool_)
    if np.shape(keep) != shape[:2]:
        raise ValueError(f"the keep mask must be {shape[:2]}, got {np.shape(keep)}")
    return np.ascontiguousarray(keep, np.bool_)


#: the dtypes the kernels read and write as they are; others go through float64
_NATIVE = (np.uint8, np.float32, np.float64)


def _working(dtype) -> type:
    return dtype.type if dtype in _NATIVE else np.float64


def _like(values: np.ndarray, dtype) -> np.ndarray:
    """``values`` (a kernel's result) in the input's ``dtype``: integers rounded and clipped."""
    if values.dtype == dtype:
        return values
    if np.issubdtype(dtype, np.integer):
        info = np.iinfo(dtype)
        return np.clip(np.rint(values), info.min, info.max).astype(dtype)
    return values.astype(dtype)


def kuwahara(image: np.ndarray, radius: int = 3, keep: np.ndarray | None = None) -> np.ndarray:
    """The Kuwahara filter of radius ``radius`` (quadrants of ``(radius+1)²`` pixels); pixels
    where ``keep`` (bool (H, W)) is True keep their value."""
    a = _colour(image, "the Kuwahara filter")
    if isinstance(radius, bool) or not isinstance(radius, (int, np.integer)) or radius < 1:
        raise ValueError(f"the Kuwahara radius must be an integer >= 1, got {radius!r}")
    r = int(radius)
    n = (r + 1) ** 2
    if a.dtype == np.uint8:  # exact integer sums; n · Σc² reaches n² · 3 · 255²
        acc = np.int32 if n * n * 3 * 255 * 255 < 2**31 else np.int64
        lut = np.rint(np.arange(255 * n + 1) / n).astype(np.uint8)
        dtype = np.uint8
    else:
        acc, lut = np.float64, np.zeros(0, np.uint8)
        dtype = _working(a.dtype)
    h, w, c = a.shape
    if c == 4:
        src = np.ascontiguousarray(a, dtype)
    else:  # the kernel reads four channels: RGB gets a zero alpha
        src = np.zeros((h, w, 4), dtype)
        src[..., :3] = a
    keep_mask = _keep_mask(keep, a.shape)
    out = np.empty(src.shape, dtype)
    if dtype == np.uint8:  # one pixel a uint32 word
        _kuwahara_rows(src.view(np.uint32)[..., 0], r, keep_mask, np.zeros(1, acc), lut,
                       out.view(np.uint32)[..., 0])  # fmt: skip
    else:
        _kuwahara_rows(src, r, keep_mask, np.zeros(1, acc), lut, out)
    return _like(out[..., :c] if c == 3 else out, a.dtype)


def vary_saturation(
    image: np.ndarray, factor: float, keep: np.ndarray | None = None
) -> np.ndarray:
    """HSV saturation times ``factor`` (0 grey, 1 unchanged, in [0, 1]), hue and value kept;
    pixels where ``keep`` (bool (H, W)) is True keep their value."""
    a = _colour(image, "saturation variation")
    if not 0.0 <= factor <= 1.0:
        raise ValueError(f"the saturation factor must be in [0, 1], got {factor}")
    out = np.empty(a.shape, _working(a.dtype))
    keep_mask = _keep_mask(keep, a.shape)
    _saturate(np.ascontiguousarray(a), np.float32(factor), keep_mask, out.dtype == np.uint8, out)
    return _like(out, a.dtype)


@parallel_kernel
def _saturate(src, factor, keep, rounded, out):
    """``c' = V + factor · (c − V)`` in float32 (rounded half to even for uint8 ``out``)."""
    h, w, c = src.shape
    use_keep = keep.shape[0] > 0
    for y in prange(h):
        for x in range(w):
            if use_keep and keep[y, x]:
                for k in range(c):
                    out[y, x, k] = src[y, x, k]
                continue
            v = max(np.float32(src[y, x, 0]), np.float32(src[y, x, 1]), np.float32(src[y, x, 2]))
            for k in range(c):
                s = np.float32(src[y, x, k])
                t = v + factor * (s - v) if k < 3 else s
                out[y, x, k] = min(max(np.rint(t), np.float32(0)), np.float32(255)) if rounded else t
