"""The view-independent stage: the warm-up compiles what a scan needs, the phase clock, and the
parallel edge table against an independent reference, for any number of threads."""

from __future__ import annotations

import dataclasses
import os

import numpy as np
import pytest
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


def test_cones_and_spheres_match_a_numpy_reference():
    """Each block's and each tile's normal cone (axis the mean vertex normal of its faces'
    corners, cos α the least n·axis) and bounding sphere (centre the mean corner, radius the
    farthest corner + 1e-4), both levels from one walk, against numpy per range."""
    s = LineExtractor(torus_distance(48, 14.0, 6.0), 0.0, threads=2).surface
    levels = (
        (s.block_start, s.cone_axis, s.cone_cos, s.sphere_center, s.sphere_radius),
        (s.tiles.start, s.tile_cone_axis, s.tile_cone_cos, s.tile_sphere_center,
         s.tile_sphere_radius),
    )
    for start, axis, cos, center, radius in levels:
        assert len(start) > 8 and len(axis) == len(start) - 1
        for r in range(len(start) - 1):
            corners = s.faces[start[r] : start[r + 1]].ravel()
            n, p = s.normals[corners].astype(float), s.points[corners].astype(float)
            mean = n.sum(0) / np.linalg.norm(n.sum(0))
            assert np.allclose(axis[r], mean, rtol=0, atol=1e-9)
            assert np.isclose(cos[r], (n @ mean).min(), rtol=0, atol=1e-9)
            assert np.allclose(center[r], p.mean(0), rtol=0, atol=1e-9)
            far = np.linalg.norm(p - p.mean(0), axis=1).max()
            assert np.isclose(radius[r], far + 1e-4, rtol=0, atol=1e-9)
    assert (s.tile_cone_cos > s.tile_cone_cos.min()).any()  # not all degenerate


def _arrays(s: surface.IsoSurface) -> list[np.ndarray]:
    return [x for _, x in _named_arrays(s)]


def _nan_sphere() -> Volume:
    """A sphere with a block of NaN voxels across its surface: faces are dropped."""
    axis = np.arange(48) - 23.5
    z, y, x = np.meshgrid(axis, axis, axis, indexing="ij")
    field = (15 - np.sqrt(x * x + y * y + z * z)).astype(np.float32)
    field[20:26, 20:30, 30:36] = np.nan
    return Volume(field)


def test_the_surface_is_bitwise_the_same_for_any_threads(monkeypatch):
    """Packets small enough that every pass is split, on 1 to 4 threads: a surface every vertex
    of which is valid (renumbered on one thread beside the derivatives) and one with faces
    dropped next to NaN voxels (sorted and renumbered again after them)."""
    from fcvr_vtk.lines import parallel

    def small(n, threads, min_size=64, per_thread=parallel.PER_THREAD):
        return parallel.packets(n, threads, min_size, per_thread)

    for module in (surface, derivatives, mesh):
        monkeypatch.setattr(module, "packets", small)
    sorts = []
    original = surface._sorted_faces

    def counted(*args):
        sorts.append(bool(args[2].all()))
        return original(*args)

    monkeypatch.setattr(surface, "_sorted_faces", counted)
    cases = ((torus_distance(40, 12.0, 5.0), [True]), (_nan_sphere(), [True, False]))
    for volume, want_sorts in cases:
        first = None
        for threads in (1, 2, 3, 4):
            sorts.clear()
            s = surface.build_surface(volume, 0.0, threads, sigma=1.0)
            assert sorts == want_sorts, threads
            if first is None:
                first = _arrays(s)
                # the kept faces only, their vertices numbered in order of first use
                assert len(s.faces) > 1000 and np.isfinite(s.normals).all()
                used, first_use = np.unique(s.faces.ravel(), return_index=True)
                assert np.array_equal(used, np.arange(len(s.points)))
                assert (np.diff(first_use) > 0).all()
                continue
            for a, b in zip(first, _arrays(s)):
                assert a.dtype == b.dtype and np.array_equal(a, b), threads


def test_aside_runs_beside_the_pool_and_returns_its_result():
    """With two threads the task runs while the pool's other thread takes the caller's packets
    (it waits for one of them); with one it runs when its result is asked for."""
    import threading

    from fcvr_vtk.lines.parallel import aside, map_ordered

    seen = threading.Event()
    wait = aside(lambda: seen.wait(5) and "done", 2)
    map_ordered(lambda i: seen.set() if i == 3 else None, range(6), 2)
    assert wait() == "done"
    calls = []
    later = aside(lambda: calls.append(1) or len(calls), 1)
    assert calls == [] and later() == 1


def test_graph_runs_each_task_after_those_it_waits_for_highest_rank_first():
    """A diamond of tasks on 1 to 4 threads: none starts before those it waits for end; a free
    thread takes the ready task of highest rank; one thread runs them in the order added; a
    task's exception is raised by run and what waits for it never runs."""
    import threading
    import time

    from fcvr_vtk.lines.parallel import Graph

    for threads in (1, 2, 3, 4):
        log, lock = [], threading.Lock()

        def task(name, pause=0.0):
            def run():
                with lock:
                    log.append(("start", name))
                time.sleep(pause)
                with lock:
                    log.append(("end", name))

            return run

        graph = Graph()
        top = graph.add(task("top", 0.01))
        left = graph.add(task("left", 0.02), [top], rank=1)
        right = graph.add(task("right"), [top])
        graph.add(task("bottom"), [left, right])
        runner = threading.Thread(target=graph.run, args=(threads,), daemon=True)
        runner.start()
        runner.join(10)  # a broken graph may wait forever: fail instead
        assert not runner.is_alive(), threads
        position = {event: i for i, event in enumerate(log)}
        assert len(position) == 8, threads
        for before, after in [("top", "left"), ("top", "right"), ("left", "bottom"),
                              ("right", "bottom")]:
            assert position[("end", before)] < position[("start", after)], (threads, log)
        if threads == 1:
            assert [n for kind, n in log if kind == "start"] == ["top", "left", "right", "bottom"]

    order = []
    graph = Graph()
    graph.add(lambda: time.sleep(0.3), rank=9)  # holds one of the two threads
    graph.add(lambda: order.append("low"), rank=0)
    graph.add(lambda: order.append("high"), rank=1)
    graph.run(2)
    assert order == ["high", "low"]

    ran = []
    graph = Graph()
    failing = graph.add(lambda: 1 / 0)
    graph.add(lambda: ran.append("after"), [failing])
    for threads in (1, 2):
        with pytest.raises(ZeroDivisionError):
            graph.run(threads)
    assert ran == []
    with pytest.raises(ValueError):
        graph.add(lambda: None, [5])


def _huge_page_advised() -> list[tuple[int, int]]:
    """The address ranges of this process marked for transparent huge pages (``hg``)."""
    ranges, span = [], None
    with open("/proc/self/smaps") as smaps:
        for line in smaps:
            head = line.split(maxsplit=1)[0]
            if "-" in head and not head.endswith(":"):
                span = tuple(int(x, 16) for x in head.split("-"))
            elif head == "VmFlags:" and " hg" in f" {line.split(':', 1)[1]}":
                ranges.append(span)
    return ranges


@pytest.mark.skipif(
    not (
        os.path.exists("/sys/kernel/mm/transparent_hugepage/enabled")
        and np._core.multiarray._get_madvise_hugepage()
    ),
    reason="a Linux kernel with transparent huge pages, and numpy asking for them (it may be "
    "told not to)",
)
def test_the_big_surface_arrays_are_on_memory_advised_for_huge_pages():
    """Every array of 4 MiB or more of a built surface lies in memory advised for huge pages
    before it was touched (numpy's allocations; numba's are not: faces, the suggestive
    candidates and the foreign vertices of the tiles once were, 4 KiB pages where THP is
    ``madvise``)."""
    period = 16.0
    axis = np.arange(112, dtype=np.float32) * (2 * np.pi / period)
    z, y, x = np.meshgrid(axis, axis, axis, indexing="ij")
    gyroid = np.sin(x) * np.cos(y) + np.sin(y) * np.cos(z) + np.sin(z) * np.cos(x)
    s = surface.build_surface(Volume(gyroid.astype(np.float32)), 0.0, 2)
    advised = _huge_page_advised()
    checked = set()
    for name, array in _named_arrays(s):
        if array.nbytes < 1 << 22:
            continue
        start = array.__array_interface__["data"][0]
        # numpy advises from the first page boundary after the start (a whole page on when
        # the start is page-aligned, as a heap allocation can be) to the end
        lo, hi = (start // 4096 + 1) * 4096, (start + array.nbytes) // 4096 * 4096
        covered = sum(max(0, min(b, hi) - max(a, lo)) for a, b in advised)
        assert covered == hi - lo, name
        checked.add(name)
    assert {"faces", "edges", "face_edges", "edge_faces", "shape", "suggestive_faces"} <= checked


def _named_arrays(s: surface.IsoSurface) -> list[tuple[str, np.ndarray]]:
    fields = [(f.name, getattr(s, f.name)) for f in dataclasses.fields(s)]
    parts = [(f"tiles.{f.name}", getattr(s.tiles, f.name)) for f in dataclasses.fields(s.tiles)]
    return [(n, x) for n, x in fields + parts if isinstance(x, np.ndarray)]
