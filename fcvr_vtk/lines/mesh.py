"""Compiled mesh bookkeeping of the view-independent stage: linear-time, deterministic passes.

Sorting 10⁷ keys with numpy took most of the stage on a full-size CT; every pass here is a
counting sort or a scan instead, O(faces + vertices), with the same order a stable sort gives.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import inline, kernel
from .parallel import PER_THREAD, map_ordered, packets

__all__ = [
    "face_keys",
    "take_rows",
    "counting_order",
    "bounds",
    "cluster_bounds",
    "edges",
    "to_world",
    "hyperbolic_faces",
    "irregular_edges",
    "renumber",
]


@kernel
def face_keys(pts, faces, ok, dims, block_shift, tile_shift, out):
    """Sort key of each face into ``out``: its block of 2^``block_shift`` ³ cells, then its
    tile of 2^``tile_shift`` ³ cells within the block, for the grid cell holding its centroid
    (index coordinates, float32); the number of keys K for a face with a vertex not ``ok``
    (sorted last, then dropped). Return K and the blocks per axis. (Edges in powers of two:
    shifts and masks, where divisions by edges passed as arguments cost nine integer divisions
    a face, most of this pass.)"""
    block, tile_bits = 1 << block_shift, block_shift - tile_shift
    per = 1 << tile_bits
    nb = np.empty(3, np.int64)
    for c in range(3):
        nb[c] = (dims[c] - 2) // block + 1
    n_keys = nb[0] * nb[1] * nb[2] * per**3
    three = np.float32(3.0)
    for f in range(faces.shape[0]):
        if not (ok[faces[f, 0]] and ok[faces[f, 1]] and ok[faces[f, 2]]):
            out[f] = n_keys
            continue
        key_block, key_tile = 0, 0
        for c in range(2, -1, -1):
            mean = (pts[faces[f, 0], c] + pts[faces[f, 1], c] + pts[faces[f, 2], c]) / three
            cell = min(max(int(math.floor(mean)), 0), dims[c] - 2)
            key_block = key_block * nb[c] + (cell >> block_shift)
            key_tile = (key_tile << tile_bits) + ((cell & (block - 1)) >> tile_shift)
        out[f] = (key_block << (3 * tile_bits)) + key_tile
    return n_keys, nb


@kernel
def take_rows(src, index, out):
    """``out[i] = src[index[i]]`` for the rows of 2-D arrays (a gather that releases the GIL,
    run in packets of ``index``)."""
    for i in range(len(index)):
        r = index[i]
        for j in range(src.shape[1]):
            out[i, j] = src[r, j]


@kernel
def _count_keys(key, lo, hi, count):
    """``count[k]`` += the items ``lo``…``hi − 1`` of ``key`` equal to k."""
    for i in range(lo, hi):
        count[key[i]] += 1


@kernel
def _place_keys(key, lo, hi, start, at, order):
    """Put the items ``lo``…``hi − 1`` of ``key`` at ``start[k] + at[k]`` of the sorting
    permutation ``order`` (``at``: this packet's offsets in every bucket, advanced)."""
    for i in range(lo, hi):
        k = key[i]
        order[start[k] + at[k]] = i
        at[k] += 1


def counting_order(key: np.ndarray, n_keys: int, threads: int) -> tuple[np.ndarray, np.ndarray]:
    """The stable sorting permutation of ``key`` (values in [0, n_keys)) and where each key's
    run starts in it (n_keys + 1 entries, the last ``len(key)``), on ``threads`` threads:
    packets of ``key`` count and place their items, packets in order, so the permutation is the
    same for any threads."""
    parts = packets(len(key), threads)
    counts = np.zeros((len(parts), n_keys), np.int32)
    map_ordered(lambda p: _count_keys(key, *parts[p], counts[p]), range(len(parts)), threads)
    start = _bucket_layout(counts, threads)
    order = np.empty(len(key), np.int64)
    map_ordered(
        lambda p: _place_keys(key, *parts[p], start, counts[p], order), range(len(parts)), threads
    )
    return order, start


@inline
def _finish_sums(axis, center, corners):
    """The summed normals ``axis`` of ``corners`` face corners normalised (x where they sum to
    almost nothing) and their summed positions ``center`` averaged, in place; returns whether
    the cone is a proper one."""
    length = math.sqrt(axis[0] ** 2 + axis[1] ** 2 + axis[2] ** 2)
    for c in range(3):
        center[c] /= max(corners, 1)
    round_cone = length > 1e-6 * corners
    if round_cone:
        for c in range(3):
            axis[c] /= length
    else:
        axis[0], axis[1], axis[2] = 1.0, 0.0, 0.0
    return round_cone


@kernel
def bounds(
    points, normals, faces, start, tile_start, tile_first, first, last,
    axis, cos, center, radius, tile_axis, tile_cos, tile_center, tile_radius,
):
    """The blocks ``first``…``last − 1`` (faces ``start[b]:start[b + 1]``) and their tiles
    (tiles ``tile_first[b]:tile_first[b + 1]``, faces ``tile_start[t]:tile_start[t + 1]``,
    which split their block's faces): of each, a cone bounding the vertex normals (unit axis,
    cos α; cos α = −1 when the normals sum to almost nothing) and a sphere bounding the
    vertices (centre, radius), into rows of the outputs. Both levels in one walk over a
    block's faces, each level's sums in face order, in scalars (which LLVM keeps in registers,
    where sums in the output arrays went through memory at every corner)."""
    for b in range(first, last):
        a0 = a1 = a2 = c0 = c1 = c2 = 0.0
        for t in range(tile_first[b], tile_first[b + 1]):
            t0 = t1 = t2 = d0 = d1 = d2 = 0.0
            for f in range(tile_start[t], tile_start[t + 1]):
                for j in range(3):
                    v = faces[f, j]
                    n0, n1, n2 = normals[v, 0], normals[v, 1], normals[v, 2]
                    p0, p1, p2 = points[v, 0], points[v, 1], points[v, 2]
                    t0, t1, t2, d0, d1, d2 = t0 + n0, t1 + n1, t2 + n2, d0 + p0, d1 + p1, d2 + p2
                    a0, a1, a2, c0, c1, c2 = a0 + n0, a1 + n1, a2 + n2, c0 + p0, c1 + p1, c2 + p2
            tile_axis[t, 0], tile_axis[t, 1], tile_axis[t, 2] = t0, t1, t2
            tile_center[t, 0], tile_center[t, 1], tile_center[t, 2] = d0, d1, d2
        axis[b, 0], axis[b, 1], axis[b, 2] = a0, a1, a2
        center[b, 0], center[b, 1], center[b, 2] = c0, c1, c2
        round_block = _finish_sums(axis[b], center[b], 3 * (start[b + 1] - start[b]))
        a0, a1, a2 = axis[b, 0], axis[b, 1], axis[b, 2]
        c0, c1, c2 = center[b, 0], center[b, 1], center[b, 2]
        low, far = 1.0, 0.0
        for t in range(tile_first[b], tile_first[b + 1]):
            lo, hi = tile_start[t], tile_start[t + 1]
            round_tile = _finish_sums(tile_axis[t], tile_center[t], 3 * (hi - lo))
            tile_low, tile_far = 1.0, 0.0
            t0, t1, t2 = tile_axis[t, 0], tile_axis[t, 1], tile_axis[t, 2]
            d0, d1, d2 = tile_center[t, 0], tile_center[t, 1], tile_center[t, 2]
            for f in range(lo, hi):
                for j in range(3):
                    v = faces[f, j]
                    n0, n1, n2 = normals[v, 0], normals[v, 1], normals[v, 2]
                    p0, p1, p2 = points[v, 0], points[v, 1], points[v, 2]
                    low = min(low, n0 * a0 + n1 * a1 + n2 * a2)
                    tile_low = min(tile_low, n0 * t0 + n1 * t1 + n2 * t2)
                    dist = (p0 - c0) ** 2 + (p1 - c1) ** 2 + (p2 - c2) ** 2
                    tile_dist = (p0 - d0) ** 2 + (p1 - d1) ** 2 + (p2 - d2) ** 2
                    far = max(far, dist)
                    tile_far = max(tile_far, tile_dist)
            tile_cos[t] = max(tile_low, -1.0) if round_tile else -1.0
            tile_radius[t] = math.sqrt(tile_far) + 1e-4
        cos[b] = max(low, -1.0) if round_block else -1.0
        radius[b] = math.sqrt(far) + 1e-4


def cluster_bounds(points, normals, faces, start, tile_start, tile_first, threads: int):
    """The normal cones and bounding spheres of the blocks and of the tiles (:func:`bounds`):
    ``((axis, cos, center, radius), (tile_axis, …))``, not filled yet, and the packets of
    blocks (callables, about equal numbers of faces each) that fill them, for the caller's
    thread pool (beside its other passes)."""
    blocks, tiles = len(start) - 1, len(tile_start) - 1
    level = [
        (np.empty((n, 3)), np.empty(n), np.empty((n, 3)), np.empty(n)) for n in (blocks, tiles)
    ]
    parts = PER_THREAD * threads
    cuts = np.searchsorted(start, [round(p * start[-1] / parts) for p in range(parts + 1)])
    cuts[0], cuts[-1] = 0, blocks

    def packet(first: int, last: int):
        return lambda: bounds(
            points, normals, faces, start, tile_start, tile_first, first, last, *level[0],
            *level[1],
        )

    return level, [packet(int(p), int(q)) for p, q in zip(cuts[:-1], cuts[1:]) if q > p]


@kernel
def _count_sides(faces, lo, hi, count):
    """``count[v]`` += the sides of faces ``lo``…``hi − 1`` whose lower vertex is v."""
    for f in range(lo, hi):
        for j in range(3):
            count[min(faces[f, j], faces[f, (j + 1) % 3])] += 1


@kernel
def _bucket_offsets(counts, first, last, size):
    """For the buckets ``first``…``last − 1``: ``size[v]`` = items in bucket v, and each
    packet's count ``counts[p, v]`` turned into where its items start in the bucket (packets
    in order). Returns the range's items."""
    total = 0
    for v in range(first, last):
        s = 0
        for p in range(counts.shape[0]):
            c = counts[p, v]
            counts[p, v] = s
            s += c
        size[v] = s
        total += s
    return total


@kernel
def _bucket_starts(size, first, last, base, start):
    """``start[v]`` for the buckets ``first``…``last − 1``, the range's buckets beginning at
    ``base``."""
    at = base
    for v in range(first, last):
        start[v] = at
        at += size[v]


def _bucket_layout(counts: np.ndarray, threads: int) -> np.ndarray:
    """Where each of B buckets starts (B + 1 entries, the last the total) from each packet's
    count of items in every bucket (P, B), which become the packets' offsets within every
    bucket (in place, packets in order); in ranges of buckets on ``threads`` threads."""
    n = counts.shape[1]
    parts = packets(n, threads)
    size = np.empty(n, np.int64)
    totals = map_ordered(lambda r: _bucket_offsets(counts, *r, size), parts, threads)
    bases = np.cumsum([0, *totals])
    start = np.empty(n + 1, np.int64)
    start[n] = bases[-1]
    map_ordered(
        lambda r: _bucket_starts(size, *parts[r], int(bases[r]), start), range(len(parts)), threads
    )
    return start


@kernel
def _fill_sides(faces, lo, hi, start, at, sides):
    """Put the sides of faces ``lo``…``hi − 1`` into their lower vertex's bucket, at
    ``start[v] + at[v]`` (``at``: this packet's offsets, advanced): the other vertex in the
    high 32 bits, the side's number 3f + j in the low ones, so that one integer orders them
    (one stream of 8 bytes instead of two of 4 where the sides are written, sorted and read)."""
    for f in range(lo, hi):
        for j in range(3):
            a, b = faces[f, j], faces[f, (j + 1) % 3]
            v = min(a, b)
            sides[start[v] + at[v]] = (np.int64(max(a, b)) << 32) | (3 * f + j)
            at[v] += 1


@kernel
def _sort_buckets(start, first, last, sides):
    """Sort the buckets of vertices ``first``…``last − 1`` by (other vertex, side): an
    insertion sort, buckets are tiny. Returns the range's unique edges."""
    unique = 0
    for v in range(first, last):
        lo, hi = start[v], start[v + 1]
        for i in range(lo + 1, hi):
            x = sides[i]
            k = i - 1
            while k >= lo and sides[k] > x:
                sides[k + 1] = sides[k]
                k -= 1
            sides[k + 1] = x
        for i in range(lo, hi):
            if i == lo or sides[i] >> 32 != sides[i - 1] >> 32:
                unique += 1
    return unique


@kernel
def _emit_edges(start, first, last, sides, e, out, pair, face_edges):
    """Number the edges of the sorted buckets of vertices ``first``…``last − 1`` from ``e``:
    the edge (v, other), its first two triangles (the first again for a lone side) and each
    side's edge."""
    low = np.int64(0xFFFFFFFF)
    for v in range(first, last):
        hi = start[v + 1]
        i = start[v]
        while i < hi:
            b = sides[i] >> 32
            side = sides[i] & low
            out[e, 0], out[e, 1] = v, b
            pair[e, 0] = pair[e, 1] = side // 3
            face_edges[side // 3, side % 3] = e
            i += 1
            second = True
            while i < hi and sides[i] >> 32 == b:
                side = sides[i] & low
                if second:
                    pair[e, 1] = side // 3
                    second = False
                face_edges[side // 3, side % 3] = e
                i += 1
            e += 1


def edges(faces: np.ndarray, n_vertices: int, threads: int):
    """Unique mesh edges (a < b, sorted), the edge of each triangle side (side j joins vertex j to
    j + 1) and the two triangles of each edge (the first again where an edge has one).

    A counting sort of the sides by their lower vertex, then by (other vertex, side) within that
    short bucket. Face packets count and place their sides (each packet's own offsets into every
    bucket, packets in face order), vertex ranges sort their buckets and number their edges
    (ranges in vertex order): every side lands in the same sorted bucket and every edge gets the
    same number whatever the packets, so the table does not depend on ``threads``."""
    n_faces = len(faces)

    def run(fn, items):
        return map_ordered(fn, items, threads)

    face_parts = packets(n_faces, threads)
    vertex_parts = packets(n_vertices, threads)
    counts = np.zeros((len(face_parts), n_vertices), np.int32)
    run(lambda p: _count_sides(faces, *face_parts[p], counts[p]), range(len(face_parts)))
    start = _bucket_layout(counts, threads)
    sides = np.empty(3 * n_faces, np.int64)
    run(
        lambda p: _fill_sides(faces, *face_parts[p], start, counts[p], sides),
        range(len(face_parts)),
    )
    del counts
    unique = run(lambda r: _sort_buckets(start, *r, sides), vertex_parts)
    first_edge = np.cumsum([0, *unique])
    out = np.empty((first_edge[-1], 2), np.int32)
    pair = np.empty((first_edge[-1], 2), np.int32)
    face_edges = np.empty((n_faces, 3), np.int32)
    run(
        lambda r: _emit_edges(
            start, *vertex_parts[r], sides, int(first_edge[r]), out, pair, face_edges
        ),
        range(len(vertex_parts)),
    )
    return out, face_edges, pair


@kernel
def to_world(pts, index, origin, spacing, direction, out):
    """Index coordinates of the points ``pts[index]`` → world mm into ``out`` (float32):
    origin + D (ijk ∘ spacing); returns the float32 corners (low, high) of their bounding
    box."""
    low = np.full(3, np.inf, np.float32)
    high = np.full(3, -np.inf, np.float32)
    for v in range(index.shape[0]):
        p = index[v]
        x = pts[p, 0] * spacing[0]
        y = pts[p, 1] * spacing[1]
        z = pts[p, 2] * spacing[2]
        for r in range(3):
            out[v, r] = origin[r] + direction[r, 0] * x + direction[r, 1] * y + direction[r, 2] * z
            low[r] = min(low[r], out[v, r])
            high[r] = max(high[r], out[v, r])
    return low, high


@kernel
def _hyperbolic_faces(faces, k1, k2, out):
    """The faces whose vertices are neither all convex nor all concave, into ``out``; returns
    how many."""
    count = 0
    for f in range(faces.shape[0]):
        convex = concave = True
        for j in range(3):
            v = faces[f, j]
            convex = convex and k2[v] >= 0
            concave = concave and k1[v] < 0
        if not (convex or concave):
            out[count] = f
            count += 1
    return count


def hyperbolic_faces(faces: np.ndarray, k1: np.ndarray, k2: np.ndarray) -> np.ndarray:
    """Indices (int64, sorted) of the faces whose vertices are neither all convex (κ2 ≥ 0) nor
    all concave (κ1 < 0): the only ones κ_r (which lies between κ2 and κ1) can vanish on,
    whatever the view. (A view of a buffer sized for every face, allocated by numpy: see
    :mod:`fcvr_vtk.jit`, "big arrays"; the pages beyond the candidates are never touched.)"""
    out = np.empty(len(faces), np.int64)
    return out[: _hyperbolic_faces(faces, k1, k2, out)]


@kernel
def _irregular_edges(face_edges, counts, out):
    """Sets bit ``e & 7`` of ``out[e >> 3]`` (all 0 on entry) for each edge ``e`` that is not
    a side of exactly two triangles; ``counts`` (uint8 per edge, all 0) is scratch."""
    for f in range(face_edges.shape[0]):
        for j in range(3):
            e = face_edges[f, j]
            counts[e] = min(counts[e] + 1, 3)
    for e in range(len(counts)):
        if counts[e] != 2:
            out[e >> 3] |= np.uint8(1 << (e & 7))


def irregular_edges(face_edges: np.ndarray, n_edges: int) -> np.ndarray:
    """The edges that are not a side of exactly two triangles (a side of the mesh's boundary,
    or of a fin of three and more), one bit per edge: bit ``e & 7`` of byte ``e >> 3`` (uint8,
    (E + 7) // 8 bytes; 0.7 MB on the chest CT, small enough to stay in the cache where the
    per-view stage reads it node by node)."""
    out = np.zeros((n_edges + 7) // 8, np.uint8)
    _irregular_edges(face_edges, np.zeros(n_edges, np.uint8), out)
    return out


@kernel
def _renumber(faces, new, old, out):
    """:func:`renumber` into ``out`` (the faces), ``old`` (old number of each new one) and
    ``new`` (all −1 on entry: the new number of each old vertex); returns the vertices used."""
    n = 0
    for f in range(faces.shape[0]):
        for j in range(3):
            v = faces[f, j]
            if new[v] < 0:
                new[v] = n
                old[n] = v
                n += 1
            out[f, j] = new[v]
    return n


def renumber(faces: np.ndarray, n_vertices: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertices renumbered in order of first use by ``faces``: the faces with new numbers, for
    each new number the old one (int64) and for each old number the new one (int32, −1 for a
    vertex no face uses: such vertices are dropped). Neighbouring faces then read neighbouring
    memory. (Arrays allocated by numpy: :mod:`fcvr_vtk.jit`, "big arrays".)"""
    old = np.empty(n_vertices, np.int64)
    new = np.full(n_vertices, -1, np.int32)
    out = np.empty_like(faces)
    used = _renumber(faces, new, old, out)
    return out, old[:used], new
