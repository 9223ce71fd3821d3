"""Compiled mesh bookkeeping of the view-independent stage: linear-time, deterministic passes.

Sorting 10⁷ keys with numpy took most of the stage on a full-size CT; every pass here is a
counting sort or a scan instead, O(faces + vertices), with the same order a stable sort gives.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import kernel

__all__ = [
    "valid_faces",
    "face_keys",
    "take_rows",
    "counting_order",
    "bounds",
    "edges",
    "to_world",
    "hyperbolic_faces",
    "renumber",
]


@kernel
def valid_faces(faces, ok):
    """The faces (int32) all of whose vertices are ``ok``, in order."""
    keep = 0
    out = np.empty((faces.shape[0], 3), np.int32)
    for f in range(faces.shape[0]):
        if ok[faces[f, 0]] and ok[faces[f, 1]] and ok[faces[f, 2]]:
            for j in range(3):
                out[keep, j] = faces[f, j]
            keep += 1
    return out[:keep]


@kernel
def face_keys(pts, faces, dims, block, tile, out):
    """Sort key of each face into ``out``: its block of ``block``³ cells, then its tile of
    ``tile``³ cells within the block, for the grid cell holding its centroid (index coordinates,
    float32); return the number of keys and the blocks per axis."""
    per = block // tile
    nb = np.empty(3, np.int64)
    for c in range(3):
        nb[c] = (dims[c] - 2) // block + 1
    three = np.float32(3.0)
    for f in range(faces.shape[0]):
        key_block, key_tile = 0, 0
        for c in range(2, -1, -1):
            mean = (pts[faces[f, 0], c] + pts[faces[f, 1], c] + pts[faces[f, 2], c]) / three
            cell = min(max(int(math.floor(mean)), 0), dims[c] - 2)
            key_block = key_block * nb[c] + cell // block
            key_tile = key_tile * per + (cell % block) // tile
        out[f] = key_block * per**3 + key_tile
    return nb[0] * nb[1] * nb[2] * per**3, nb


@kernel
def take_rows(src, index, out):
    """``out[i] = src[index[i]]`` for the rows of 2-D arrays (a gather that releases the GIL,
    run in packets of ``index``)."""
    for i in range(len(index)):
        r = index[i]
        for j in range(src.shape[1]):
            out[i, j] = src[r, j]


@kernel
def counting_order(key, n_keys):
    """The stable sorting permutation of ``key`` (values in [0, n_keys)) and the sorted keys."""
    start = np.zeros(n_keys + 1, np.int64)
    for i in range(len(key)):
        start[key[i] + 1] += 1
    for k in range(n_keys):
        start[k + 1] += start[k]
    order = np.empty(len(key), np.int64)
    for i in range(len(key)):
        order[start[key[i]]] = i
        start[key[i]] += 1
    ordered = np.empty(len(key), np.int64)
    for i in range(len(key)):
        ordered[i] = key[order[i]]
    return order, ordered


@kernel
def bounds(points, normals, faces, start):
    """Per range r of faces (``faces[start[r]:start[r + 1]]``): a cone bounding the vertex
    normals (unit axis, cos α; cos α = −1 when the normals sum to almost nothing) and a sphere
    bounding the vertices (centre, radius)."""
    count = len(start) - 1
    axis = np.zeros((count, 3))
    cos = np.empty(count)
    center = np.zeros((count, 3))
    radius = np.empty(count)
    for r in range(count):
        s, e = start[r], start[r + 1]
        for f in range(s, e):
            for j in range(3):
                v = faces[f, j]
                for c in range(3):
                    axis[r, c] += normals[v, c]
                    center[r, c] += points[v, c]
        length = math.sqrt(axis[r, 0] ** 2 + axis[r, 1] ** 2 + axis[r, 2] ** 2)
        corners = 3 * (e - s)
        for c in range(3):
            center[r, c] /= max(corners, 1)
        round_cone = length > 1e-6 * corners
        if round_cone:
            for c in range(3):
                axis[r, c] /= length
        else:
            axis[r, 0], axis[r, 1], axis[r, 2] = 1.0, 0.0, 0.0
        low, far = 1.0, 0.0
        for f in range(s, e):
            for j in range(3):
                v = faces[f, j]
                d = normals[v, 0] * axis[r, 0] + normals[v, 1] * axis[r, 1] + normals[v, 2] * axis[r, 2]
                low = min(low, d)
                dist = 0.0
                for c in range(3):
                    dist += (points[v, c] - center[r, c]) ** 2
                far = max(far, dist)
        cos[r] = max(low, -1.0) if round_cone else -1.0
        radius[r] = math.sqrt(far) + 1e-4
    return axis, cos, center, radius


@kernel
def edges(faces, n_vertices):
    """Unique mesh edges (a < b, sorted), the edge of each triangle side (side j joins vertex j to
    j + 1) and the two triangles of each edge (the first again where an edge has one): a counting
    sort of the sides by their lower vertex, then by the other vertex within that short bucket."""
    n_faces = faces.shape[0]
    start = np.zeros(n_vertices + 1, np.int64)
    for f in range(n_faces):
        for j in range(3):
            a, b = faces[f, j], faces[f, (j + 1) % 3]
            start[min(a, b) + 1] += 1
    for v in range(n_vertices):
        start[v + 1] += start[v]
    fill = start[:-1].copy()
    other = np.empty(3 * n_faces, np.int32)
    side = np.empty(3 * n_faces, np.int32)
    for f in range(n_faces):
        for j in range(3):
            a, b = faces[f, j], faces[f, (j + 1) % 3]
            pos = fill[min(a, b)]
            other[pos] = max(a, b)
            side[pos] = 3 * f + j
            fill[min(a, b)] += 1
    out = np.empty((3 * n_faces, 2), np.int32)
    pair = np.empty((3 * n_faces, 2), np.int32)
    face_edges = np.empty((n_faces, 3), np.int32)
    e = 0
    for v in range(n_vertices):
        lo, hi = start[v], start[v + 1]
        for i in range(lo + 1, hi):  # insertion sort by (other vertex, side): buckets are tiny
            o, s = other[i], side[i]
            k = i - 1
            while k >= lo and (other[k] > o or (other[k] == o and side[k] > s)):
                other[k + 1], side[k + 1] = other[k], side[k]
                k -= 1
            other[k + 1], side[k + 1] = o, s
        i = lo
        while i < hi:
            b = other[i]
            out[e, 0], out[e, 1] = v, b
            pair[e, 0] = pair[e, 1] = side[i] // 3
            face_edges[side[i] // 3, side[i] % 3] = e
            i += 1
            second = True
            while i < hi and other[i] == b:
                if second:
                    pair[e, 1] = side[i] // 3
                    second = False
                face_edges[side[i] // 3, side[i] % 3] = e
                i += 1
            e += 1
    return out[:e].copy(), face_edges, pair[:e].copy()


@kernel
def to_world(pts, origin, spacing, direction):
    """Index coordinates (N, 3) → world mm, float32: origin + D (ijk ∘ spacing)."""
    out = np.empty((pts.shape[0], 3), np.float32)
    for v in range(pts.shape[0]):
        x = pts[v, 0] * spacing[0]
        y = pts[v, 1] * spacing[1]
        z = pts[v, 2] * spacing[2]
        for r in range(3):
            out[v, r] = origin[r] + direction[r, 0] * x + direction[r, 1] * y + direction[r, 2] * z
    return out


@kernel
def hyperbolic_faces(faces, k1, k2):
    """Faces whose vertices are neither all convex (κ2 ≥ 0) nor all concave (κ1 < 0): the only
    ones κ_r (which lies between κ2 and κ1) can vanish on, whatever the view."""
    out = np.empty(faces.shape[0], np.int64)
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
    return out[:count].copy()


@kernel
def renumber(faces, n_vertices):
    """Vertices renumbered in order of first use by ``faces``: the faces with new numbers and,
    for each new number, the old one. Neighbouring faces then read neighbouring memory, and
    vertices no face uses are dropped."""
    new = np.full(n_vertices, -1, np.int32)
    old = np.empty(n_vertices, np.int64)
    out = np.empty_like(faces)
    n = 0
    for f in range(faces.shape[0]):
        for j in range(3):
            v = faces[f, j]
            if new[v] < 0:
                new[v] = n
                old[n] = v
                n += 1
            out[f, j] = new[v]
    return out, old[:n].copy()
