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
