"""The crossing points of suggestive contours (crossings.suggestive_nodes) take the gradients of
a node's two triangles straight from its two segments where its edge is a side of exactly two
triangles (mesh.irregular_edges marks the others): the lines are bitwise those of the
general path, which reads the edge's triangles, on closed surfaces, on surfaces cut open by NaN
voxels and on a real CT."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import sphere_distance
from test_lines_noise_scale import noisy_torus
from test_lines_robust import assert_same

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import LineExtractor, mesh


def _irregular(face_edges: np.ndarray, n_edges: int) -> np.ndarray:
    out = mesh.irregular_edges(face_edges, n_edges)
    return np.unpackbits(out, bitorder="little")[:n_edges].astype(bool)


def test_irregular_edges_are_those_not_shared_by_exactly_two_triangles():
    # two triangles on edge 0; a fin of three on edge 5; edge 9 in one triangle only; edge 11
    # in none (an edge number no side uses)
    face_edges = np.array(
        [[0, 1, 2], [0, 3, 4], [5, 6, 7], [5, 8, 6], [5, 7, 8], [9, 10, 10]], np.int32
    )
    got = _irregular(face_edges, 12)
    sides = np.bincount(face_edges.ravel(), minlength=12)
    assert np.array_equal(got, sides != 2)
    assert got.tolist() == [
        False, True, True, True, True, True, False, False, False, True, False, True
    ]


def _nan_slab_sphere() -> Volume:
    a = sphere_distance(48).array.copy()
    a[:, :, 20:24] = np.nan  # the sphere cut open: the faces next to the slab are dropped
    return Volume(a)


def _cases():
    return {
        "noisy torus": (noisy_torus(20.0), 0.0, 0.6),
        "sphere cut by NaN voxels": (_nan_slab_sphere(), 0.0, None),
    }


@pytest.mark.parametrize("name", list(_cases()))
def test_the_two_segment_gradients_give_the_lines_of_the_edge_triangles(name):
    volume, iso, sigma = _cases()[name]
    cameras = [Camera(azimuth=30, elevation=20), Camera(azimuth=200, elevation=-35)]
    fast = LineExtractor(volume, iso, sigma=sigma)
    general = LineExtractor(volume, iso, sigma=sigma)
    general.extract(cameras[0])
    surface = general.surface
    marked = _irregular(surface.face_edges, len(surface.edges))
    sides = np.bincount(surface.face_edges.ravel(), minlength=len(surface.edges))
    assert np.array_equal(marked, sides != 2)
    # the closed torus has no irregular edge, so every node with two segments takes the
    # shortcut; the cut sphere has a boundary
    assert (marked.sum() == 0) == (name == "noisy torus")
    general.surface.irregular_edges[:] = 0xFF  # every edge irregular: the general path everywhere
    for camera in cameras:
        lines = fast.extract(camera)
        assert lines.n_points > 100
        assert_same(lines, general.extract(camera))


def test_a_real_ct_with_the_shortcut_has_the_general_paths_lines(shared_data):
    from fcvr_vtk.io import load

    ct = load(shared_data / "ct-head-64-dicom")
    camera = Camera(azimuth=30, elevation=10)
    fast = LineExtractor(ct, 500.0)
    general = LineExtractor(ct, 500.0)
    general.extract(camera)
    general.surface.irregular_edges[:] = 0xFF
    lines = fast.extract(camera, kinds="suggestive")
    assert lines.n_points > 100
    assert_same(lines, general.extract(camera, kinds="suggestive"))
