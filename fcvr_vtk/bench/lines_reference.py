"""A straightforward per-cell reference line extractor, for the ``lines`` benchmark only.

It follows Burns et al. (2005) literally and shares no code with :mod:`fcvr_vtk.lines`: derivatives
of the whole volume with ``numpy.gradient``, then a Python loop over every cell the isosurface
crosses; each cell is split into six tetrahedra (marching tetrahedra, not flying edges), each
tetrahedron's isosurface polygon gets n·v and κ_r at its corners by linear interpolation, and the
zero crossings give one segment per triangle: a segment soup, not chained. Suggestive segments
keep D_w κ_r > 0 (the triangle's own gradient of κ_r) and the same θ_c / t_d thresholds.
It is slow on purpose — the benchmark reports how much faster the app's extractor is and how
well the two agree.
"""

from __future__ import annotations

import math

import numpy as np

from ..camera import ViewGeometry
from ..volume import Volume

__all__ = ["reference_lines", "smoothed"]

#: the six tetrahedra of a cube sharing its main diagonal (corner 0 to corner 7); corner c has
#: offset (c & 1, c >> 1 & 1, c >> 2 & 1) in (i, j, k)
TETRAHEDRA = ((0, 1, 3, 7), (0, 3, 2, 7), (0, 2, 6, 7), (0, 6, 4, 7), (0, 4, 5, 7), (0, 5, 1, 7))


def smoothed(volume: Volume, sigma: float) -> np.ndarray:
    """The whole volume convolved with an isotropic Gaussian of ``sigma`` mm (scipy, cut at 3 σ,
    edges repeated): the derivative scale the extractor uses, computed independently of it."""
    from scipy.ndimage import gaussian_filter

    array = volume.array.astype(np.float64)
    if sigma <= 0:
        return array
    sigmas = [sigma / s for s in reversed(volume.spacing)]  # array axes are (k, j, i)
    return gaussian_filter(array, sigmas, truncate=3.0, mode="nearest")


def _field_derivatives(field: np.ndarray, volume: Volume):
    """World gradient (…, 3) and Hessian (…, 3, 3) at every voxel, array order (k, j, i)."""
    m = volume.direction @ np.diag(1.0 / np.asarray(volume.spacing))
    g_idx = np.stack(np.gradient(field.astype(np.float64))[::-1], axis=-1)  # d/di, d/dj, d/dk
    h_idx = np.empty(field.shape + (3, 3))
    for a in range(3):
        rows = np.gradient(g_idx[..., a])[::-1]
        for b in range(3):
            h_idx[..., a, b] = rows[b]
    h_idx = (h_idx + np.swapaxes(h_idx, -1, -2)) / 2
    return g_idx @ m.T, m @ h_idx @ m.T


def _segment(phi: np.ndarray):
    """The zero segment of φ (3 values) on a triangle: its two (i, j, t) ends, or None."""
    plus = phi >= 0
    if plus.all() or not plus.any():
        return None
    ends = []
    for i, j in ((0, 1), (1, 2), (2, 0)):
        if plus[i] != plus[j]:
            t = phi[i] / (phi[i] - phi[j])
            ends.append((i, j, t))
    return ends


def reference_lines(
    volume: Volume,
    field: np.ndarray,
    iso: float,
    view: ViewGeometry,
    min_angle_deg: float,
    min_strength: float,
) -> dict[str, np.ndarray]:
    """Segment soups ``{"contours": (m, 2, 3), "suggestive": (k, 2, 3)}`` in world mm.

    ``field`` is the array the derivatives are taken of (the volume, or its smoothed copy, so that
    the comparison measures the extraction and not the smoothing).
    """
    f = volume.array.astype(np.float64) - iso
    g, h = _field_derivatives(field, volume)
    above = f >= 0
    c = above[:-1, :-1, :-1]
    mixed = np.zeros(c.shape, bool)
    for dk in (0, 1):
        for dj in (0, 1):
            for di in (0, 1):
                corner = above[dk : dk + c.shape[0], dj : dj + c.shape[1], di : di + c.shape[2]]
                mixed |= corner != c
    eye = np.asarray(view.position, float)
    toward = -np.asarray(view.direction, float)
    sin_c = math.sin(math.radians(min_angle_deg))
    feature2 = float(np.linalg.norm(np.ptp(volume.corners, axis=0)) / 2) ** 2
    out: dict[str, list] = {"contours": [], "suggestive": []}
    offsets = np.array([(c & 1, (c >> 1) & 1, (c >> 2) & 1) for c in range(8)])
    for k, j, i in np.argwhere(mixed):
        ijk = offsets + (i, j, k)
        vals = f[ijk[:, 2], ijk[:, 1], ijk[:, 0]]
        grads = g[ijk[:, 2], ijk[:, 1], ijk[:, 0]]
        hess = h[ijk[:, 2], ijk[:, 1], ijk[:, 0]]
        world = volume.index_to_world(ijk)
        for tet in TETRAHEDRA:
            for tri in _tet_polygon(vals, tet):
                _triangle_lines(
                    tri,
                    world,
                    grads,
                    hess,
                    eye,
                    toward,
                    view.parallel,
                    sin_c,
                    min_strength,
                    feature2,
                    out,
                )
    return {k: np.asarray(v).reshape(-1, 2, 3) for k, v in out.items()}


def _tet_polygon(vals: np.ndarray, tet):
    """Isosurface triangles of one tetrahedron, each vertex as (corner a, corner b, t)."""
    inside = [c for c in tet if vals[c] >= 0]
    outside = [c for c in tet if vals[c] < 0]
    if not inside or not outside:
        return []
    cut = [(a, b, vals[a] / (vals[a] - vals[b])) for a in inside for b in outside]
    if len(cut) == 3:
        return [cut]
    return [[cut[0], cut[1], cut[3]], [cut[0], cut[3], cut[2]]]


def _triangle_lines(
    tri, world, grads, hess, eye, toward, parallel, sin_c, min_strength, feature2, out
):
    """Contour and suggestive segments of one isosurface triangle into ``out``."""
    pts, nv, kr, wh = [], [], [], []
    for a, b, t in tri:
        p = world[a] + t * (world[b] - world[a])
        grad = grads[a] + t * (grads[b] - grads[a])
        hs = hess[a] + t * (hess[b] - hess[a])
        norm = np.linalg.norm(grad)
        if norm == 0:
            return
        n = -grad / norm
        v = toward if parallel else (eye - p) / np.linalg.norm(eye - p)
        w = v - (n @ v) * n
        ww = w @ w
        pts.append(p)
        nv.append(n @ v)
        kr.append(-(w @ hs @ w) / (norm * ww) if ww > 1e-10 else 0.0)
        wh.append(w / math.sqrt(ww) if ww > 1e-10 else np.zeros(3))
    pts, nv, kr = np.array(pts), np.array(nv), np.array(kr)
    seg = _segment(nv)
    if seg:
        out["contours"].append([pts[i] + t * (pts[j] - pts[i]) for i, j, t in seg])
    seg = _segment(kr)
    if not seg:
        return
    normal = np.cross(pts[1] - pts[0], pts[2] - pts[0])
    area2 = np.linalg.norm(normal)
    if area2 == 0:
        return
    unit = normal / area2
    grad_kr = (
        sum(kr[q] * np.cross(unit, pts[(q + 2) % 3] - pts[(q + 1) % 3]) for q in range(3)) / area2
    )
    for i, j, t in seg:
        w_hat = wh[i] + t * (wh[j] - wh[i])
        strength = (grad_kr @ w_hat) * feature2
        if not (strength > 0 and strength >= min_strength and nv[i] + t * (nv[j] - nv[i]) >= sin_c):
            return
    out["suggestive"].append([pts[i] + t * (pts[j] - pts[i]) for i, j, t in seg])
