"""The default derivative scale σ of the line extractor, chosen from the scan's noise level.

Curvature is a second derivative divided by a first one; on a raw scan the noise in it swamps
the shape unless the derivatives are measured at a scale σ wide enough for the scan's noise
(suggestive contours on a 0.78-mm chest CT at σ = 0.78 mm are a field of short loops around noise;
at 1.5 mm half of them go and a view costs a quarter less). The rule:

1. **noise** s (data units): the robust standard deviation of the 27-tap high-pass
   r = f ⋆ (d₂ ⊗ d₂ ⊗ d₂), d₂ = (1, 0, −2, 0, 1) (taps :data:`DILATION` voxels apart), on a
   fixed lattice of voxels (about :data:`SAMPLES` of them, the same for every run). The filter
   annihilates every polynomial of degree < 2 in one of the variables (all quadratics and most
   cubics), so the smooth shape of the data (an analytic distance field, a blurred organ) leaves
   almost nothing, and uncorrelated noise of standard deviation s leaves s·√216. Its taps are
   two voxels apart because reconstruction kernels correlate CT noise over about a voxel, which
   the derivatives at σ ≈ 2 voxels see and an immediate-neighbour filter misses (chest CT: 4 HU
   with neighbouring taps, 8.8 HU two apart, 8.9 HU three apart). Homogeneous regions only:
   samples on plateaus (all 27 taps equal, e.g. the padding outside a CT's field of view) are
   left out, and of the others only those whose gradient is at most their median (edges
   excluded); s = 1.4826 · median |r| / √216 (for Gaussian noise 1.4826 · median |x| is its σ).
2. **contrast** g (data units per voxel): the median of |f(b) − f(a)| over the grid edges (a, b)
   the isosurface crosses: how steeply the data cross the isovalue.
3. **σ**: at derivative scale σ (voxels of the finest spacing) white noise of unit variance
   leaves E(σ) = ‖(1, −2, 1) ⋆ G_σ‖ · ‖G_σ‖² in a second difference (G_σ: the sampled Gaussian the
   derivative pass uses, :func:`.derivatives.gaussian_weights`), so that the curvature noise,
   relative to the voxel, is about (s / g) · E(σ). σ is the smallest multiple of
   :data:`STEP` voxels from 1 to :data:`MAX_VOXELS` at which that is at most :data:`TARGET`.

A noise-free shape (s = 0) keeps σ = one voxel of the finest spacing, the default before this
rule. TARGET is calibrated on the full-size chest CT (LIDC, 0.78 mm, 220 HU: s = 8.8 HU, g = 282 HU
per voxel), where it gives about 1.5 mm (two voxels), the scale at which half of its suggestive
polylines (loops around noise) went and a view cost a quarter less. Other scans (measured):
abdomen CT 3 mm 2.3 voxels, MR head 2.5 (the cap: s/g = 0.3), aneurism 1.8, engine 1.3.
The user's σ (API ``sigma=``, ``fcvr lines --sigma``) overrides it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..jit import kernel
from .derivatives import gaussian_weights

__all__ = ["NoiseScale", "noise_scale", "noise_level", "edge_contrast", "noise_gain", "TARGET"]

#: the high-pass's taps are this many voxels apart (see the module docstring)
DILATION = 2
#: about this many voxels are sampled for the noise level
SAMPLES = 1 << 20
#: curvature noise (relative to the voxel) the chosen σ must not exceed
TARGET = 4.0e-4
#: σ is chosen on this grid of voxels (of the finest spacing) ...
STEP = 0.05
#: ... from 1 up to this many voxels (beyond it the smoothing erases real anatomy)
MAX_VOXELS = 2.5
#: white noise of unit variance leaves √216 in the 27-point high-pass
HIGH_PASS_GAIN = math.sqrt(216.0)
#: median |x| of a unit Gaussian is 1 / 1.4826
MAD_TO_STD = 1.4826


@dataclasses.dataclass(frozen=True)
class NoiseScale:
    """The default derivative scale and what it was chosen from.

    Attributes
    ----------
    sigma : float
        Derivative scale (mm).
    noise : float
        Noise standard deviation (data units).
    contrast : float
        Median data step across the isosurface's grid edges (data units per voxel).
    """

    sigma: float
    noise: float
    contrast: float


def _lattice(shape: tuple[int, ...], stride: int, k: int) -> tuple[int, int, int]:
    """Samples per axis (z, y, x) of the lattice :func:`_high_pass_samples` visits."""
    return tuple((n - 1 - 2 * k) // stride + 1 for n in shape)


@kernel
def _high_pass_samples(array, stride, k, cz, cy, cx, r, grad, flat):
    """27-point high-pass ``r``, summed |central differences| ``grad`` and plateau flag
    ``flat`` at the voxels (k + stride·i, k + stride·j, k + stride·l) (array order z, y, x;
    ``cz`` × ``cy`` × ``cx`` of them)."""
    d2 = (1.0, -2.0, 1.0)
    q = 0
    for iz in range(cz):
        z = k + iz * stride
        for iy in range(cy):
            y = k + iy * stride
            for ix in range(cx):
                x = k + ix * stride
                first = np.float64(array[z, y, x])
                acc = 0.0
                same = True
                for a in range(3):
                    for b in range(3):
                        wab = d2[a] * d2[b]
                        for c in range(3):
                            value = np.float64(
                                array[z + k * (a - 1), y + k * (b - 1), x + k * (c - 1)]
                            )
                            same = same and value == first
                            acc += wab * d2[c] * value
                r[q] = acc
                grad[q] = (
                    abs(np.float64(array[z + 1, y, x]) - np.float64(array[z - 1, y, x]))
                    + abs(np.float64(array[z, y + 1, x]) - np.float64(array[z, y - 1, x]))
                    + abs(np.float64(array[z, y, x + 1]) - np.float64(array[z, y, x - 1]))
                )
                flat[q] = same
                q += 1


def noise_level(array: np.ndarray) -> float:
    """Robust standard deviation (data units) of the white noise in ``array`` (z, y, x, at least
    3 samples along every axis; finite): see the module docstring, step 1. 0 when no sample
    lies in a region that is neither flat nor an edge, or the volume is thinner than the
    high-pass (2·DILATION + 1 samples)."""
    if min(array.shape) < 2 * DILATION + 1:
        return 0.0
    n = array.size
    stride = max(1, math.ceil((n / SAMPLES) ** (1 / 3)))
    lattice = _lattice(array.shape, stride, DILATION)
    count = math.prod(lattice)
    r, grad, flat = np.empty(count), np.empty(count), np.empty(count, np.bool_)
    _high_pass_samples(array, stride, DILATION, *lattice, r, grad, flat)
    keep = ~flat
    if not keep.any():
        return 0.0
    r, grad = r[keep], grad[keep]
    calm = np.abs(r[grad <= np.median(grad)])
    return float(MAD_TO_STD * np.median(calm) / HIGH_PASS_GAIN)


@kernel
def _edge_steps(array, a, b, stride, out):
    """|f(b) − f(a)| for every ``stride``-th grid edge (a, b: voxel (i, j, k) per vertex) into
    ``out``."""
    for q in range(len(out)):
        v = q * stride
        fa = np.float64(array[a[v, 2], a[v, 1], a[v, 0]])
        fb = np.float64(array[b[v, 2], b[v, 1], b[v, 0]])
        out[q] = abs(fb - fa)


def edge_contrast(array: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Median |f(b) − f(a)| (data units per voxel) over the isosurface's grid edges (a, b) (at
    most :data:`SAMPLES` of them, evenly spread)."""
    if len(a) == 0:
        return 0.0
    stride = max(1, len(a) // SAMPLES)
    steps = np.empty(-(-len(a) // stride))
    _edge_steps(array, a, b, stride, steps)
    return float(np.median(steps))


def noise_gain(sigma_voxels: float) -> float:
    """E(σ): the standard deviation unit white noise leaves in a second difference along one
    axis taken after the Gaussian of ``sigma_voxels`` along all three (the derivative pass's)."""
    g = gaussian_weights(sigma_voxels).astype(np.float64)
    d2 = np.convolve(g, [1.0, -2.0, 1.0])
    return float(np.linalg.norm(d2) * np.dot(g, g))


def _sigma_voxels(ratio: float) -> float:
    steps = int(round((MAX_VOXELS - 1.0) / STEP))
    for i in range(steps + 1):
        s = 1.0 + i * STEP
        if ratio * noise_gain(s) <= TARGET:
            return s
    return MAX_VOXELS


def noise_scale(noise: float, contrast: float, spacing) -> NoiseScale:
    """The default derivative scale (mm) for a scan of ``noise`` (:func:`noise_level`) whose
    isosurface has ``contrast`` (:func:`edge_contrast`), with voxel ``spacing`` (see the module
    docstring)."""
    finest = float(min(spacing))
    if noise <= 0 or contrast <= 0:
        return NoiseScale(finest, noise, contrast)
    return NoiseScale(finest * _sigma_voxels(noise / contrast), noise, contrast)
