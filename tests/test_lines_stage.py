"""The view-independent stage: the warm-up compiles what a scan needs, the phase clock, and the
parallel edge table against an independent reference, for any number of threads."""

from __future__ import annotations

import numpy as np
from lines_fixtures import torus_distance

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import LineExtractor, derivatives, mesh, noise, surface, tiles
from fcvr_vtk.lines.warmup import warm_up


def _signatures() -> dict[str, int]:
    kernels = {}
    for module in (derivatives, mesh, noise, surface, tiles):
        for name, value in vars(module).items():
            if hasattr(value, "signatures") and hasattr(value, "py_func"):
                kernels[f"{module.__name__}.{name}"] = len(value.signatures)
    return kernels


def test_warm_up_compiles_the_kernels_a_read_only_scan_uses():
    """Scans loaded through SimpleITK are read-only arrays, a different numba type from the
    warm-up's writable ones: the first isovalue on a real scan compiled three voxel kernels
    (seconds) until the stage handed every kernel read-only voxels."""
    warm_up()
    before = _signatures()
    torus = torus_distance(24, 7.0, 3.0)
    field = np.clip(40 * torus.array + 100, 0, 250).astype(np.int16)
    field.flags.writeable = False
    ex = LineExtractor(Volume(field, torus.spacing, torus.origin), 100.0, threads=2)
    ex.extract(Camera(azimuth=30, elevation=20))
    grown = {k: n - before.get(k, 0) for k, n in _signatures().items() if n != before.get(k, 0)}
    assert grown == {}


def test_phases_cover_the_stage():
    ex = LineExtractor(torus_distance(32, 9.0, 4.0), 0.0)
    phases = ex.surface.phases
    assert list(phases)[:2] == ["checks", "flying edges"]
    wall = sum(w for w, _ in phases.values())
    assert 0 < wall <= ex.surface.seconds
    assert all(w >= 0 and c >= 0 for w, c in phases.values())


def _edge_table_reference(faces: np.ndarray):
    """The edge table by a stable lexicographic sort of all sides (numpy only)."""
    n = len(faces)
    a, b = faces, np.roll(faces, -1, axis=1)  # side j: vertex j to vertex j + 1
    lo, hi = np.minimum(a, b).ravel(), np.maximum(a, b).ravel()
    sides = np.arange(3 * n)
    order = np.lexsort((sides, hi, lo))
    lo, hi, sides = lo[order], hi[order], sides[order]
    first = np.r_[True, (lo[1:] != lo[:-1]) | (hi[1:] != hi[:-1])]
    number = np.cumsum(first) - 1
    edges = np.stack([lo[first], hi[first]], 1)
    face_edges = np.empty(3 * n, np.int64)
    face_edges[sides] = number
    starts = np.flatnonzero(first)
    second = np.minimum(starts + 1, len(sides) - 1)
    lone = np.r_[starts[1:], len(sides)] - starts == 1
    pair = np.stack([sides[starts] // 3, np.where(lone, sides[starts], sides[second]) // 3], 1)
    return edges, face_edges.reshape(n, 3), pair


def test_edge_table_matches_a_sort_for_any_threads():
    """Random triangles (edges shared by one, two or more of them, vertices unused) against a
    plain sort, on 1 to 4 threads (several face packets and vertex ranges)."""
    rng = np.random.default_rng(7)
    faces = rng.integers(0, 40_000, (300_000, 3)).astype(np.int32)
    want = _edge_table_reference(faces)
    for threads in (1, 2, 3, 4):
        got = mesh.edges(faces, 40_001, threads)
        for g, w in zip(got, want):
            assert np.array_equal(g, w), threads


def test_surface_edge_table_matches_a_sort():
    s = LineExtractor(torus_distance(48, 14.0, 6.0), 0.0, threads=2).surface
    for g, w in zip((s.edges, s.face_edges, s.edge_faces), _edge_table_reference(s.faces)):
        assert np.array_equal(g, w)
    # a closed surface: every edge has two distinct triangles
    assert (s.edge_faces[:, 0] != s.edge_faces[:, 1]).all()


def test_counting_order_is_the_stable_sort_for_any_threads():
    rng = np.random.default_rng(3)
    key = rng.integers(0, 5_000, 200_000)
    key[::7] = 4_999  # a crowded bucket, and keys 5000…5099 never used
    want = np.argsort(key, kind="stable")
    for threads in (1, 2, 3):
        order, start = mesh.counting_order(key, 5_100, threads)
        assert np.array_equal(order, want), threads
        assert np.array_equal(start, np.searchsorted(key[want], np.arange(5_101))), threads
