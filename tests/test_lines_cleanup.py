"""Suggestive-contour clean-up: the default minimum polyline length drops the short loops real
scans are full of and keeps the lines of a smooth shape."""

from __future__ import annotations

import numpy as np
import pytest
from lines_fixtures import torus_distance

from fcvr_vtk.camera import Camera, volume_view
from fcvr_vtk.lines import SUGGESTIVE, LineExtractor

#: the window size at which "shorter than 3 pixels" is judged
VIEW_PX = 512
CAMERAS = [Camera(azimuth=30, elevation=20), Camera(azimuth=45, elevation=35)]


def polyline_points(poly, kind=SUGGESTIVE) -> list[np.ndarray]:
    off = np.asarray(poly.GetLines().GetOffsetsArray())
    conn = np.asarray(poly.GetLines().GetConnectivityArray())
    pts, kinds = np.asarray(poly.points, float), np.asarray(poly.cell_data["kind"])
    return [pts[conn[a:b]] for a, b, k in zip(off[:-1], off[1:], kinds) if k == kind]


def screen_lengths(poly, volume, camera) -> np.ndarray:
    """Projected length (pixels of a VIEW_PX² window) of each suggestive polyline: an
    independent pinhole projection of the view the renderer frames."""
    view = volume_view(camera, volume)
    forward = view.direction
    up = view.view_up - np.dot(view.view_up, forward) * forward
    up /= np.linalg.norm(up)
    right = np.cross(forward, up)
    half = np.tan(np.radians(view.view_angle) / 2)
    out = []
    for p in polyline_points(poly):
        rel = p - view.position
        depth = rel @ forward
        xy = np.stack([rel @ right, rel @ up], axis=1) / (depth[:, None] * half)
        px = xy * VIEW_PX / 2
        out.append(np.linalg.norm(np.diff(px, axis=0), axis=1).sum())
    return np.asarray(out)


def world_length(poly) -> float:
    return sum(np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in polyline_points(poly))


@pytest.mark.parametrize("camera", CAMERAS)
def test_the_default_keeps_the_torus_suggestive_contours(camera):
    ex = LineExtractor(torus_distance(64), 0.0)
    everything = world_length(ex.extract(camera, min_length=0))
    assert everything > 10
    assert world_length(ex.extract(camera)) >= 0.9 * everything


@pytest.mark.parametrize("camera", CAMERAS)
def test_the_default_removes_most_short_loops_on_a_real_ct(shared_data, camera):
    from fcvr_vtk.io import load

    volume = load(shared_data / "ct-head-64-dicom")
    ex = LineExtractor(volume, 500.0)
    raw = screen_lengths(ex.extract(camera, min_length=0), volume, camera)
    cleaned = screen_lengths(ex.extract(camera), volume, camera)
    short_before, short_after = (raw < 3).sum(), (cleaned < 3).sum()
    assert short_before > 20 and short_after <= 0.2 * short_before
    # what is kept is a subset: clean-up never moves or adds a line
    assert len(cleaned) < len(raw) and np.isin(np.round(cleaned, 6), np.round(raw, 6)).all()


def test_a_negative_minimum_length_is_a_clear_error():
    from fcvr_vtk import FcvrError

    ex = LineExtractor(torus_distance(32, 8, 4), 0.0)
    with pytest.raises(FcvrError, match="min_length"):
        ex.extract(Camera(), min_length=-1)
