"""The crossed edges of a view's segments are numbered in order of first use
(crossings.number): against a plain reference, with its scratch reused from call to call as the
extractor reuses it, whatever the node table held before."""

from __future__ import annotations

import numpy as np

from fcvr_vtk.lines import crossings


def _reference(start: np.ndarray, end: np.ndarray):
    node: dict[int, int] = {}
    first, last = [], []
    for a, b in zip(start.tolist(), end.tolist()):
        first.append(node.setdefault(a, len(node)))
        last.append(node.setdefault(b, len(node)))
    return np.array(list(node), np.int32), np.array(first, np.int32), np.array(last, np.int32)


def _segments(rng, n_edges: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    # edges on either side of the bit words' boundaries and the last edge, each used by one or
    # more segments, among random ones
    edges = np.concatenate([[0, 63, 64, 127, 128, n_edges - 1], rng.integers(0, n_edges, m)])
    pairs = rng.choice(edges, size=(m, 2))
    return pairs[:, 0].astype(np.int32), pairs[:, 1].astype(np.int32)


def test_edges_are_numbered_in_order_of_first_use_call_after_call():
    rng = np.random.default_rng(3)
    n_edges = 1000
    node_of = np.full(n_edges, 12345, np.int32)  # whatever it held: it is read only once written
    seen = np.zeros((n_edges + 63) >> 6, np.uint64)
    for m in (300, 40, 700, 1):
        start, end = _segments(rng, n_edges, m)
        node_edge = np.empty(2 * m, np.int32)
        first, last = np.empty(m, np.int32), np.empty(m, np.int32)
        count = crossings.number(start, end, node_of, seen, node_edge, first, last)
        edges, want_first, want_last = _reference(start, end)
        assert count == len(edges)
        assert np.array_equal(node_edge[:count], edges)
        assert np.array_equal(first, want_first) and np.array_equal(last, want_last)
        assert not seen.any()  # left all 0 for the next call


def test_no_segments_no_nodes():
    seen = np.zeros(2, np.uint64)
    empty = np.zeros(0, np.int32)
    got = crossings.number(empty, empty, np.zeros(100, np.int32), seen, empty, empty, empty)
    assert got == 0 and not seen.any()
