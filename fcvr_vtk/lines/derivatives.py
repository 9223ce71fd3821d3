"""Derivatives of the field at the isosurface's vertices and the geometry tensor, in world units.

Only the voxels at the ends of the grid edges the isosurface crosses are differentiated ("model only
what a scene needs", thesis §3.3): a 512×512×275 CT has 72 M voxels but its bone surface touches
about 2 M grid edges. Derivatives are central differences in index space (one-sided at the
volume's faces), mapped to world (LPS mm) with the spacing and the direction matrix, so that
curvature is in 1/mm whatever the voxel shape.

Second derivatives of raw scanner data are dominated by noise and quantisation; they are measured
at scale σ (an isotropic Gaussian of σ mm applied before differencing, as Kindlmann et al. 2003 do
with their reconstruction kernels). The volume is never smoothed whole: it is cut into columns of
``SLAB`` slices × ``COLUMN`` ² voxels, and each column that holds vertices smooths only the box
around its vertices' stencils (plus the kernel's reach), in float32, then differentiates there.
A bone surface in a chest CT touches about a third of such columns, and a column's box stays in
the core's cache through the three separable passes (a slab-wide box streamed each pass through
memory: 1.09 of 1.6 s CPU on that CT at σ 1.5 mm). A smoothed voxel's value is the same sum in
the same order whatever box it is computed in, so the result depends neither on the columns, nor
on the packets of columns the threads take, nor on the threads; memory is a few column boxes
instead of a float copy of the volume.

The geometry tensor follows thesis Eq 3.5–3.8 (after Kindlmann et al. 2003):

    n = −g/|g|,   P = I − n nᵀ,   S = −P H P / |g|,
    κ1,2 = (T ± √(2F² − T²)) / 2,   T = tr S,  F = ‖S‖_F,

with g the gradient and H the Hessian of f. The normal points out of the region above the
isovalue, so a blob of high values (bone in CT) has positive curvature: for any unit tangent t the
normal curvature is κ_n(t) = tᵀ S t = −tᵀ H t / |g|.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import inline, kernel
from .mesh import counting_order
from .parallel import map_ordered, packets

__all__ = [
    "SYM",
    "SLAB",
    "TRUNCATE",
    "world_matrix",
    "gaussian_weights",
    "vertex_edges",
    "vertex_geometry",
]

#: order of the 6 stored components of a symmetric 3x3 tensor
SYM = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
#: slices and (y, x) voxels of a column of the derivative pass (fixed: the output must not depend
#: on the threads)
SLAB = 24
COLUMN = 32
#: column packets handed to the threads: at most this many, of at least MIN_PACKET vertices
PACKETS = 16
MIN_PACKET = 1 << 14
#: Gaussian kernels are cut at this many σ
TRUNCATE = 3.0
#: voxels around a grid edge's ends that the derivative stencils read (the Hessian's diagonal is
#: taken one voxel inside at the volume's faces, hence 2)
STENCIL = 2


def world_matrix(spacing: tuple[float, float, float], direction: np.ndarray) -> np.ndarray:
    """M such that ∇_world f = M ∇_index f (M = D diag(1/spacing)); H_world = M H_index Mᵀ."""
    return np.asarray(direction, float) @ np.diag(1.0 / np.asarray(spacing, float))


def gaussian_weights(sigma_voxels: float) -> np.ndarray:
    """Normalised sampled Gaussian of ``sigma_voxels``, cut at :data:`TRUNCATE` σ ([1] for 0)."""
    if sigma_voxels <= 0:
        return np.ones(1, np.float32)
    radius = int(TRUNCATE * sigma_voxels + 0.5)
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    w = np.exp(-0.5 * (x / sigma_voxels) ** 2)
    return (w / w.sum()).astype(np.float32)


@kernel
def grid_edges(pts, out_a, out_b, out_t, dims):
    """Each vertex's grid edge: voxel a (i, j, k), voxel b and the fraction t from a to b.

    Flying edges puts a vertex on a grid edge: two coordinates are integers, the third is not.
    """
    for v in range(pts.shape[0]):
        best, axis = -1.0, 0
        for c in range(3):
            x = pts[v, c]
            frac = abs(x - round(x))
            if frac > best:
                best, axis = frac, c
        for c in range(3):
            r = int(round(pts[v, c]))
            out_a[v, c] = r
            out_b[v, c] = r
        lo = int(math.floor(pts[v, axis]))
        out_a[v, axis] = lo
        out_b[v, axis] = min(lo + 1, dims[axis] - 1)
        out_t[v] = pts[v, axis] - lo


@inline
def _taps(w, src, start, step, dst):
    """``dst[i] += w[o] · src[start + o · step + i]`` for the taps o in order (float32), four
    taps to a pass over ``dst``: one long contiguous loop, which LLVM vectorises, and each
    element loaded and stored once per four taps. Every element gets the same additions in
    the same order as with one pass per tap."""
    n, o = len(dst), 0
    while o + 4 <= len(w):
        w0, w1, w2, w3 = w[o], w[o + 1], w[o + 2], w[o + 3]
        at = start + o * step
        s0, s1 = src[at : at + n], src[at + step : at + step + n]
        s2, s3 = src[at + 2 * step : at + 2 * step + n], src[at + 3 * step : at + 3 * step + n]
        for i in range(n):
            dst[i] = dst[i] + w0 * s0[i] + w1 * s1[i] + w2 * s2[i] + w3 * s3[i]
        o += 4
    while o < len(w):
        wo, at = w[o], start + o * step
        s0 = src[at : at + n]
        for i in range(n):
            dst[i] += wo * s0[i]
        o += 1


@kernel
def _smooth_box(array, lo, reach, wx, wy, wz, out):
    """Separable Gaussian (weights per axis) of the volume ``array`` (z, y, x) into ``out``, the
    box whose voxel (0, 0, 0) is ``lo`` (i, j, k): x first, then y, then z, each a float32 sum in
    tap order; voxels beyond the volume's faces read as its border voxels ("nearest").

    ``out``'s rows are ``2 · reach[0]`` voxels wider than the box (only their first voxels are
    the box's): every pass then runs over whole planes of rows (the x and z passes over the
    whole box) as contiguous loops (vectorised; the padding's values are computed and never
    read), where per-row loops of a few dozen voxels ran scalar. Each voxel is still the same
    sum in the same order."""
    nz, ny, nx = array.shape
    oz, oy, width = out.shape
    rx, ry, rz = reach[0], reach[1], reach[2]
    tz, ty_ = oz + 2 * rz, oy + 2 * ry
    plane_in, plane_out = ty_ * width, oy * width
    # the voxels in float32, rows of ``width``, and 2 rx more at the end for the last row's taps
    src = np.zeros(tz * plane_in + 2 * rx, np.float32)
    x0 = lo[0] - rx
    inside = x0 >= 0 and x0 + width <= nx
    for z in range(tz):
        zz = min(max(lo[2] - rz + z, 0), nz - 1)
        for y in range(ty_):
            yy = min(max(lo[1] - ry + y, 0), ny - 1)
            row = src[(z * ty_ + y) * width : (z * ty_ + y + 1) * width]
            if inside:  # no clamping: a plain conversion loop
                seg = array[zz, yy, x0 : x0 + width]
                for x in range(width):
                    row[x] = np.float32(seg[x])
            else:
                for x in range(width):
                    row[x] = np.float32(array[zz, yy, min(max(x0 + x, 0), nx - 1)])
    tx = np.zeros(tz * plane_in, np.float32)
    _taps(wx, src, 0, 1, tx)
    ty = np.zeros(tz * plane_out, np.float32)
    for z in range(tz):
        _taps(wy, tx, z * plane_in, width, ty[z * plane_out : (z + 1) * plane_out])
    flat = out.reshape(oz * plane_out)
    flat[:] = 0.0
    _taps(wz, ty, 0, plane_out, flat)


@inline
def _at(s, lo, i, j, k):
    return np.float64(s[k - lo[2], j - lo[1], i - lo[0]])


@inline
def _derivatives(s, lo, dims, c, g, h):
    """Index-space gradient g (3) and Hessian h (6, order SYM) of the smoothed box ``s`` (whose
    voxel (0, 0, 0) is ``lo``) at voxel ``c``: central differences, one-sided at the volume's
    faces, where the second derivative is that of the neighbouring interior voxel."""
    i, j, k = c[0], c[1], c[2]
    pi, pj, pk = min(i + 1, dims[0] - 1) - i, min(j + 1, dims[1] - 1) - j, min(k + 1, dims[2] - 1) - k
    mi, mj, mk = i - max(i - 1, 0), j - max(j - 1, 0), k - max(k - 1, 0)
    g[0] = (_at(s, lo, i + pi, j, k) - _at(s, lo, i - mi, j, k)) / (pi + mi)
    g[1] = (_at(s, lo, i, j + pj, k) - _at(s, lo, i, j - mj, k)) / (pj + mj)
    g[2] = (_at(s, lo, i, j, k + pk) - _at(s, lo, i, j, k - mk)) / (pk + mk)
    si = min(max(i, 1), dims[0] - 2)
    sj = min(max(j, 1), dims[1] - 2)
    sk = min(max(k, 1), dims[2] - 2)
    h[0] = _at(s, lo, si + 1, j, k) - 2.0 * _at(s, lo, si, j, k) + _at(s, lo, si - 1, j, k)
    h[1] = _at(s, lo, i, sj + 1, k) - 2.0 * _at(s, lo, i, sj, k) + _at(s, lo, i, sj - 1, k)
    h[2] = _at(s, lo, i, j, sk + 1) - 2.0 * _at(s, lo, i, j, sk) + _at(s, lo, i, j, sk - 1)
    h[3] = (
        _at(s, lo, i + pi, j + pj, k)
        - _at(s, lo, i + pi, j - mj, k)
        - _at(s, lo, i - mi, j + pj, k)
        + _at(s, lo, i - mi, j - mj, k)
    ) / ((pi + mi) * (pj + mj))
    h[4] = (
        _at(s, lo, i + pi, j, k + pk)
        - _at(s, lo, i + pi, j, k - mk)
        - _at(s, lo, i - mi, j, k + pk)
        + _at(s, lo, i - mi, j, k - mk)
    ) / ((pi + mi) * (pk + mk))
    h[5] = (
        _at(s, lo, i, j + pj, k + pk)
        - _at(s, lo, i, j + pj, k - mk)
        - _at(s, lo, i, j - mj, k + pk)
        + _at(s, lo, i, j - mj, k - mk)
    ) / ((pj + mj) * (pk + mk))


@kernel
def _voxels_of(ids, a, b, slot, lo, hi, ends, voxels):
    """Number the distinct voxels at the ends of the grid edges of the vertices ``ids`` that
    have a row (``slot`` ≥ 0), in order of first use, within the box ``lo``…``hi``: the voxel
    of number w is ``voxels[w]`` (i, j, k), and vertex ``ids[q]``'s voxels a and b are
    numbers ``ends[q]``. Returns how many there are. (Neighbouring vertices share voxels:
    on the chest CT 2.2 M distinct voxels serve 3.9 M ends.)"""
    bx, by = hi[0] - lo[0] + 1, hi[1] - lo[1] + 1
    number = np.full((hi[2] - lo[2] + 1) * by * bx, -1, np.int32)
    count = 0
    for q in range(len(ids)):
        u = ids[q]
        if slot[u] < 0:
            continue
        for e in range(2):
            c = a[u] if e == 0 else b[u]
            at = ((c[2] - lo[2]) * by + c[1] - lo[1]) * bx + c[0] - lo[0]
            if number[at] < 0:
                number[at] = count
                for k in range(3):
                    voxels[count, k] = c[k]
                count += 1
            ends[q, e] = number[at]
    return count


@kernel
def _voxel_derivatives(s, lo, dims, voxels, count, out):
    """:func:`_derivatives` of the smoothed box ``s`` at the voxels ``voxels[:count]``: the
    gradient in ``out[w, :3]``, the Hessian in ``out[w, 3:]``."""
    for w in range(count):
        _derivatives(s, lo, dims, voxels[w], out[w, :3], out[w, 3:])


@kernel
def _slab_geometry(ids, ends, d, t, slot, m, min_gradient, normals, shape, k1, k2, gmag, ok):
    """Normal, geometry tensor, κ1 ≥ κ2, |∇f| and validity at the vertices ``ids`` of one slab
    from the derivatives ``d`` (:func:`_voxel_derivatives`) at their grid edges' voxels
    (numbers ``ends``, :func:`_voxels_of`), into the rows ``slot[u]`` of the outputs for vertex
    u (none where it is −1); ``m`` maps index-space derivatives to world (mm)."""
    gi, hi = np.empty(3), np.empty(6)
    hm = np.empty((3, 3))
    hw = np.empty((3, 3))
    g = np.empty(3)
    n = np.empty(3)
    hn = np.empty(3)
    diagonal = True
    for r in range(3):
        for c in range(3):
            diagonal = diagonal and (r == c or m[r, c] == 0)
    for q in range(len(ids)):
        u = ids[q]
        v = slot[u]
        if v < 0:
            continue
        da, db = d[ends[q, 0]], d[ends[q, 1]]
        tv = t[u]
        for c in range(3):
            gi[c] = da[c] + tv * (db[c] - da[c])
        for c in range(6):
            hi[c] = da[3 + c] + tv * (db[3 + c] - da[3 + c])
        for r in range(3):
            g[r] = m[r, 0] * gi[0] + m[r, 1] * gi[1] + m[r, 2] * gi[2]
        hm[0, 0], hm[1, 1], hm[2, 2] = hi[0], hi[1], hi[2]
        hm[0, 1] = hm[1, 0] = hi[3]
        hm[0, 2] = hm[2, 0] = hi[4]
        hm[1, 2] = hm[2, 1] = hi[5]
        if diagonal:  # axis-aligned grids (most scans): H_world[r, c] = m_r m_c H[r, c]
            for r in range(3):
                for c in range(3):
                    hw[r, c] = m[r, r] * m[c, c] * hm[r, c]
        else:
            for r in range(3):
                for c in range(3):
                    acc = 0.0
                    for p in range(3):
                        for q2 in range(3):
                            acc += m[r, p] * hm[p, q2] * m[c, q2]
                    hw[r, c] = acc
        mag = math.sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
        finite = math.isfinite(mag)
        for r in range(3):
            for c in range(3):
                finite = finite and math.isfinite(hw[r, c])
        if not (finite and mag > min_gradient):
            ok[v] = False
            for c in range(3):
                normals[v, c] = 0.0
            for c in range(6):
                shape[v, c] = 0.0
            k1[v] = k2[v] = gmag[v] = 0.0
            continue
        ok[v] = True
        for c in range(3):
            n[c] = -g[c] / mag
        for r in range(3):
            hn[r] = hw[r, 0] * n[0] + hw[r, 1] * n[1] + hw[r, 2] * n[2]
        nhn = n[0] * hn[0] + n[1] * hn[1] + n[2] * hn[2]
        # S = −P H P / |g|, P H P = H − n (Hn)ᵀ − (Hn) nᵀ + (nᵀHn) n nᵀ, rounded to float32
        for col in range(6):
            r = col if col < 3 else (0 if col < 5 else 1)
            c = col if col < 3 else (1 if col == 3 else 2)
            php = hw[r, c] - n[r] * hn[c] - hn[r] * n[c] + nhn * n[r] * n[c]
            shape[v, col] = np.float32(-php / mag)
        sv = shape[v]
        tr = np.float64(sv[0]) + np.float64(sv[1]) + np.float64(sv[2])
        f2 = 0.0
        for c in range(3):
            f2 += np.float64(sv[c]) ** 2
        for c in range(3, 6):
            f2 += 2.0 * np.float64(sv[c]) ** 2
        root = math.sqrt(max(2.0 * f2 - tr * tr, 0.0))
        k1[v] = (tr + root) / 2.0
        k2[v] = (tr - root) / 2.0
        for c in range(3):
            normals[v, c] = n[c]
        gmag[v] = mag


@kernel
def _columns_geometry(
    array, order, start, first, last, a, b, t, slot, reach, wx, wy, wz, m, min_gradient,
    normals, shape, k1, k2, gmag, ok,
):
    """:func:`_slab_geometry` of the columns ``first``…``last − 1``: column c's vertices are
    ``order[start[c]:start[c + 1]]``; each column smooths the box around their stencils."""
    nz, ny, nx = array.shape
    dims = np.array([nx, ny, nz], np.int64)
    lo = np.empty(3, np.int64)
    hi = np.empty(3, np.int64)
    for c in range(first, last):
        if start[c + 1] == start[c]:
            continue
        ids = order[start[c] : start[c + 1]]
        for k in range(3):
            lo[k], hi[k] = 1 << 40, -1
        for q in range(len(ids)):
            v = ids[q]
            for k in range(3):
                lo[k] = min(lo[k], a[v, k], b[v, k])
                hi[k] = max(hi[k], a[v, k], b[v, k])
        for k in range(3):
            lo[k] = max(lo[k] - STENCIL, 0)
            hi[k] = min(hi[k] + STENCIL, dims[k] - 1)
        width = hi[0] - lo[0] + 1 + 2 * reach[0]  # (rows padded: see _smooth_box)
        box = np.empty((hi[2] - lo[2] + 1, hi[1] - lo[1] + 1, width), np.float32)
        _smooth_box(array, lo, reach, wx, wy, wz, box)
        ends = np.empty((len(ids), 2), np.int32)
        voxels = np.empty((2 * len(ids), 3), np.int32)
        count = _voxels_of(ids, a, b, slot, lo, hi, ends, voxels)
        deriv = np.empty((count, 9))
        _voxel_derivatives(box, lo, dims, voxels, count, deriv)
        _slab_geometry(ids, ends, deriv, t, slot, m, min_gradient, normals, shape, k1, k2, gmag, ok)


@kernel
def _column_keys(a, ny, nx, out):
    """The column (slab, then y, then x block) of each vertex's voxel a, into ``out``."""
    cy, cx = -(-ny // COLUMN), -(-nx // COLUMN)
    for v in range(a.shape[0]):
        out[v] = ((a[v, 2] // SLAB) * cy + a[v, 1] // COLUMN) * cx + a[v, 0] // COLUMN


def vertex_edges(pts: np.ndarray, dims) -> tuple[tuple, list]:
    """The grid edge of each vertex ``pts`` (index coordinates): voxels a, b (N, 3) (i, j, k)
    and the fraction t (N,) from a to b (see :func:`grid_edges`), not filled yet, and the
    packets (callables) that fill them, for the caller's thread pool."""
    n = len(pts)
    a = np.empty((n, 3), np.int32)
    b = np.empty((n, 3), np.int32)
    t = np.empty(n, np.float64)
    dims = np.asarray(dims, np.int64)
    parts = max(1, min(PACKETS, n // MIN_PACKET))
    cuts = [round(p * n / parts) for p in range(parts + 1)]

    def packet(lo: int, hi: int):
        return lambda: grid_edges(pts[lo:hi], a[lo:hi], b[lo:hi], t[lo:hi], dims)

    return (a, b, t), [packet(lo, hi) for lo, hi in zip(cuts[:-1], cuts[1:]) if hi > lo]


def vertex_geometry(
    array, spacing, direction, edges, slot, count: int, sigma: float, min_gradient: float,
    threads: int,
):
    """Normals (M, 3), geometry tensors (M, 6), κ1, κ2, |∇f| (float32) and validity (bool) at
    the vertices on the grid ``edges`` (a, b, t of :func:`vertex_edges`) of a volume ``array``
    (z, y, x), the values of vertex u in row ``slot[u]`` of ``count`` rows (none where it is
    −1): the surface's own numbering, so that no pass gathers them into it afterwards.

    ``sigma`` is the derivative scale in mm (0: raw central differences); packets of columns
    run on ``threads`` threads. Non-finite voxels within a stencil's reach make the vertex
    invalid.
    """
    nz, ny, nx = array.shape
    a, b, t = edges
    n = len(t)
    weights = [gaussian_weights(sigma / s if sigma > 0 else 0.0) for s in spacing]
    reach = np.array([(len(w) - 1) // 2 for w in weights], np.int64)
    columns = -(-nz // SLAB) * -(-ny // COLUMN) * -(-nx // COLUMN)
    keys = np.empty(n, np.int64)
    map_ordered(
        lambda p: _column_keys(a[p[0] : p[1]], ny, nx, keys[p[0] : p[1]]),
        packets(n, threads),
        threads,
    )
    order, start = counting_order(keys, columns, threads)
    del keys
    m = world_matrix(spacing, direction)
    normals = np.empty((count, 3), np.float32)
    shape = np.empty((count, 6), np.float32)
    k1, k2, gmag = (np.empty(count, np.float32) for _ in range(3))
    ok = np.empty(count, np.bool_)
    # packets of whole columns with about equal numbers of vertices
    parts = max(1, min(PACKETS, n // MIN_PACKET))
    cuts = np.searchsorted(start, [round(p * n / parts) for p in range(parts + 1)])
    cuts[0], cuts[-1] = 0, columns
    column_packets = [(int(p), int(q)) for p, q in zip(cuts[:-1], cuts[1:]) if q > p]

    def run(packet: tuple[int, int]) -> None:
        _columns_geometry(
            array, order, start, packet[0], packet[1], a, b, t, slot, reach, *weights, m,
            min_gradient, normals, shape, k1, k2, gmag, ok,
        )

    map_ordered(run, column_packets, threads)
    return normals, shape, k1, k2, gmag, ok
