"""Suggestive contours against an independent analytic computation (closed-form curvature of
the parametric surface, :mod:`analytic_suggestive`) on a torus and a wavy surface of
revolution: position, coverage and strength; and the strength's unit does not depend on the
box around the object."""

from __future__ import annotations

import numpy as np
import pytest
from analytic_suggestive import suggestive, torus, wavy_cylinder
from lines_fixtures import _grid, torus_distance
from scipy.spatial import cKDTree

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import SUGGESTIVE, LineExtractor
from fcvr_vtk.lines.compare import distance_to_lines, pieces
from fcvr_vtk.lines.view import eye_of

MAJOR, MINOR = 18.0, 8.0
MEAN, AMPLITUDE, PERIOD = 14.0, 4.0, 40.0
#: the wavy surface leaves the 64³ box at |z| = 31.5: compare away from those open edges
Z_MAX = 26.0
ANGLE = 5.0
#: tolerance (mm; voxels are 1 mm)
NEAR = 0.5


def wavy_volume(n: int = 64) -> Volume:
    (x, y, z), spacing, origin = _grid(n)
    rho = MEAN + AMPLITUDE * np.cos(2 * np.pi * z / PERIOD)
    return Volume.from_array((rho - np.hypot(x, y)).astype(np.float32), spacing, origin, order="xyz")


SHAPES = {
    "torus": (
        lambda: torus_distance(64, MAJOR, MINOR),
        lambda: torus(MAJOR, MINOR, 1200, 600),
        # half the diagonal of the torus's bounding box
        np.sqrt(2 * (2 * (MAJOR + MINOR)) ** 2 + (2 * MINOR) ** 2) / 2,
        [Camera(azimuth=45, elevation=35), Camera(azimuth=120, elevation=-50),
         Camera(azimuth=-20, elevation=40, parallel=True)],
    ),
    "wavy": (
        wavy_volume,
        lambda: wavy_cylinder(MEAN, AMPLITUDE, PERIOD, (-Z_MAX - 1, Z_MAX + 1), 1200, 600),
        None,  # the box cuts it
        [Camera(azimuth=30, elevation=20), Camera(azimuth=45, elevation=35),
         Camera(azimuth=10, elevation=10)],
    ),
}


@pytest.fixture(scope="module", params=list(SHAPES))
def shape(request):
    volume, patch, feature, views = SHAPES[request.param]
    return request.param, LineExtractor(volume(), 0.0), patch(), feature, views


def test_suggestive_contours_match_the_analytic_ones(shape):
    """Every view: the extracted lines lie on the analytic zeros of κ_r with D_ŵ κ_r > 0 and
    n·v ≥ sin θ_c, cover them, and carry their strength D_ŵ κ_r · ℓ²."""
    name, extractor, patch, feature, views = shape
    ell = extractor.surface.feature_size
    if feature is not None:
        assert abs(ell - feature) <= 0.01 * feature
    total = 0
    for camera in views:
        eye = eye_of(camera, extractor.volume)
        lines = extractor.extract(camera, kinds="suggestive", min_angle_deg=ANGLE, min_strength=0)
        a, b = pieces(lines, SUGGESTIVE)
        points = np.asarray(lines.points, float)
        strength = np.asarray(lines.point_data["strength"], float)
        inner = np.abs(points[:, 2]) < Z_MAX
        points, strength = points[inner], strength[inner]
        ref, ref_nv, ref_dw = suggestive(patch, eye, ANGLE)
        ref_dw = ref_dw * ell**2
        rising = ref_dw > 0
        assert rising.sum() > 100, f"{name} {camera}: the view has suggestive contours"
        dist, nearest = cKDTree(ref[rising]).query(points)
        assert len(points) > 10 and (dist <= NEAR).mean() >= 0.9, f"{name} {camera}: position"
        clear = rising & (ref_dw > 0.5) & (ref_nv > np.sin(np.radians(ANGLE + 3)))
        covered = distance_to_lines(ref[clear], lines, 0.05, SUGGESTIVE) <= NEAR
        assert covered.mean() >= 0.95, f"{name} {camera}: coverage {covered.mean():.3f}"
        ratio = strength / ref_dw[rising][nearest]
        assert 0.9 <= np.median(ratio) <= 1.1, f"{name} {camera}: strength {np.median(ratio):.3f}"
        total += len(a)
    assert total > 50


def test_the_strength_unit_does_not_depend_on_the_box():
    """The same torus (the same samples) in a 64³ and a 96³ box, seen alike (parallel
    projection: the eye's distance, which follows the box, does not matter): the same strengths
    (with ℓ from the box they differed by 2.3x)."""
    camera = Camera(azimuth=45, elevation=35, parallel=True)
    medians = []
    for n in (64, 96):
        lines = LineExtractor(torus_distance(n, MAJOR, MINOR), 0.0).extract(
            camera, kinds="suggestive", min_angle_deg=ANGLE, min_strength=0
        )
        medians.append(float(np.median(np.asarray(lines.point_data["strength"]))))
    assert medians[0] > 0 and abs(medians[1] / medians[0] - 1) <= 0.01, medians
