"""Chaining oriented segments into polylines, in one linear compiled pass.

Segments come from :mod:`.crossings` with consistent orientation (φ ≥ 0 on their left), so the
segment that ends at a crossing point is followed by the one that starts there: each node has at
most one successor and one predecessor, and the segments form disjoint paths and cycles. A link
is kept only when it is mutual (the lowest segment starting at a node and the lowest ending
there point at each other), which keeps the result a set of simple paths and cycles even on
non-manifold input. Paths start at their head (no predecessor); a cycle is opened at its lowest
segment; polylines are ordered by that first segment, so the order is deterministic.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import kernel

__all__ = ["polylines", "drop_short"]


@kernel
def _chain(start, end, n_nodes, work, marks, links, offsets, conn):
    m = len(start)
    from_node = work[:n_nodes]
    to_node = work[n_nodes : 2 * n_nodes]
    succ = work[2 * n_nodes : 2 * n_nodes + m]
    has_pred, seen = marks[:m], marks[m : 2 * m]
    # each polyline's nodes, in the order found (paths, then cycles), its first segment and
    # where it starts in that order
    found, firsts, bounds = links[: 2 * m], links[2 * m : 3 * m], links[3 * m : 4 * m + 1]
    from_node[:] = -1
    to_node[:] = -1
    has_pred[:] = False
    seen[:] = False
    # node numbers as uint32: no negative-index wraparound (fcvr_vtk.jit)
    start_u, end_u = start.view(np.uint32), end.view(np.uint32)
    for i in range(m - 1, -1, -1):  # the lowest segment at each node wins
        from_node[start_u[i]] = i
        to_node[end_u[i]] = i
    for i in range(m):
        j = from_node[end_u[i]]
        link = j >= 0 and to_node[start_u[j]] == i
        succ[i] = j if link else -1
        if link:
            has_pred[j] = True
    c = n = paths = 0
    # paths from their heads; then what is left lies on cycles: each opened at its lowest segment
    for cycles in range(2):
        for i in range(m):
            if seen[i] if cycles else has_pred[i]:
                continue
            firsts[c], bounds[c] = i, n
            c += 1
            found[n] = start[i]
            n += 1
            j = i
            while j >= 0 and not seen[j]:
                seen[j] = True
                found[n] = end[j]
                n += 1
                j = succ[j]
        paths = paths if cycles else c
    bounds[c] = n
    # the two runs, each ordered by first segment, merged: every segment is visited once, not
    # once to find the cycles and again to write the polylines in order (4.1 -> 3.1 ms for the
    # chest CT's contours)
    p, q, o = 0, paths, 0
    for k in range(c):
        path = p < paths and (q == c or firsts[p] < firsts[q])
        take = p if path else q
        offsets[k] = o
        for x in range(bounds[take], bounds[take + 1]):
            conn[o] = found[x]
            o += 1
        p += path
        q += not path
    offsets[c] = o
    return c, o


def polylines(
    start: np.ndarray,
    end: np.ndarray,
    n_nodes: int,
    work: np.ndarray | None = None,
    marks: np.ndarray | None = None,
    links: np.ndarray | None = None,
    out: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Chain segments ``start[i] → end[i]`` (node numbers) into polylines: VTK
    ``(offsets, connectivity)``. Polyline c is ``connectivity[offsets[c]:offsets[c + 1]]``; a
    closed loop repeats its first node at its end. ``work`` (int32, 2 · n_nodes + m for m
    segments), ``marks`` (bool, 2 m) and ``links`` (int64, 4 m + 1) are scratch, allocated
    when not given: a caller that chains every view passes the same ones (fresh pages cost
    more than the chaining's reads of them). The result is written into the starts of ``out``
    (int64 offsets and connectivity with room for m + 1 and 2 m; allocated when not given) and
    returned as views of them."""
    m = len(start)
    if out is None:
        out = np.empty(m + 1, np.int64), np.empty(2 * m, np.int64)
    _check_room(out, (m + 1, 2 * m), "polylines")
    offsets, conn = out
    if m == 0:
        offsets[0] = 0
        return offsets[:1], conn[:0]
    if work is None or marks is None or links is None:
        work, marks = np.empty(2 * n_nodes + m, np.int32), np.empty(2 * m, np.bool_)
        links = np.empty(4 * m + 1, np.int64)
    c, n = _chain(start, end, n_nodes, work, marks, links, offsets, conn)
    return offsets[: c + 1], conn[:n]


def _check_room(out, room, name: str) -> None:
    """A clear error where an ``out`` array is shorter than the kernel may write (it writes
    without bounds checks)."""
    short = [i for i, (a, n) in enumerate(zip(out, room)) if len(a) < n]
    if short:
        i = short[0]
        raise ValueError(f"{name}: out[{i}] has room for {len(out[i])} rows, {room[i]} needed")


@kernel
def _drop_short(offsets, conn, points, strength, min_length, new_offsets, new_conn, out_points,
                out_strength, first_point, first_conn):
    n_lines = len(offsets) - 1
    keep = np.zeros(n_lines, np.bool_)
    conn = conn.view(np.uint64)  # node numbers: no negative-index wraparound (fcvr_vtk.jit)
    for c in range(n_lines):
        length = 0.0
        for i in range(offsets[c], offsets[c + 1] - 1):
            a, b = conn[i], conn[i + 1]
            d = 0.0
            for k in range(3):
                d += (np.float64(points[b, k]) - points[a, k]) ** 2
            length += math.sqrt(d)
        keep[c] = length >= min_length
    local = np.full(len(points), -1, np.int32)
    old = np.empty(len(points), np.uint32)
    new_offsets[0] = first_conn
    lines = n = used = 0
    for c in range(n_lines):
        if not keep[c]:
            continue
        for i in range(offsets[c], offsets[c + 1]):
            p = conn[i]
            if local[p] < 0:
                local[p] = used
                old[used] = p
                used += 1
            new_conn[n] = first_point + local[p]
            n += 1
        lines += 1
        new_offsets[lines] = first_conn + n
    for k in range(used):  # element by element: a row assignment costs more than it copies
        for c in range(3):
            out_points[k, c] = points[old[k], c]
        out_strength[k] = strength[old[k]]
    return lines, n, used


def drop_short(
    offsets: np.ndarray,
    conn: np.ndarray,
    points: np.ndarray,
    strength: np.ndarray,
    min_length: float,
    out: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None,
    first: tuple[int, int] = (0, 0),
):
    """The polylines at least ``min_length`` (mm) long, with only the points they use
    (renumbered in order of use, also when ``min_length`` is 0): ``(offsets, connectivity,
    points, strength)``, written into the starts of ``out`` (arrays of those four with room
    for the input's; allocated when not given) and returned as views of them. ``first`` =
    (point, connectivity entry) of an output the result is appended to: its node numbers
    start at the one, its offsets at the other."""
    if out is None:
        out = (np.empty(len(offsets), np.int64), np.empty(len(conn), np.int64),
               np.empty_like(points), np.empty_like(strength))
    _check_room(out, (len(offsets), len(conn), len(points), len(strength)), "drop_short")
    new_offsets, new_conn, out_points, out_strength = out
    lines, n, used = _drop_short(offsets, conn, points, strength, float(min_length), *out,
                                 *first)
    return new_offsets[: lines + 1], new_conn[:n], out_points[:used], out_strength[:used]
