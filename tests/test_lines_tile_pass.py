"""The per-view tile pass (crossings.tile_segments) finds a segment on every face that holds
one, whatever the face-cluster cull and the tile pass skip: checked face by face against an
independent numpy evaluation of n·v and κ_r at every vertex of the surface, on a noisy surface
(wide normal cones, lines through most tiles), mirrored and oblique grids and a strongly
non-cubic anisotropic box, from a perspective, a parallel and a close eye."""

from __future__ import annotations

import math

import numpy as np
import pytest
from orientation_grids import OBLIQUE, oblique_grids, reference, signed_permutation_grid
from test_lines_noise_scale import noisy_torus

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import KINDS, LineExtractor, crossings
from fcvr_vtk.lines import extract as extract_module
from fcvr_vtk.lines import view as view_module
from fcvr_vtk.lines.extract import FRONT_SLACK, MIN_ANGLE_DEG
from fcvr_vtk.lines.view import eye_of

MIRRORED = np.diag([-1.0, 1.0, 1.0])[[1, 0, 2]]  # a signed permutation with det −1


def _noisy_on(direction: np.ndarray, spacing) -> Volume:
    """The noisy torus's voxels on a grid along ``direction`` with voxels of ``spacing``."""
    torus = noisy_torus(20.0)
    return Volume(torus.array, spacing, torus.origin, direction)


def _volumes():
    return {
        # σ 0.6 mm: much of the noise left
        "noisy torus": (noisy_torus(20.0), 0.0, 0.6),
        "noisy torus, anisotropic": (_noisy_on(np.eye(3), (0.6, 1.0, 1.7)), 0.0, 0.6),
        "noisy torus, mirrored oblique": (
            _noisy_on(OBLIQUE["mirrored, 15 about (1, -2, 3)"], (1.0, 1.0, 1.0)), 0.0, 0.6
        ),
        "non-cubic box": (reference(), 0.0, None),
        "mirrored grid": (signed_permutation_grid(MIRRORED), 0.0, None),
        "oblique grid": (oblique_grids(OBLIQUE["25 about (1, 1, 0)"])[0], 0.0, None),
    }


@pytest.fixture(scope="module", params=list(_volumes()))
def extractor(request):
    volume, iso, sigma = _volumes()[request.param]
    return LineExtractor(volume, iso, sigma=sigma)


def _saddles(extractor) -> int:
    """Suggestive-contour faces the check must at least see: many on the noisy torus; the
    phantom of spheres has hardly any hyperbolic face."""
    surface = extractor.surface
    return 1000 if len(surface.suggestive_faces) > len(surface.faces) // 4 else 0


def _cameras(extractor):
    centre = extractor.surface.points.mean(axis=0).astype(float)
    radius = float(np.ptp(extractor.surface.points, axis=0).max())
    from vtkmodules.vtkRenderingCore import vtkCamera

    close = vtkCamera()  # inside the surface's bounding sphere: view vectors spread widely
    close.SetPosition(*(centre + [0.3 * radius, -0.6 * radius, 0.2 * radius]))
    close.SetFocalPoint(*centre)
    return [Camera(azimuth=30, elevation=20), Camera(azimuth=80, elevation=-10, parallel=True),
            close]


def _expected(surface, eye):
    """(faces with corners of both signs of n·v, candidate faces with corners of both signs
    of κ_r and one with n·v ≥ the front pre-test's bound), from every vertex, in numpy, with
    the kernels' arithmetic (float64 from the float32 data, the same operations in the same
    order, κ_r rounded to float32)."""
    e, sp = extract_module._view(eye)
    p, n, s = (a.astype(float) for a in (surface.points, surface.normals, surface.shape))
    x, y, z = (e[i] - sp * p[:, i] for i in range(3))
    nd = n[:, 0] * x + n[:, 1] * y + n[:, 2] * z
    dd = x * x + y * y + z * z
    near = nd / np.sqrt(dd) >= math.sin(math.radians(MIN_ANGLE_DEG)) - FRONT_SLACK
    wx, wy, wz = x - nd * n[:, 0], y - nd * n[:, 1], z - nd * n[:, 2]
    ww = wx * wx + wy * wy + wz * wz
    wsw = (s[:, 0] * wx * wx + s[:, 1] * wy * wy + s[:, 2] * wz * wz
           + 2 * (s[:, 3] * wx * wy + s[:, 4] * wx * wz + s[:, 5] * wy * wz))
    mean = (surface.k1.astype(float) + surface.k2.astype(float)) / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        kr = np.where(ww > crossings.W2_MIN * dd, wsw / ww, mean).astype(np.float32)

    def mixed(sign):
        corners = sign[surface.faces]
        return corners.any(axis=1) & ~corners.all(axis=1)

    candidate = np.zeros(len(surface.faces), bool)
    candidate[surface.suggestive_faces] = True
    radial = mixed(kr >= 0) & near[surface.faces].any(axis=1) & candidate
    return np.flatnonzero(mixed(nd >= 0)), np.flatnonzero(radial)


@pytest.mark.parametrize("kinds", [KINDS, ("contours",)])
def test_every_face_with_a_sign_change_carries_its_segment(extractor, kinds, monkeypatch):
    monkeypatch.setattr(view_module, "CULL_RUN", 16)  # the cull on runs of blocks, as at scale
    found = []
    original = crossings.tile_segments

    def recording(*args):
        nc, ns = original(*args)
        found.append((args[-5][:nc].copy(), args[-2][:ns].copy()))  # c_face, s_face
        return nc, ns

    monkeypatch.setattr(crossings, "tile_segments", recording)
    follow = extractor.clone()
    for camera in _cameras(extractor):
        found.clear()
        follow.extract(camera, kinds, threads=2)
        contour, suggestive = _expected(follow.surface, eye_of(camera, follow.volume))
        assert len(contour) > 100
        got = [np.sort(np.concatenate([f[i] for f in found])) for i in range(2)]
        assert np.array_equal(got[0], contour)
        if "suggestive" in kinds:
            assert len(suggestive) >= _saddles(follow)
            assert np.array_equal(got[1], suggestive)


def test_a_view_does_not_depend_on_the_views_before_it(extractor):
    """The work arrays are kept from view to view (extract._Scratch.buffer): after a view with
    more lines, one with fewer and one from the other side, every view's lines are a fresh
    extractor's, for either thread count."""
    from test_lines_robust import assert_same

    cameras = [*_cameras(extractor), Camera(azimuth=210, elevation=-40)]
    follow = extractor.clone()
    for threads in (2, 1):
        for camera in cameras + cameras[::-1]:
            fresh = extractor.clone().extract(camera, threads=threads)
            assert_same(fresh, follow.extract(camera, threads=threads))


@pytest.mark.parametrize("threads", [1, 2, 3])
@pytest.mark.parametrize("weight", [1000, 5 * extract_module.VIEW_PACKET, 10**7])
def test_the_tile_runs_cover_the_visited_tiles_once_largest_share_first(threads, weight):
    """The runs of the tile pass (extract._split_ids) cut the visited tiles into pieces of the
    guided shares' weights: every tile once, in order, the rooms adding up to the totals, each
    run's weight its share's to within a tile, and no run below a packet when split."""
    rng = np.random.default_rng(7)
    n = min(20_000, weight)
    tile_weight = rng.integers(1, 2 * (weight // n), n, endpoint=True)  # about ``weight`` in all
    faces, candidates = rng.integers(0, 40, (2, n))
    sums = np.cumsum(np.column_stack([tile_weight, faces, candidates]), axis=0)
    ids = np.sort(rng.choice(10**6, len(tile_weight), replace=False))
    shares = extract_module._guided_shares(int(sums[-1, 0]), threads)
    assert math.isclose(sum(shares), 1.0) and shares == sorted(shares, reverse=True)
    assert len(shares) % threads == 0 or len(shares) < threads
    if weight >= 10**7 and threads > 1:
        assert len(shares) == 3 * threads
    if weight < extract_module.VIEW_PACKET:  # too light to hand a second thread
        assert shares == [1.0]
    if len(shares) > 1:
        assert min(shares) * sums[-1, 0] >= extract_module.VIEW_PACKET
    parts, room = extract_module._split_ids(ids, sums, threads)
    assert len(parts) == len(shares)
    assert np.array_equal(np.concatenate(parts), ids)
    assert np.array_equal(np.sum(room, axis=0), sums[-1, 1:])
    at = np.cumsum([0, *map(len, parts)])
    got = np.diff(np.concatenate([[0], sums[at[1:] - 1, 0]]))
    assert np.all(np.abs(got - np.array(shares) * sums[-1, 0]) <= tile_weight.max())


def test_two_threads_split_a_big_tile_pass_in_three_rounds():
    assert extract_module._guided_shares(10**7, 2) == pytest.approx(
        [0.35, 0.35, 0.1, 0.1, 0.05, 0.05]
    )
    assert extract_module._guided_shares(10**7, 1) == [1.0]
    # a round too small for a packet stays in the first
    weight = 12 * extract_module.VIEW_PACKET
    assert extract_module._guided_shares(weight, 2) == pytest.approx([0.4, 0.4, 0.1, 0.1])


def _polylines(lines) -> tuple[np.ndarray, ...]:
    """(points, strength, offsets, connectivity, kind) of a lines PolyData."""
    from vtkmodules.util.numpy_support import vtk_to_numpy

    cells = lines.GetLines()
    return (np.asarray(lines.points).reshape(-1, 3), np.asarray(lines.point_data["strength"]),
            vtk_to_numpy(cells.GetOffsetsArray()), vtk_to_numpy(cells.GetConnectivityArray()),
            np.asarray(lines.cell_data["kind"]))


@pytest.mark.parametrize("threads", [2, 1])
def test_both_kinds_are_each_kind_alone_contours_first(extractor, threads):
    """The steps write the lines into one output in place (extract._Output), the suggestive
    contours after the contours: their point numbers follow the contours' points and their
    offsets the contours' connectivity."""
    follow = extractor.clone()
    for camera in _cameras(extractor):
        both = _polylines(follow.extract(camera, threads=threads))
        points, strength, offsets, conn, kind = _polylines(
            follow.extract(camera, "contours", threads=threads)
        )
        s_points, s_strength, s_offsets, s_conn, s_kind = _polylines(
            follow.extract(camera, "suggestive", threads=threads)
        )
        assert len(conn) > 100 and (len(s_conn) > 100 or not _saddles(follow))
        assert set(kind) == {0} and set(s_kind) <= {1}
        def joined(a, b):  # (no suggestive contours: their empty arrays have no dtype to keep)
            return np.concatenate([a, b]) if len(b) else a

        expected = (
            joined(points, s_points), joined(strength, s_strength),
            joined(offsets, s_offsets[1:] + len(conn)), joined(conn, s_conn + len(points)),
            joined(kind, s_kind),
        )
        for got, want in zip(both, expected):
            assert got.dtype == want.dtype and np.array_equal(got, want)


@pytest.mark.parametrize("threads", [2, 3])
def test_the_cull_on_runs_of_blocks_is_the_cull_of_all_of_them(extractor, threads, monkeypatch):
    """Runs of whole blocks, in order, covering every block, of about equal tiles; the cull on
    them gives what one run gives (each view after another view's: a run left out would keep
    the other view's answers)."""
    surface = extractor.surface
    monkeypatch.setattr(view_module, "CULL_RUN", 16)
    runs = view_module._block_runs(surface, threads)
    assert len(runs) == threads and runs[0][0] == 0 and runs[-1][1] == surface.n_blocks
    assert all(a[1] == b[0] for a, b in zip(runs[:-1], runs[1:]))
    tiles = [int(surface.tile_block_start[b] - surface.tile_block_start[a]) for a, b in runs]
    assert max(tiles) - min(tiles) <= 2 * np.diff(surface.tile_block_start).max()
    eyes = [extract_module._view(eye_of(c, extractor.volume)) for c in _cameras(extractor)]
    whole = [view_module.cluster_visibility(surface, e, sp) for e, sp in eyes]
    for (e, sp), expected in zip(eyes * 2, whole * 2):
        got = view_module.cluster_visibility(surface, e, sp, threads)
        assert all(np.array_equal(g, x) for g, x in zip(got, expected))
