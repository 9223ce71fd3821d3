"""Chaining oriented segments into polylines (chain.polylines) against a plain-Python reference
of the rule its docstring states: mutual links between the lowest segment starting and the
lowest ending at each node, paths from their heads, cycles opened at their lowest segment,
polylines ordered by their first segment."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk.lines import chain


def _reference(start, end) -> list[list[int]]:
    m = len(start)
    from_node: dict[int, int] = {}
    to_node: dict[int, int] = {}
    for i in range(m):
        from_node.setdefault(int(start[i]), i)
        to_node.setdefault(int(end[i]), i)
    succ = [-1] * m
    for i in range(m):
        j = from_node.get(int(end[i]), -1)
        if j >= 0 and to_node[int(start[j])] == i:
            succ[i] = j
    has_pred = {j for j in succ if j >= 0}
    seen: set[int] = set()
    found = {}
    for i in range(m):
        if i in has_pred:
            continue
        nodes, j = [int(start[i])], i
        while j >= 0:
            seen.add(j)
            nodes.append(int(end[j]))
            j = succ[j]
        found[i] = nodes
    for i in range(m):
        if i in seen:
            continue
        nodes, j = [int(start[i])], i
        while True:
            seen.add(j)
            nodes.append(int(end[j]))
            j = succ[j]
            if j == i:
                break
        found[i] = nodes
    return [found[i] for i in sorted(found)]


def _segments(rng, n_paths, n_cycles, junctions):
    """Segments of random paths and cycles over distinct nodes, shuffled, plus ``junctions``
    extra segments from and to nodes already used (non-manifold nodes)."""
    pieces, node = [], 0
    for length in rng.integers(1, 30, n_paths):
        nodes = np.arange(node, node + length + 1)
        node += length + 1
        pieces.append(np.stack([nodes[:-1], nodes[1:]], axis=1))
    for length in rng.integers(1, 30, n_cycles):
        nodes = np.arange(node, node + length)
        node += length
        pieces.append(np.stack([nodes, np.roll(nodes, -1)], axis=1))
    segments = np.concatenate(pieces)
    segments = segments[rng.permutation(len(segments))]
    extra = rng.integers(0, node, (junctions, 2))
    segments = np.concatenate([segments, extra])
    segments = segments[rng.permutation(len(segments))]
    # nodes renumbered in a random order, so that node order says nothing about the chains
    relabel = rng.permutation(node)
    return relabel[segments[:, 0]].astype(np.int32), relabel[segments[:, 1]].astype(np.int32), node


@pytest.mark.parametrize("paths, cycles, junctions", [(40, 0, 0), (0, 30, 0), (50, 40, 0),
                                                       (60, 50, 25), (1, 1, 0)])
def test_polylines_are_the_reference_chains_in_order(paths, cycles, junctions):
    rng = np.random.default_rng(paths * 1000 + cycles * 10 + junctions)
    start, end, n_nodes = _segments(rng, paths, cycles, junctions)
    offsets, conn = chain.polylines(start, end, n_nodes)
    got = [conn[offsets[c] : offsets[c + 1]].tolist() for c in range(len(offsets) - 1)]
    assert got == _reference(start, end)
    assert offsets[0] == 0 and offsets[-1] == len(conn)
    # with scratch reused from a bigger call, the same
    work = np.full(2 * n_nodes + 5 * len(start), 7, np.int32)
    marks = np.ones(4 * len(start), np.bool_)
    links = np.full(8 * len(start) + 3, 9, np.int64)
    again = chain.polylines(start, end, n_nodes, work, marks, links)
    assert np.array_equal(again[0], offsets) and np.array_equal(again[1], conn)


def test_no_segments_no_polylines():
    offsets, conn = chain.polylines(np.zeros(0, np.int32), np.zeros(0, np.int32), 0)
    assert offsets.tolist() == [0] and len(conn) == 0


def test_polylines_write_into_the_start_of_given_arrays():
    rng = np.random.default_rng(5)
    start, end, n_nodes = _segments(rng, 30, 20, 5)
    offsets, conn = chain.polylines(start, end, n_nodes)
    room = np.full(len(start) + 9, -5, np.int64), np.full(2 * len(start) + 9, -5, np.int64)
    got = chain.polylines(start, end, n_nodes, out=room)
    assert all(np.shares_memory(g, r) and g.base is r for g, r in zip(got, room))
    assert np.array_equal(got[0], offsets) and np.array_equal(got[1], conn)


def test_drop_short_keeps_the_long_polylines_renumbered_and_appends_after_an_output():
    """Against a plain reference: polylines at least min_length long, their points renumbered
    in order of first use; appended after an output's ``first`` = (points, connectivity
    entries), node numbers and offsets are shifted by those."""
    rng = np.random.default_rng(11)
    start, end, n_nodes = _segments(rng, 40, 30, 0)
    offsets, conn = chain.polylines(start, end, n_nodes)
    points = rng.normal(size=(n_nodes, 3)).astype(np.float32)
    strength = rng.normal(size=n_nodes).astype(np.float32)
    lengths = [np.linalg.norm(np.diff(points[conn[a:b]].astype(float), axis=0), axis=1).sum()
               for a, b in zip(offsets[:-1], offsets[1:])]
    min_length = float(np.median(lengths))
    kept = [conn[a:b] for a, b, n in zip(offsets[:-1], offsets[1:], lengths) if n >= min_length]
    order = list(dict.fromkeys(int(p) for line in kept for p in line))
    local = {p: i for i, p in enumerate(order)}
    for first in ((0, 0), (17, 40)):
        room = (np.zeros(len(offsets) + 3, np.int64), np.zeros(len(conn) + 3, np.int64),
                np.zeros((n_nodes + 3, 3), np.float32), np.zeros(n_nodes + 3, np.float32))
        new_offsets, new_conn, new_points, new_strength = chain.drop_short(
            offsets, conn, points, strength, min_length, room, first
        )
        assert 0 < len(new_offsets) - 1 < len(offsets) - 1
        assert np.array_equal(new_points, points[order])
        assert np.array_equal(new_strength, strength[order])
        assert new_conn.tolist() == [first[0] + local[int(p)] for line in kept for p in line]
        sizes = np.cumsum([0] + [len(line) for line in kept])
        assert new_offsets.tolist() == (first[1] + sizes).tolist()


def test_arrays_too_short_for_the_output_are_a_clear_error():
    """The kernels write without bounds checks: given arrays too short are refused first."""
    start, end = np.array([0, 1], np.int32), np.array([1, 2], np.int32)
    with pytest.raises(ValueError, match=r"polylines: out\[1\] has room for 3 rows, 4 needed"):
        chain.polylines(start, end, 3, out=(np.empty(3, np.int64), np.empty(3, np.int64)))
    offsets, conn = chain.polylines(start, end, 3)  # one polyline of 3 nodes
    points, strength = np.zeros((3, 3), np.float32), np.zeros(3, np.float32)
    room = (np.empty(1, np.int64), np.empty(3, np.int64), np.empty((3, 3), np.float32),
            np.empty(3, np.float32))
    with pytest.raises(ValueError, match=r"drop_short: out\[0\] has room for 1 rows, 2 needed"):
        chain.drop_short(offsets, conn, points, strength, 0.0, room)
