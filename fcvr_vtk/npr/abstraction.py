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

from ..jit import get_num_threads, inline, overload, parallel_kernel, prange, types

__all__ = ["kuwahara", "vary_saturation"]


#: the largest quadrant whose uint8 means are rounded exactly from a float32 division: for a
#: sum Σ ≤ 255 n the quotient Σ / n lies 1 / 2n or more from any half-integer it does not equal,
#: more than float32's rounding error (2⁻¹⁶ below 256) while n < 2¹⁵
MAX_QUADRANT = 2**15 - 1


@parallel_kernel
def _kuwahara_rows(src, r, keep, acc, divisor, tasks, out):
    """Each pixel of ``out`` the mean of its least-variance quadrant of the RGBA ``src`` (ties:
    the first of top-left, top-right, bottom-left, bottom-right), or ``src`` itself where
    ``keep`` (bool (H, W)). ``src`` and ``out``: (H, W) uint32 (uint8 RGBA, one pixel a word:
    a quarter of the loads and stores) or (H, W, 4) float.

    The rows are split in ``tasks`` contiguous bands (one per thread). Window sums are running
    sums: down the columns (a column's sum over ``r + 1`` rows gains the next row and loses
    the first) and then along the row (differences of a running sum, the five channels' sums
    in one loop), in ``acc``'s dtype (int32/int64 for uint8 input: exact; float64 otherwise);
    the border repeats the edge pixels, so the ``r`` padded columns on each side have the
    edge column's sums. A ring of the last ``r + 1`` rows of windows holds both windows a
    pixel's quadrants need (window rows ``y`` and ``y + r``). The variance is compared as
    ``n · Σc² − Σ(Σc)²`` (``n`` times the sum of the colour variances; exact for integer
    sums); the chosen mean is ``Σc / divisor`` (``n`` as float32 for uint8, rounded half to
    even: exact, see :data:`MAX_QUADRANT`; as float64 otherwise).
    """
    h, w = src.shape[0], src.shape[1]
    n = (r + 1) * (r + 1)
    wb = w + r  # window columns; window column x covers padded columns x .. x + r
    zero = acc[0]
    band = (h + tasks - 1) // tasks
    for t in prange(tasks):
        y0 = np.int64(t) * band
        y1 = min(y0 + band, h)
        col = np.empty((5, w + 2 * r), acc.dtype)  # sums over r + 1 rows: R, G, B, A, Σc²
        sums = np.empty((r + 1, 4, wb), acc.dtype)  # window sums, a ring of r + 1 rows
        score = np.empty((r + 1, wb), acc.dtype)  # n · Σc² − Σ(Σc)² per window
        running = np.zeros((5, w + 2 * r + 1), acc.dtype)  # running[k, p]: Σ col[k, :p]
        squares = np.empty(wb, acc.dtype)  # the window sums of Σc²
        nothing = np.zeros_like(src[0])
        # the windows' means, a ring as sums (packed words for uint8, else 4 channels)
        means = np.empty((r + 1,) + out.shape[2:] + (wb,), out.dtype)
        flat = means.reshape(-1)
        plane = flat.size // (r + 1)  # a ring row of flat
        choice = np.empty(w, np.int64)  # the chosen window of each pixel, an offset in flat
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
            # the window sums along the row: differences of the running sums (five independent
            # running sums in one loop, then vectorised differences)
            slot = wy % (r + 1)
            c0, c1, c2, c3, c4 = col[0], col[1], col[2], col[3], col[4]
            q0, q1, q2, q3, q4 = running[0], running[1], running[2], running[3], running[4]
            t0 = t1 = t2 = t3 = t4 = zero
            for p in range(w + 2 * r):
                t0 += c0[p]
                t1 += c1[p]
                t2 += c2[p]
                t3 += c3[p]
                t4 += c4[p]
                q0[p + 1] = t0
                q1[p + 1] = t1
                q2[p + 1] = t2
                q3[p + 1] = t3
                q4[p + 1] = t4
            for k in range(5):
                upper = running[k, r + 1 : r + 1 + wb]
                lower = running[k, :wb]
                dst = sums[slot, k] if k < 4 else squares
                for x in range(wb):
                    dst[x] = upper[x] - lower[x]
            s0 = sums[slot, 0]
            s1 = sums[slot, 1]
            s2 = sums[slot, 2]
            sc = score[slot]
            for x in range(wb):
                sc[x] = n * squares[x] - (s0[x] * s0[x] + s1[x] * s1[x] + s2[x] * s2[x])
            _window_means(sums[slot], divisor, means[slot])
            y = wy - r  # its quadrants' windows are rows y and wy: both in the ring
            if y >= y0:
                top = y % (r + 1)
                _choose(score[top], sc, r, top * plane, slot * plane, choice)
                _gather(src[y], keep[y], flat, choice, wb, out[y])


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


def _choose(top, bottom, r, top_base, bottom_base, choice):
    """``choice[x]``: the ring offset (``top_base`` or ``bottom_base`` + a window column) of the
    window of least score among ``top[x]``, ``top[x + r]``, ``bottom[x]``, ``bottom[x + r]``,
    the first on a tie."""
    for x in range(choice.size):
        scores = (top[x], top[x + r], bottom[x], bottom[x + r])
        q = scores.index(min(scores))
        choice[x] = (bottom_base if q >= 2 else top_base) + x + (q & 1) * r


@overload(_choose)
def _choose_compiled(top, bottom, r, top_base, bottom_base, choice):
    if isinstance(top.dtype, types.Integer):

        def exact(top, bottom, r, top_base, bottom_base, choice):
            # the least of 4 · score + i (integer scores are not negative): min only, which
            # vectorises (a loop of selects on each candidate branched)
            for x in range(choice.size):
                k0 = np.int64(top[x]) * 4
                k1 = np.int64(top[x + r]) * 4 + 1
                k2 = np.int64(bottom[x]) * 4 + 2
                k3 = np.int64(bottom[x + r]) * 4 + 3
                q = min(min(k0, k1), min(k2, k3)) & 3
                choice[x] = top_base + x + (q & 1) * r + (q >> 1) * (bottom_base - top_base)

        return exact

    def compared(top, bottom, r, top_base, bottom_base, choice):
        for x in range(choice.size):
            best = top[x]
            off = top_base + x
            if top[x + r] < best:
                best = top[x + r]
                off = top_base + x + r
            if bottom[x] < best:
                best = bottom[x]
                off = bottom_base + x
            if bottom[x + r] < best:
                off = bottom_base + x + r
            choice[x] = off

    return compared


def _window_means(sums, divisor, means):
    """Each window's mean colour ``sums[k, x] / divisor`` (``sums``: (4, windows)) into
    ``means``: rounded half to even and packed into one uint32 word per window (a uint32
    row), or (4, windows) floats."""
    values = sums / divisor
    if means.ndim == 1:
        means[:] = sum(np.rint(values[k]).astype(np.uint32) << (8 * k) for k in range(4))
    else:
        means[:] = values


def _gather(src, keep, means, choice, stride, out):
    """``out[x]``: ``src[x]`` where ``keep[x]``, else the window mean at ``means[choice[x]]``
    (a packed word, or four channels ``stride`` apart)."""
    for x in range(out.shape[0]):
        if out.ndim == 1:
            out[x] = src[x] if keep[x] else means[choice[x]]
        else:
            out[x] = src[x] if keep[x] else means[choice[x] + stride * np.arange(4)]


@overload(_window_means)
def _window_means_compiled(sums, divisor, means):
    if means.ndim == 1:

        def packed(sums, divisor, means):
            s0, s1, s2, s3 = sums[0], sums[1], sums[2], sums[3]
            for x in range(means.size):
                means[x] = (
                    np.uint32(np.int32(np.rint(np.float32(s0[x]) / divisor)))
                    | (np.uint32(np.int32(np.rint(np.float32(s1[x]) / divisor))) << np.uint32(8))
                    | (np.uint32(np.int32(np.rint(np.float32(s2[x]) / divisor))) << np.uint32(16))
                    | (np.uint32(np.int32(np.rint(np.float32(s3[x]) / divisor))) << np.uint32(24))
                )

        return packed

    def channels(sums, divisor, means):
        for k in range(4):
            for x in range(means.shape[1]):
                means[k, x] = np.float64(sums[k, x]) / divisor

    return channels


@overload(_gather)
def _gather_compiled(src, keep, means, choice, stride, out):
    if out.ndim == 1:

        def packed(src, keep, means, choice, stride, out):
            for x in range(out.size):
                v = means[choice[x]]
                k = np.uint32(keep[x])  # a blend by masks: the select branched
                out[x] = (src[x] & (np.uint32(0) - k)) | (v & (k - np.uint32(1)))

        return packed

    def channels(src, keep, means, choice, stride, out):
        for x in range(out.shape[0]):
            for k in range(4):
                out[x, k] = src[x, k] if keep[x] else means[choice[x] + k * stride]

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


def _check_out(out: np.ndarray, image: np.ndarray, usable: bool) -> None:
    """``out`` must be like ``image`` (shape, dtype), C-contiguous, and ``usable`` (the filter's
    own conditions)."""
    if not (usable and out.shape == image.shape and out.dtype == image.dtype
            and out.flags.c_contiguous):  # fmt: skip
        raise ValueError(
            f"out must be a C-contiguous {image.dtype} array of {image.shape} the filter can "
            "write (see its docstring)"
        )


def kuwahara(
    image: np.ndarray, radius: int = 3, keep: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:  # fmt: skip
    """The Kuwahara filter of radius ``radius`` (quadrants of ``(radius+1)²`` pixels); pixels
    where ``keep`` (bool (H, W)) is True keep their value. ``out`` (for an (H, W, 4) image of
    uint8, float32 or float64: an array like it, C-contiguous, not sharing its memory) is
    filled and returned instead of a new array."""
    a = _colour(image, "the Kuwahara filter")
    if isinstance(radius, bool) or not isinstance(radius, (int, np.integer)) or radius < 1:
        raise ValueError(f"the Kuwahara radius must be an integer >= 1, got {radius!r}")
    r = int(radius)
    n = (r + 1) ** 2
    if a.dtype == np.uint8:  # exact integer sums; n · Σc² reaches n² · 3 · 255²
        if n > MAX_QUADRANT:
            raise ValueError(f"the Kuwahara radius must be at most 180 for uint8 images, got {r}")
        acc = np.int32 if n * n * 3 * 255 * 255 < 2**31 else np.int64
        divisor, dtype = np.float32(n), np.uint8
    else:
        acc, divisor, dtype = np.float64, np.float64(n), _working(a.dtype)
    h, w, c = a.shape
    if c == 4:
        src = np.ascontiguousarray(a, dtype)
    else:  # the kernel reads four channels: RGB gets a zero alpha
        src = np.zeros((h, w, 4), dtype)
        src[..., :3] = a
    keep_mask = np.zeros((h, w), np.bool_) if keep is None else _keep_mask(keep, a.shape)
    if out is None:
        out = np.empty(src.shape, dtype)
    else:
        _check_out(out, a, c == 4 and dtype == a.dtype and not np.shares_memory(out, a))
    tasks = max(min(get_num_threads(), h), 1)
    if dtype == np.uint8:  # one pixel a uint32 word
        _kuwahara_rows(src.view(np.uint32)[..., 0], r, keep_mask, np.zeros(1, acc), divisor,
                       tasks, out.view(np.uint32)[..., 0])  # fmt: skip
    else:
        _kuwahara_rows(src, r, keep_mask, np.zeros(1, acc), divisor, tasks, out)
    return _like(out[..., :c] if c == 3 else out, a.dtype)


def vary_saturation(
    image: np.ndarray, factor: float, keep: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:  # fmt: skip
    """HSV saturation times ``factor`` (0 grey, 1 unchanged, in [0, 1]), hue and value kept;
    pixels where ``keep`` (bool (H, W)) is True keep their value. ``out`` (for an image of
    uint8, float32 or float64: an array like it, C-contiguous; ``image`` itself works, each
    pixel is read before it is written) is filled and returned instead of a new array."""
    a = _colour(image, "saturation variation")
    if not 0.0 <= factor <= 1.0:
        raise ValueError(f"the saturation factor must be in [0, 1], got {factor}")
    if out is None:
        out = np.empty(a.shape, _working(a.dtype))
    else:
        _check_out(out, a, a.dtype.type in _NATIVE)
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
