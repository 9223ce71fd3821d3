"""Compiled per-view kernels: zero crossings of n·v and κ_r on the isosurface's triangles.

The contour generator is the zero set of φ = n·v, the suggestive contour generator that of
φ = κ_r (DeCarlo et al. 2003, §3). Burns et al. (2005) interpolate these functions linearly over
the isosurface inside each cell; with φ known at the isosurface's vertices, linear interpolation
along the mesh edges gives the crossing points, and each triangle whose vertices do not all share
a sign holds one segment between two of them.

A view evaluates n·v and κ_r once at each vertex of the face clusters (tiles) it visits —
never for the whole surface — so it costs what the clusters it visits cost (the face-cluster
hierarchy, :func:`.view.cluster_visibility`, decides which). :func:`tile_segments` walks the
visited tiles once: it evaluates their vertices (each vertex once, with the tile that owns it
or, when that one is skipped, with the tiles that use it), and only a tile whose vertices do not
all share a sign reads its faces' signs, for both kinds at once.

A crossing point is identified by its mesh edge, so the two triangles sharing an edge produce the
same node and chaining is exact. Segments are oriented with φ ≥ 0 on their left (triangles are
consistently oriented): a segment starts on the edge where the triangle's boundary goes from φ ≥ 0
to φ < 0 and ends where it goes back. Every kernel works face by face or node by node, so its
output over a run of faces is the concatenation of its outputs over any split of the run: the
lines are bitwise the same for any number of threads.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import inline, kernel

__all__ = ["CONTOUR", "SUGGESTIVE", "W2_MIN", "FACING", "NEAR", "RADIAL", "tile_segments",
           "number", "node_segments", "contour_nodes", "suggestive_nodes", "kept"]

CONTOUR, SUGGESTIVE = 0, 1
#: |w|² below which the view is along the normal and the radial direction is undefined
W2_MIN = 1e-10


def _side_tables() -> tuple[np.ndarray, np.ndarray]:
    """For the 8 sign patterns (bit j: φ ≥ 0 at vertex j): leaving side, entering side (255 for
    the two uncrossed patterns). Side j joins vertex j to vertex j + 1. Unsigned, as every index
    in :func:`tile_segments`' face loop: numba wraps a negative signed index around, a compare
    and a select per index (the loop took 12 % longer with signed ones, measured)."""
    leave = np.full(8, 255, np.uint8)
    enter = np.full(8, 255, np.uint8)
    for code in range(1, 7):
        bit = [(code >> j) & 1 for j in range(3)]
        leave[code] = next(j for j in range(3) if bit[j] and not bit[(j + 1) % 3])
        enter[code] = next(j for j in range(3) if not bit[j] and bit[(j + 1) % 3])
    return leave, enter


_LEAVE, _ENTER = _side_tables()


@inline
def toward_eye(p3, v, e, sp):
    """A vector d from vertex ``v`` towards the eye, not normalised: d = e − sp · p, with
    (e, sp) = (eye position, 1) in perspective and (−view direction, 0) in a parallel projection
    (no branch: the compiler vectorises the callers). The signs below need no square root, and
    n·v = n·d / |d|.

    The per-vertex helpers take the (N, k) vertex arrays flattened (``points.reshape(-1)``,
    row v at ``k * v``): with a constant row length the compiler vectorises the loops over a
    tile's vertices, which it does not for 2-D indexing (measured: 15 → 11 ns a vertex)."""
    return e[0] - sp * p3[3 * v], e[1] - sp * p3[3 * v + 1], e[2] - sp * p3[3 * v + 2]


@inline
def _radial_at(x, y, z, nx, ny, nz, nd, dd, s6, k1, k2, v):
    """κ_r at vertex ``v`` of normal n, d = (x, y, z) towards the eye, nd = n·d and dd = |d|²
    (see :func:`radial`; ``s6``: the shape tensors, flattened). Both values are computed and
    one selected, without a branch and with no load under a condition: that lets the compiler
    vectorise a loop over a run of vertices (:func:`tile_segments`; a conditional read of
    κ1, κ2 kept it scalar, 10.8 against 5.8 ns a vertex on the chest CT)."""
    wx, wy, wz = x - nd * nx, y - nd * ny, z - nd * nz
    ww = wx * wx + wy * wy + wz * wz
    r = 6 * v
    wsw = (
        s6[r] * wx * wx
        + s6[r + 1] * wy * wy
        + s6[r + 2] * wz * wz
        + 2 * (s6[r + 3] * wx * wy + s6[r + 4] * wx * wz + s6[r + 5] * wy * wz)
    )
    mean = (np.float64(k1[v]) + np.float64(k2[v])) / 2
    return wsw / ww if ww > W2_MIN * dd else mean


@inline
def radial(p3, n3, s6, k1, k2, v, e, sp):
    """κ_r = wᵀ S w / |w|² at vertex ``v`` (w = v − (n·v) n, the same with d for v); where the
    view is along the normal the radial direction is undefined and κ_r is the mean curvature, a
    value between κ2 and κ1 like any κ_r, so that it creates no crossing on a face that could
    not have one. Flattened vertex arrays (:func:`toward_eye`)."""
    x, y, z = toward_eye(p3, v, e, sp)
    nx, ny, nz = n3[3 * v], n3[3 * v + 1], n3[3 * v + 2]
    nd = nx * x + ny * y + nz * z
    return _radial_at(x, y, z, nx, ny, nz, nd, x * x + y * y + z * z, s6, k1, k2, v)


#: bits of the per-vertex flags of a view: n·v ≥ 0, n·v ≥ the near bound, κ_r ≥ 0 (and the
#: positions of the two sign bits, for :func:`_code`)
FACING_SHIFT, RADIAL_SHIFT = 0, 2
FACING, NEAR, RADIAL = 1 << FACING_SHIFT, 2, 1 << RADIAL_SHIFT
#: most tiles whose own vertices :func:`tile_segments` evaluates in one loop (the run's values are
#: read again by its tiles right after, from the cache)
RUN_TILES = 32


@inline
def _evaluate(p3, n3, s6, k1, k2, v, e, sp, near_min, flags, facings, values):
    """The flags of vertex ``v`` (sign of n·v, n·v ≥ ``near_min``, sign of κ_r), n·v (float64)
    and κ_r (float32): one pass over the vertex's data (flattened, :func:`toward_eye`)."""
    x, y, z = toward_eye(p3, v, e, sp)
    nx, ny, nz = n3[3 * v], n3[3 * v + 1], n3[3 * v + 2]
    nd = nx * x + ny * y + nz * z
    dd = x * x + y * y + z * z
    nv = nd / math.sqrt(dd)
    facings[v] = nv
    kr = np.float32(_radial_at(x, y, z, nx, ny, nz, nd, dd, s6, k1, k2, v))
    values[v] = kr
    flags[v] = (nd >= 0) * FACING | (nv >= near_min) * NEAR | (kr >= 0) * RADIAL


@inline
def _evaluate_facing(p3, n3, v, e, sp, flags, facings):
    """The sign of n·v at vertex ``v`` (``flags``) and n·v: :func:`_evaluate` without κ_r."""
    x, y, z = toward_eye(p3, v, e, sp)
    nd = n3[3 * v] * x + n3[3 * v + 1] * y + n3[3 * v + 2] * z
    facings[v] = nd / math.sqrt(x * x + y * y + z * z)
    flags[v] = nd >= 0


@inline
def _code(fa, fb, fc, shift):
    """Sign pattern (1 bit per vertex) of the flag bit ``1 << shift`` at a face's three
    vertices, unsigned (:func:`_side_tables`). Shifts and masks only: comparisons to 0 and
    shifted booleans made the tile pass ~2 ms slower on the chest CT (measured)."""
    return np.uint32(((fa >> shift) & 1) | (((fb >> shift) & 1) << 1) | (((fc >> shift) & 1) << 2))


@inline
def _crossed(code):
    """Whether sign pattern ``code`` is neither 0 nor 7 (one test: ``code + 1`` is then 2 to 7)."""
    return (code + 1) & 6 != 0


@kernel
def tile_segments(tiles, visited, contour_on, suggestive_on, own_start, foreign_start, foreign,
                  foreign_owner, tile_start, candidate, faces, face_edges, points, normals, shape,
                  k1, k2, e, sp, near_min, with_radial, flags, facings, values, c_start, c_end,
                  c_face, s_start, s_end, s_face, s_gradient):
    """Oriented segments of n·v = 0 on the faces of the ``tiles`` (increasing) that are
    ``contour_on``, and of κ_r = 0 on the ``candidate`` faces of those that are
    ``suggestive_on`` and have a vertex with n·v ≥ ``near_min`` (the cheap front-facing
    pre-test; the exact test is at the crossing points), in one pass over the tiles.

    The tiles' vertices' values are evaluated first (n·v and its sign in ``flags``, and
    ``with_radial`` all the flags and κ_r, :func:`_evaluate`), each once: the tiles' own
    vertices a run of up to :data:`RUN_TILES` consecutive tiles at a time (their own ranges
    are one range: one loop the compiler vectorises, 6 ms less than tile by tile on the chest
    CT), then each tile's foreign vertices whose owner (always an earlier tile) this call does
    not evaluate — an owner that is not ``visited`` or lies before ``tiles[0]``, in another
    call, which may run on another thread and write the same vertex with the same value. Then
    only a tile whose vertices do not all share the sign of n·v (of κ_r) can hold a contour
    (suggestive) segment, so only such a tile reads its faces' signs. Writes the start and end
    edges and the face of each segment, and of each suggestive one its triangle's A ∇κ_r and A
    (:func:`_face_gradient`); returns how many of each kind. The output over a run of tiles is
    the concatenation of the outputs over any split of it."""
    nc = ns = 0
    first = tiles[0] if len(tiles) else 0
    p3, n3, s6 = points.reshape(-1), normals.reshape(-1), shape.reshape(-1)
    # vertex and face indices unsigned, slices indexed from 0 (:func:`_side_tables`)
    faces_u, foreign_u = faces.view(np.uint32), foreign.view(np.uint32)
    owner_u = foreign_owner.view(np.uint32)
    q = 0
    while q < len(tiles):
        # a run of consecutive tiles: their own vertices are one range, evaluated in one loop
        r = q + 1
        while r < len(tiles) and tiles[r] == tiles[r - 1] + 1 and r - q < RUN_TILES:
            r += 1
        lo, hi = own_start[tiles[q]], own_start[tiles[r - 1] + 1]
        # on slices, indexed from 0: with an index of unknown sign the compiler keeps the
        # negative-index wraparound, and with it the loop scalar (jit.py, pitfalls)
        fl, fv, kv = flags[lo:hi], facings[lo:hi], values[lo:hi]
        # the branch outside the loops: around the inlined _evaluate, inside them, it made the
        # loop ~5× slower (measured; jit.py, pitfalls)
        if with_radial:
            pr, nr, sr = p3[3 * lo : 3 * hi], n3[3 * lo : 3 * hi], s6[6 * lo : 6 * hi]
            k1r, k2r = k1[lo:hi], k2[lo:hi]
            for i in range(hi - lo):
                _evaluate(pr, nr, sr, k1r, k2r, i, e, sp, near_min, fl, fv, kv)
        else:
            pr, nr = p3[3 * lo : 3 * hi], n3[3 * lo : 3 * hi]
            for i in range(hi - lo):
                _evaluate_facing(pr, nr, i, e, sp, fl, fv)
        for t in tiles[q:r]:
            some, every = 0, 0xFF
            own = flags[own_start[t] : own_start[t + 1]]
            for i in range(len(own)):
                some, every = some | own[i], every & own[i]
            i0, i1 = foreign_start[t], foreign_start[t + 1]
            vs, owners = foreign_u[i0:i1], owner_u[i0:i1]
            if with_radial:
                for i in range(i1 - i0):
                    v, owner = vs[i], owners[i]
                    if owner < first or not visited[owner]:
                        _evaluate(p3, n3, s6, k1, k2, v, e, sp, near_min, flags, facings, values)
                    some, every = some | flags[v], every & flags[v]
            else:
                for i in range(i1 - i0):
                    v, owner = vs[i], owners[i]
                    if owner < first or not visited[owner]:
                        _evaluate_facing(p3, n3, v, e, sp, flags, facings)
                    some, every = some | flags[v], every & flags[v]
            mixed = some & ~every
            contour = contour_on[t] and mixed & FACING != 0
            suggestive = suggestive_on[t] and mixed & RADIAL != 0 and some & NEAR != 0
            if not (contour or suggestive):
                continue
            # the writes are spelled out: an inlined helper taking arrays, inside a branch, made
            # this loop ~10× slower (measured; jit.py, pitfalls)
            f0, f1 = tile_start[t], tile_start[t + 1]
            corners, sides, candidates = faces_u[f0:f1], face_edges[f0:f1], candidate[f0:f1]
            for i in range(f1 - f0):
                fa, fb, fc = flags[corners[i, 0]], flags[corners[i, 1]], flags[corners[i, 2]]
                code = _code(fa, fb, fc, FACING_SHIFT)
                if contour and _crossed(code):
                    c_start[nc] = sides[i, _LEAVE[code]]
                    c_end[nc] = sides[i, _ENTER[code]]
                    c_face[nc] = f0 + i
                    nc += 1
                code = _code(fa, fb, fc, RADIAL_SHIFT)
                if suggestive and _crossed(code) and (fa | fb | fc) & NEAR and candidates[i]:
                    s_start[ns] = sides[i, _LEAVE[code]]
                    s_end[ns] = sides[i, _ENTER[code]]
                    s_face[ns] = f0 + i
                    gx, gy, gz, area = _face_gradient(
                        corners, i, points, values[corners[i, 0]], values[corners[i, 1]],
                        values[corners[i, 2]],
                    )
                    # float32: as precise as the corners' points and κ_r it comes from
                    s_gradient[ns, 0], s_gradient[ns, 1] = np.float32(gx), np.float32(gy)
                    s_gradient[ns, 2], s_gradient[ns, 3] = np.float32(gz), np.float32(area)
                    ns += 1
        q = r
    return nc, ns


@kernel
def number(start, end, node_of, seen, node_edge, first, last):
    """Nodes of the segments: each crossed edge numbered in order of first use. Writes the edge
    of each node into ``node_edge`` (room for 2 · len(start)) and each segment's start and end
    node into ``first`` and ``last``; returns the number of nodes. Scratch: ``node_of`` (one
    int32 per mesh edge; any contents) holds the node of each edge seen, and ``seen`` (one bit
    per mesh edge in uint64 words, all 0, left all 0) says which edges this call has seen. The
    bits, 0.7 MB on the chest CT's 5.9 M edges, stay in the caches; an edge's first use only
    writes its entry of the 23.5 MB ``node_of``, which before had to be read first (all −1, and
    set back to −1 at the end): 9.3 → 7.6 ms a view for both kinds, the same numbers. Edges are
    read as uint32 (no negative-index wraparound, :mod:`fcvr_vtk.jit`)."""
    count = 0
    start_u, end_u = start.view(np.uint32), end.view(np.uint32)
    node_edge_u = node_edge.view(np.uint32)
    one = np.uint64(1)
    for i in range(len(start)):
        for side in range(2):
            e = start_u[i] if side == 0 else end_u[i]
            w, bit = e >> 6, one << np.uint64(e & 63)
            word = seen[w]
            if word & bit:
                node = node_of[e]
            else:
                seen[w] = word | bit
                node_of[e] = node = count
                node_edge[count] = e
                count += 1
            if side == 0:
                first[i] = node
            else:
                last[i] = node
    for k in range(count):
        seen[node_edge_u[k] >> 6] = 0
    return count


@kernel
def node_segments(first, last, node_from, node_to):
    """The lowest segment starting and the lowest ending at each node (−1: none), into
    ``node_from`` and ``node_to`` (one entry per node)."""
    node_from[:] = -1
    node_to[:] = -1
    first_u, last_u = first.view(np.uint32), last.view(np.uint32)  # no wraparound (jit.py)
    for i in range(len(first) - 1, -1, -1):
        node_from[first_u[i]] = i
        node_to[last_u[i]] = i


@inline
def _fraction(pa, pb):
    """Where along a → b a linear φ crosses 0 (one end ≥ 0, the other < 0: never 0 / 0)."""
    return pa / (pa - pb)


#: nodes per chunk of the node kernels (:func:`contour_nodes`, :func:`suggestive_nodes`)
NODE_CHUNK = 1024


@inline
def _edge_ends(edges, node_edge, lo, n, ends):
    """The two vertices of the edges of nodes [lo, lo + n) into ``ends[0, :n]`` and ``ends[1,
    :n]``. A loop of its own: its loads do not depend on one another, so many are in flight at
    once, and the loops after it read the vertices' data without first waiting for the edge
    (chest CT: suggestive nodes 19.4 → 16.5 ms, contour nodes 7.0 → 6.2). The callers pass
    ``edges`` and ``node_edge`` viewed as uint32 and ``ends`` uint32: no negative-index
    wraparound on these indices (:mod:`fcvr_vtk.jit`; suggestive nodes 13.7 → 12.9 ms,
    contour nodes 5.9 → 5.1)."""
    for i in range(n):
        edge = node_edge[lo + i]
        ends[0, i], ends[1, i] = edges[edge, 0], edges[edge, 1]


@kernel
def contour_nodes(edges, node_edge, lo, hi, points, facings, gradient, gradient_median,
                  out_points, out_strength):
    """Crossing points of n·v = 0 on nodes [lo, hi), from n·v at the edges' ends
    (``facings``, :func:`tile_segments`), and their strength, |∇f| relative to its median on
    the surface; in chunks of :data:`NODE_CHUNK` nodes (:func:`_edge_ends`)."""
    ends = np.empty((2, NODE_CHUNK), np.uint32)
    edges_u, node_edge_u = edges.view(np.uint32), node_edge.view(np.uint32)
    for c0 in range(lo, hi, NODE_CHUNK):
        n = min(hi - c0, NODE_CHUNK)
        _edge_ends(edges_u, node_edge_u, c0, n, ends)
        for i in range(n):
            k, a, b = c0 + i, ends[0, i], ends[1, i]
            t = _fraction(facings[a], facings[b])
            for c in range(3):
                out_points[k, c] = points[a, c] + t * (points[b, c] - points[a, c])
            out_strength[k] = (gradient[a] + t * (gradient[b] - gradient[a])) / gradient_median


@inline
def _sub(points, a, b):
    return (
        np.float64(points[a, 0]) - points[b, 0],
        np.float64(points[a, 1]) - points[b, 1],
        np.float64(points[a, 2]) - points[b, 2],
    )


@inline
def _lerp(values, a, b, t):
    return (
        values[a, 0] + t * (values[b, 0] - values[a, 0]),
        values[a, 1] + t * (values[b, 1] - values[a, 1]),
        values[a, 2] + t * (values[b, 2] - values[a, 2]),
    )


@inline
def _face_gradient(faces, f, points, phi0, phi1, phi2):
    """A ∇φ and the area A of triangle ``f``, φ (its three vertex values) linear on it.

    With unit normal N̂ and edges e_i opposite vertex i, A ∇φ = Σ_i φ_i N̂ × e_i / 2 = N̂ × E / 2
    with E = Σ_i φ_i e_i = (φ2 − φ0) u + (φ0 − φ1) v (u = p1 − p0, v = p2 − p0), so
    A ∇φ = N × E / (2 |N|) with N = u × v = 2 A N̂: one cross product for the normal, one for
    the gradient. Weighting by A makes a sum over the triangles around a point the
    area-weighted mean of their gradients, in which near-degenerate slivers (whose gradient is
    ill-conditioned) count for almost nothing."""
    p0, p1, p2 = faces[f, 0], faces[f, 1], faces[f, 2]
    ux, uy, uz = _sub(points, p1, p0)
    vx, vy, vz = _sub(points, p2, p0)
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    double_area = math.sqrt(nx * nx + ny * ny + nz * nz)
    cu, cv = np.float64(phi2) - phi0, np.float64(phi0) - phi1
    ex, ey, ez = cu * ux + cv * vx, cu * uy + cv * vy, cu * uz + cv * vz
    scale = 2 * max(double_area, 1e-30)
    return ((ny * ez - nz * ey) / scale, (nz * ex - nx * ez) / scale,
            (nx * ey - ny * ex) / scale, double_area / 2)


@inline
def _row(gradient, i):
    """Row ``i`` of a (n, 4) float32 array, as float64."""
    return (np.float64(gradient[i, 0]), np.float64(gradient[i, 1]), np.float64(gradient[i, 2]),
            np.float64(gradient[i, 3]))


@kernel
def _unsegmented_gradient(faces, f, points, normals, shape, k1, k2, e, sp, values, known):
    """A ∇κ_r and A of a triangle that carries no suggestive segment, from the κ_r of
    :func:`tile_segments` if it is ``known`` there, else computed (a called kernel, not inlined:
    the path is rare, and a branch around inlined array code slows the caller's loop down)."""
    phi = np.empty(3, np.float32)
    p3, n3, s6 = points.reshape(-1), normals.reshape(-1), shape.reshape(-1)
    for i in range(3):
        v = faces[f, i]
        phi[i] = values[v] if known else np.float32(radial(p3, n3, s6, k1, k2, v, e, sp))
    gx, gy, gz, area = _face_gradient(faces, f, points, phi[0], phi[1], phi[2])
    # rounded as the segments' are (:func:`tile_segments`)
    return (np.float64(np.float32(gx)), np.float64(np.float32(gy)), np.float64(np.float32(gz)),
            np.float64(np.float32(area)))


@kernel
def suggestive_nodes(edges, edge_faces, irregular, faces, node_edge, node_from, node_to,
                     segment_face, segment_gradient, lo, hi, points, normals, shape, k1, k2, e,
                     sp, values, face_tile, visited, min_sin, min_strength, unit, out_points,
                     out_strength, out_ok):
    """Crossing points of κ_r = 0 on nodes [lo, hi), their strength D_ŵ κ_r · ``unit`` and whether
    they pass DeCarlo et al.'s (2003) tests: D_w κ_r > 0, n·v ≥ sin θ_c and strength ≥ t_d.

    D_ŵ κ_r is the area-weighted mean gradient of the linear κ_r over the two triangles of the
    crossed edge, along ŵ = w/|w|; 0 where both are degenerate. It is computed only at the points
    that pass the angle test (the others are dropped whatever their strength; theirs is left 0).
    A triangle's A ∇κ_r is its segment's (``segment_gradient``, from :func:`tile_segments`) when
    it carries the segment starting (``node_from``) or ending (``node_to``) at the node; else
    (a triangle the front pre-test dropped) it is computed here, from :func:`tile_segments`'
    κ_r where it computed one this view (on the faces of ``visited`` tiles) or the same
    computation. Every node lies on a segment's triangle, so κ_r at the edge's ends is known.

    Where a segment starts and another ends at a node whose edge is a side of exactly two
    triangles (not ``irregular``, :attr:`.surface.IsoSurface.irregular_edges`), those two
    segments' triangles are the edge's two (a triangle holds one segment), so the edge's row of
    ``edge_faces`` is not read: a scattered read per node, ~2 ms of ~28 on the chest CT, against a bit of a 0.7 MB
    map that stays in the cache. The two terms are then summed in the segments' order rather
    than ``edge_faces``' order, with the same bits: adding the first to 0 is exact, and the one
    rounded addition, of the two terms, is commutative.

    In chunks of :data:`NODE_CHUNK` nodes, in three loops: the crossing points and normals
    (gathers, :func:`_edge_ends`), the angle test and ŵ (arithmetic only, which the compiler
    vectorises: its square roots and divisions were most of the kernel's time when they sat in
    one loop with the gathers and the branches), then the gradients. Chest CT: 28.5 → 16.8 ms
    (best of 11, interleaved), the same bits.
    """
    ends = np.empty((2, NODE_CHUNK), np.uint32)
    edges_u, node_edge_u = edges.view(np.uint32), node_edge.view(np.uint32)
    # one 1-D array per coordinate (rows of one 2-D array kept the loop below scalar)
    cx, cy, cz = np.empty(NODE_CHUNK), np.empty(NODE_CHUNK), np.empty(NODE_CHUNK)
    mx, my, mz = np.empty(NODE_CHUNK), np.empty(NODE_CHUNK), np.empty(NODE_CHUNK)
    rx, ry, rz = np.empty(NODE_CHUNK), np.empty(NODE_CHUNK), np.empty(NODE_CHUNK)
    passes = np.empty(NODE_CHUNK, np.bool_)
    ex, ey, ez = e[0], e[1], e[2]  # scalars: the compiler cannot tell e from the chunk's arrays
    for c0 in range(lo, hi, NODE_CHUNK):
        n = min(hi - c0, NODE_CHUNK)
        _edge_ends(edges_u, node_edge_u, c0, n, ends)
        for i in range(n):  # crossing point c and interpolated normal m
            k, a, b = c0 + i, ends[0, i], ends[1, i]
            t = _fraction(np.float64(values[a]), np.float64(values[b]))
            px, py, pz = _lerp(points, a, b, t)
            out_points[k, 0], out_points[k, 1], out_points[k, 2] = px, py, pz
            cx[i], cy[i], cz[i] = px, py, pz
            mx[i], my[i], mz[i] = _lerp(normals, a, b, t)
        for i in range(n):  # the angle test and ŵ: no gather, no branch (vectorised)
            length = max(math.sqrt(mx[i] * mx[i] + my[i] * my[i] + mz[i] * mz[i]), 1e-12)
            nx, ny, nz = mx[i] / length, my[i] / length, mz[i] / length
            vx, vy, vz = ex - sp * cx[i], ey - sp * cy[i], ez - sp * cz[i]
            d = math.sqrt(vx * vx + vy * vy + vz * vz)
            vx, vy, vz = vx / d, vy / d, vz / d
            nv = nx * vx + ny * vy + nz * vz
            wx, wy, wz = vx - nv * nx, vy - nv * ny, vz - nv * nz
            ww = wx * wx + wy * wy + wz * wz
            ok = (ww > W2_MIN) & (nv >= min_sin)
            w = math.sqrt(ww) if ok else 1.0
            rx[i], ry[i], rz[i] = wx / w, wy / w, wz / w
            passes[i] = ok
        for i in range(n):  # D_ŵ κ_r where the angle test passes
            k, wx, wy, wz = c0 + i, rx[i], ry[i], rz[i]
            edge = node_edge_u[k]
            along = area = 0.0
            s0, s1 = node_from[k], node_to[k]
            pair = (passes[i] and s0 >= 0 and s1 >= 0
                    and (irregular[edge >> 3] >> (edge & 7)) & 1 == 0)
            if pair:
                for s in (s0, s1):
                    gx, gy, gz, more = _row(segment_gradient, s)
                    along += gx * wx + gy * wy + gz * wz
                    area += more
            side_count = 0
            if passes[i] and not pair:
                side_count = 1 if edge_faces[edge, 1] == edge_faces[edge, 0] else 2
            for side in range(side_count):
                f = edge_faces[edge, side]
                if s0 >= 0 and segment_face[s0] == f:
                    gx, gy, gz, more = _row(segment_gradient, s0)
                elif s1 >= 0 and segment_face[s1] == f:
                    gx, gy, gz, more = _row(segment_gradient, s1)
                else:
                    gx, gy, gz, more = _unsegmented_gradient(
                        faces, f, points, normals, shape, k1, k2, e, sp, values,
                        visited[face_tile[f]],
                    )
                along += gx * wx + gy * wy + gz * wz
                area += more
            strength = (along / area if area > 0 else 0.0) * unit
            out_strength[k] = strength
            out_ok[k] = passes[i] and strength > 0 and strength >= min_strength


@kernel
def kept(ok, start, end, face, out_start, out_end, out_face):
    """The segments both of whose nodes are ``ok``, in order, into the first rows of
    ``out_start``, ``out_end`` and ``out_face`` (room for every segment); returns how many (node
    numbers unchanged: the polylines are renumbered once, by :func:`.chain.drop_short`). One
    pass without a branch: each segment is written at the next free row, which it keeps only
    if it is kept (a third of them are, unpredictably; 2.6 -> 1.1 ms on the chest CT against
    counting first and copying after)."""
    j = 0
    for i in range(len(start)):
        out_start[j], out_end[j], out_face[j] = start[i], end[i], face[i]
        j += ok[start[i]] & ok[end[i]]
    return j
