"""An Itti–Koch–Niebur (1998) saliency map from scikit-image pyramids (thesis §3.4.1).

Intensity, red–green / blue–yellow opponency and four Gabor orientations, each as
centre–surround differences across a Gaussian pyramid (centres at levels 2–4, surrounds 3 and
4 levels coarser), normalised with Itti's N(·) (scaled to [0, 1], then weighted by
(1 − mean of the other local maxima)²), summed per feature into conspicuity maps at level 4 and
averaged. Used by the ``npr`` benchmark to measure how much of an image's saliency falls on the
focus.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage
from skimage.filters import gabor_kernel
from skimage.transform import pyramid_gaussian, resize

__all__ = ["saliency_map", "focus_share"]

CENTRES = (2, 3, 4)
DELTAS = (3, 4)
ORIENTATIONS = (0.0, np.pi / 4, np.pi / 2, 3 * np.pi / 4)


def _pyramid(channel: np.ndarray) -> list[np.ndarray]:
    return list(pyramid_gaussian(channel, max_layer=8, downscale=2, channel_axis=None))


def _normalise(m: np.ndarray) -> np.ndarray:
    """Itti's N(·): a map with one strong peak is promoted, one with many similar peaks damped."""
    lo, hi = float(m.min()), float(m.max())
    if hi - lo <= 1e-12:
        return np.zeros_like(m)
    m = (m - lo) / (hi - lo)
    peaks = m[(m == ndimage.maximum_filter(m, size=3)) & (m > 0.1)]
    others = peaks[peaks < 1.0]
    mean = float(others.mean()) if others.size else 0.0
    return m * (1.0 - mean) ** 2


def _centre_surround(pyr: list[np.ndarray], shape: tuple[int, int]) -> np.ndarray:
    out = np.zeros(shape)
    for c in CENTRES:
        for d in DELTAS:
            s = c + d
            if s >= len(pyr) or min(pyr[s].shape) < 1:
                continue
            surround = resize(pyr[s], pyr[c].shape, order=1, mode="edge")
            out += resize(_normalise(np.abs(pyr[c] - surround)), shape, order=1, mode="edge")
    return out


def saliency_map(rgb: np.ndarray) -> np.ndarray:
    """Saliency (float (H, W), sums to 1) of an RGB image (uint8 or float in [0, 1])."""
    img = np.asarray(rgb, np.float64)
    if img.max() > 1.0:
        img = img / 255.0
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    intensity = (r + g + b) / 3.0
    # colour is only defined where there is light (Itti: below a tenth of the maximum, none)
    scale = np.where(intensity > 0.1 * intensity.max(), 1.0 / np.maximum(intensity, 1e-9), 0.0)
    rr, gg, bb = r * scale, g * scale, b * scale
    red = rr - (gg + bb) / 2
    green = gg - (rr + bb) / 2
    blue = bb - (rr + gg) / 2
    yellow = (rr + gg) / 2 - np.abs(rr - gg) / 2 - bb
    shape = _pyramid(intensity)[4].shape
    conspicuity_i = _centre_surround(_pyramid(intensity), shape)
    conspicuity_c = _centre_surround(_pyramid(red - green), shape) + _centre_surround(
        _pyramid(blue - yellow), shape
    )
    conspicuity_o = np.zeros(shape)
    levels = _pyramid(intensity)
    for theta in ORIENTATIONS:
        kernel = np.real(gabor_kernel(0.25, theta=theta, sigma_x=2.0, sigma_y=2.0))
        oriented = [np.abs(ndimage.convolve(level, kernel, mode="nearest")) for level in levels]
        conspicuity_o += _normalise(_centre_surround(oriented, shape))
    total = (
        _normalise(conspicuity_i) + _normalise(conspicuity_c) + _normalise(conspicuity_o)
    ) / 3.0
    full = np.maximum(resize(total, intensity.shape, order=1, mode="edge"), 0.0)
    s = full.sum()
    return full / s if s > 0 else full


def focus_share(rgb: np.ndarray, focus_mask: np.ndarray) -> float:
    """The fraction of the image's saliency that lies on ``focus_mask``."""
    return float(saliency_map(rgb)[focus_mask].sum())
