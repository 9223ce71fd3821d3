"""Suggestive-contour clean-up: the defaults (σ from the noise level, a minimum polyline length)
drop the short loops real scans are full of and keep the lines of a smooth shape. "Before" is the
old default: derivatives at one voxel and every polyline (fcvr_vtk.bench.lines_cleanup)."""

from __future__ import annotations

import numpy as np
import pytest
from lines_fixtures import torus_distance, total_length

from fcvr_vtk.bench.lines_cleanup import SHORT_PX, before_after, screen_lengths
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import SUGGESTIVE, LineExtractor

CAMERAS = [Camera(azimuth=30, elevation=20), Camera(azimuth=45, elevation=35)]


@pytest.fixture(scope="module")
def embedded_ct():
    """The embedded abdomen CT (resources/, so on every CI machine) at the bone isovalue."""
    from fcvr_vtk.io import load
    from fcvr_vtk.samples import sample_path

    return load(sample_path("ct-abdomen"))


@pytest.mark.parametrize("camera", CAMERAS)
def test_the_default_keeps_the_torus_suggestive_contours(camera):
    before, after, _, _ = before_after(torus_distance(64), 0.0, camera)
    everything = total_length(before, SUGGESTIVE)
    assert everything > 10
    assert total_length(after, SUGGESTIVE) >= 0.9 * everything


@pytest.mark.parametrize("camera", CAMERAS)
def test_the_default_removes_most_short_loops_on_a_real_ct(embedded_ct, camera):
    """At least 80 % of the suggestive polylines shorter than 3 pixels (512² view) go."""
    before, after, sigma_before, sigma_after = before_after(embedded_ct, 220.0, camera)
    assert sigma_after > sigma_before  # the noise-level rule widened σ on the real scan
    raw = screen_lengths(before, embedded_ct, camera)
    cleaned = screen_lengths(after, embedded_ct, camera)
    short_before, short_after = (raw < SHORT_PX).sum(), (cleaned < SHORT_PX).sum()
    assert short_before > 20 and short_after <= 0.2 * short_before


def test_the_minimum_length_only_removes_lines(embedded_ct):
    """At one σ, the minimum length keeps a subset of the polylines: it never moves or adds one."""
    ex = LineExtractor(embedded_ct, 220.0)
    camera = CAMERAS[0]
    every = screen_lengths(ex.extract(camera, min_length=0), embedded_ct, camera)
    kept = screen_lengths(ex.extract(camera), embedded_ct, camera)
    assert len(kept) < len(every) and np.isin(np.round(kept, 6), np.round(every, 6)).all()
    assert kept.min() >= SHORT_PX


def test_a_negative_minimum_length_is_a_clear_error():
    from fcvr_vtk import FcvrError

    ex = LineExtractor(torus_distance(32, 8, 4), 0.0)
    with pytest.raises(FcvrError, match="min_length"):
        ex.extract(Camera(), min_length=-1)
