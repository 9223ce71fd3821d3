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

import numpy as np

from .jit import kernel

__all__ = ["polylines"]


@kernel
def _chain(start, end, n_nodes):
    m = len(start)
    from_node = np.full(n_nodes, -1, np.int64)
    to_node = np.full(n_nodes, -1, np.int64)
    for i in range(m - 1, -1, -1):  # the lowest segment at each node wins
        from_node[start[i]] = i
        to_node[end[i]] = i
    succ = np.full(m, -1, np.int64)
    has_pred = np.zeros(m, np.bool_)
    for i in range(m):
        j = from_node[end[i]]
        if j >= 0 and to_node[start[j]] == i:
            succ[i] = j
            has_pred[j] = True
    head = ~has_pred  # path heads; cycle heads are added below
    seen = np.zeros(m, np.bool_)
    for i in range(m):
        if head[i]:
            j = i
            while j >= 0:
                seen[j] = True
                j = succ[j]
    for i in range(m):  # what is left lies on cycles; open each at its lowest segment
        if not seen[i]:
            head[i] = True
            j = i
            while not seen[j]:
                seen[j] = True
                j = succ[j]
    chains = 0
    for i in range(m):
        chains += head[i]
    offsets = np.empty(chains + 1, np.int64)
    conn = np.empty(m + chains, np.int64)
    c = n = 0
    for i in range(m):
        if not head[i]:
            continue
        offsets[c] = n
        c += 1
        conn[n] = start[i]
        n += 1
        j = i
        while True:
            conn[n] = end[j]
            n += 1
            j = succ[j]
            if j < 0 or j == i:
                break
    offsets[chains] = n
    return offsets, conn


def polylines(start: np.ndarray, end: np.ndarray, n_nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Chain segments ``start[i] → end[i]`` (node numbers) into polylines: VTK
    ``(offsets, connectivity)``. Polyline c is ``connectivity[offsets[c]:offsets[c + 1]]``; a
    closed loop repeats its first node at its end."""
    if len(start) == 0:
        return np.zeros(1, np.int64), np.zeros(0, np.int64)
    return _chain(start, end, n_nodes)
