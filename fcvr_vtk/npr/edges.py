"""Image-space edge detectors of thesis §3.2.2, as array functions (H, W) -> (H, W).

Inputs are grey images (float, any range; :func:`luminance` turns an RGB(A) layer into one);
thresholds are in the units of the quantity they threshold, for an image in [0, 1].

- :func:`sobel_magnitude` — ``sqrt(Sx² + Sy²)`` with the thesis's kernels (Eq 3.2); edge
  pixels: magnitude above ``threshold`` (§3.2.2.2). ``skimage.filters.sobel`` returns the same
  magnitude divided by ``4·√2`` (its kernels are normalised and it averages the two squares).
- :func:`difference_of_gaussians` — ``G_σ − G_{1.6σ}`` (Marr–Hildreth's 1 : 1.6); edge pixels:
  ``|DoG|`` at or above ``threshold`` (§3.2.2.1, Listing B.1).
- :func:`canny` — Gaussian blur, Sobel gradient, non-maximum suppression interpolated along
  the gradient and hysteresis (8-connected tracing from the pixels at or above
  ``high_threshold`` through those at or above ``low_threshold``); ``hysteresis=False`` is the
  thesis's GPU version, which kept every suppressed maximum at or above ``high_threshold``.
  Same steps and units as ``skimage.feature.canny`` (unnormalised Sobel of the blurred image).

Borders: the blur repeats edge pixels (Canny: renormalises, as scikit-image does); the Sobel
stencil repeats them too; Canny leaves the outermost pixel ring edge-free, as scikit-image does.
"""

from __future__ import annotations

import math

import numpy as np

from .blur import blur_difference, gaussian
from ..jit import kernel, parallel_kernel, prange

__all__ = [
    "luminance",
    "sobel_magnitude",
    "sobel_edges",
    "difference_of_gaussians",
    "dog_edges",
    "canny",
    "MARR_HILDRETH_RATIO",
]

#: the ratio of the two standard deviations of the difference of Gaussians (Marr & Hildreth)
MARR_HILDRETH_RATIO = 1.6

_LUMA = np.array([0.299, 0.587, 0.114], np.float32)


def luminance(image: np.ndarray) -> np.ndarray:
    """A grey float32 (H, W) image in [0, 1] from grey, RGB or RGBA (uint8 or float in [0, 1]).

    RGB(A) is weighted by Rec. 601 luma (the thesis's 0.3, 0.59, 0.11); colours are taken as
    stored (the renderer's layers are premultiplied: the background counts as black).
    """
    a = np.asarray(image)
    scale = np.float32(1 / 255) if a.dtype == np.uint8 else np.float32(1)
    if a.ndim == 2:
        return a.astype(np.float32) * scale
    if a.ndim != 3 or a.shape[2] not in (1, 3, 4):
        raise ValueError(f"an image must be (H, W), (H, W, 3) or (H, W, 4), got {a.shape}")
    if a.shape[2] == 1:
        return a[..., 0].astype(np.float32) * scale
    out = np.empty(a.shape[:2], np.float32)
    _luma(a, _luma_weights(a), out)
    return out


def _luma_weights(colour: np.ndarray) -> np.ndarray:
    """The float32 weights of R, G, B in :func:`luminance` of ``colour``'s dtype."""
    return _LUMA * (np.float32(1 / 255) if colour.dtype == np.uint8 else np.float32(1))


@parallel_kernel
def _luma(rgb, weights, out):
    h, w = out.shape
    for y in prange(h):
        for x in range(w):
            out[y, x] = (
                weights[0] * np.float32(rgb[y, x, 0])
                + weights[1] * np.float32(rgb[y, x, 1])
                + weights[2] * np.float32(rgb[y, x, 2])
            )


@parallel_kernel
def _sobel(img, gy, gx, mag):
    """Eq 3.2's gradient (edge pixels repeated) and its magnitude, in one pass."""
    h, w = img.shape
    for y in prange(h):
        y0 = max(y - 1, 0)
        y1 = min(y + 1, h - 1)
        for x in range(w):
            x0 = max(x - 1, 0)
            x1 = min(x + 1, w - 1)
            gx[y, x] = (img[y0, x1] + 2.0 * img[y, x1] + img[y1, x1]) - (
                img[y0, x0] + 2.0 * img[y, x0] + img[y1, x0]
            )
            gy[y, x] = (img[y1, x0] + 2.0 * img[y1, x] + img[y1, x1]) - (
                img[y0, x0] + 2.0 * img[y0, x] + img[y0, x1]
            )
            mag[y, x] = math.hypot(gx[y, x], gy[y, x])


def _gradient(img: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The Sobel gradient's y and x components and its magnitude (float32 (H, W) each)."""
    src = np.ascontiguousarray(img, dtype=np.float32)
    gy = np.empty_like(src)
    gx = np.empty_like(src)
    mag = np.empty_like(src)
    _sobel(src, gy, gx, mag)
    return gy, gx, mag


def sobel_magnitude(image: np.ndarray) -> np.ndarray:
    """``sqrt(Sx² + Sy²)`` of a grey image (float32 (H, W)); Eq 3.2's kernels, edge pixels
    repeated past the border."""
    return _gradient(image)[2]


def sobel_edges(image: np.ndarray, threshold: float = 0.5) -> np.ndarray:
    """Edge pixels (bool (H, W)): Sobel magnitude above ``threshold``."""
    return sobel_magnitude(image) > threshold


def difference_of_gaussians(
    image: np.ndarray, sigma: float = 1.0, ratio: float = MARR_HILDRETH_RATIO
) -> np.ndarray:
    """``G_σ(image) − G_{ratio·σ}(image)`` (float32 (H, W)), edge pixels repeated."""
    return blur_difference(image, sigma, ratio * sigma)


def dog_edges(
    image: np.ndarray,
    sigma: float = 1.0,
    threshold: float = 0.01,
    ratio: float = MARR_HILDRETH_RATIO,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Edge pixels (bool (H, W)): ``|G_σ − G_{ratio·σ}|`` at or above ``threshold``.

    ``image`` is grey (H, W), or an RGB(A) layer (H, W, 3 or 4): then its :func:`luminance`
    (the same float32 values) is computed as the blur reads each row, in the same kernel as
    both Gaussians and the threshold. ``out`` (bool (H, W)) is filled and returned if given.
    """
    a = np.asarray(image)
    if a.ndim == 3 and a.shape[2] in (3, 4):
        return blur_difference(a, sigma, ratio * sigma, threshold=threshold,
                               luma=_luma_weights(a), out=out)  # fmt: skip
    if a.ndim != 2:
        raise ValueError(f"DoG edges need a grey (H, W) or an RGB(A) image, got {a.shape}")
    return blur_difference(a, sigma, ratio * sigma, threshold=threshold, out=out)


@parallel_kernel
def _suppress(gy, gx, mag, low, out):
    """Non-maximum suppression with linear interpolation of the two neighbours along the
    gradient (the four sectors of scikit-image's ``_nonmaximum_suppression_bilinear``)."""
    h, w = mag.shape
    for r in prange(h):
        for c in range(w):
            out[r, c] = 0.0
            if r == 0 or c == 0 or r == h - 1 or c == w - 1:
                continue
            m = mag[r, c]
            if m < low:
                continue
            di = gy[r, c]
            dj = gx[r, c]
            ai = abs(di)
            aj = abs(dj)
            up = di >= 0
            down = di <= 0
            right = dj >= 0
            left = dj <= 0
            if (up and right) or (down and left):
                if ai >= aj:
                    t = aj / ai if ai > 0 else 0.0
                    p = mag[r + 1, c] * (1 - t) + mag[r + 1, c + 1] * t
                    q = mag[r - 1, c] * (1 - t) + mag[r - 1, c - 1] * t
                else:
                    t = ai / aj
                    p = mag[r, c + 1] * (1 - t) + mag[r + 1, c + 1] * t
                    q = mag[r, c - 1] * (1 - t) + mag[r - 1, c - 1] * t
            else:
                if ai <= aj:
                    t = ai / aj if aj > 0 else 0.0
                    p = mag[r, c + 1] * (1 - t) + mag[r - 1, c + 1] * t
                    q = mag[r, c - 1] * (1 - t) + mag[r + 1, c - 1] * t
                else:
                    t = aj / ai
                    p = mag[r - 1, c] * (1 - t) + mag[r - 1, c + 1] * t
                    q = mag[r + 1, c] * (1 - t) + mag[r + 1, c - 1] * t
            if m >= p and m >= q:
                out[r, c] = m


@kernel
def _hysteresis(nms, high, out):
    """Mark the 8-connected components of ``nms > 0`` that hold a pixel ``>= high``."""
    h, w = nms.shape
    stack = np.empty(h * w, np.int64)
    for i in range(h * w):
        y0 = i // w
        x0 = i - y0 * w
        if out[y0, x0] or nms[y0, x0] < high or nms[y0, x0] <= 0:
            continue
        out[y0, x0] = True
        top = 0
        stack[0] = i
        while top >= 0:
            j = stack[top]
            top -= 1
            y = j // w
            x = j - y * w
            for dy in range(-1, 2):
                yy = y + dy
                if yy < 0 or yy >= h:
                    continue
                for dx in range(-1, 2):
                    xx = x + dx
                    if xx < 0 or xx >= w or out[yy, xx] or nms[yy, xx] <= 0:
                        continue
                    out[yy, xx] = True
                    top += 1
                    stack[top] = yy * w + xx


def canny(
    image: np.ndarray,
    sigma: float = 1.4,
    low_threshold: float = 0.1,
    high_threshold: float = 0.2,
    hysteresis: bool = True,
) -> np.ndarray:
    """Canny edges (bool (H, W)) of a grey image; see the module docstring for the steps."""
    if not 0 <= low_threshold <= high_threshold:
        raise ValueError(
            f"Canny needs 0 <= low_threshold <= high_threshold, got {low_threshold}, "
            f"{high_threshold}"
        )
    smooth = gaussian(image, sigma, border="renormalised")
    gy, gx, mag = _gradient(smooth)
    nms = np.empty_like(mag)
    _suppress(gy, gx, mag, np.float32(low_threshold), nms)
    if not hysteresis:
        return nms >= high_threshold
    out = np.zeros(mag.shape, np.bool_)
    _hysteresis(nms, np.float32(high_threshold), out)
    return out
