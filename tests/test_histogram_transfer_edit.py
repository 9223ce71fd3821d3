"""The histogram under the isovalue and transfer-function editors, and the editors' point edits,
against slow obvious references."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.histogram import value_histogram
from fcvr_vtk.transfer_edit import insert_point, move_point, remove_point, shift_points, value_at


def test_integer_histogram_has_one_bin_per_value_with_its_count():
    rng = np.random.default_rng(1)
    a = rng.integers(-20, 40, size=(9, 10, 11)).astype(np.int16)
    h = value_histogram(Volume.from_array(a), bins=256)
    values, counts = np.unique(a, return_counts=True)
    assert np.allclose(h.centers, np.arange(a.min(), a.max() + 1))
    expected = dict(zip(values.tolist(), counts.tolist()))
    assert [expected.get(int(v), 0) for v in h.centers] == h.counts.tolist()


def test_wide_or_float_histogram_matches_a_slow_binning_and_skips_nan():
    rng = np.random.default_rng(2)
    a = rng.normal(100.0, 300.0, size=(20, 21, 22)).astype(np.float32)
    a[0, 0, :5] = np.nan
    h = value_histogram(Volume.from_array(a), bins=64)
    finite = a[np.isfinite(a)].astype(np.float64)
    lo, hi = finite.min(), finite.max()
    index = np.minimum(((finite - lo) / (hi - lo) * 64).astype(int), 63)  # the top value: last bin
    slow = np.bincount(index, minlength=64)
    assert h.total == finite.size and len(h.counts) == 64
    assert np.abs(h.counts - slow).max() <= 1  # a value on an edge may fall either side in float
    assert h.edges[0] == lo and h.edges[-1] == pytest.approx(hi)
    assert np.allclose(h.log_counts, np.log10(1 + h.counts))


def test_large_scan_is_counted_in_slabs_without_losing_voxels(monkeypatch):
    import fcvr_vtk.histogram as hist

    a = np.arange(96 * 40 * 3, dtype=np.int32).reshape(3, 40, 96) % 500
    whole = value_histogram(Volume.from_array(a), bins=100)
    monkeypatch.setattr(hist, "_CHUNK", 1000)
    slabs = value_histogram(Volume.from_array(a), bins=100)
    assert slabs.total == a.size and np.array_equal(slabs.counts, whole.counts)
    assert np.array_equal(whole.counts, np.histogram(a, bins=whole.edges)[0])


def test_all_nan_volume_gives_an_empty_histogram():
    h = value_histogram(Volume.from_array(np.full((4, 4, 4), np.nan, np.float32)))
    assert h.total == 0


POINTS = ((-1000.0, 0.0), (-200.0, 0.0), (100.0, 0.03), (400.0, 0.0))


def test_shift_moves_every_point_by_the_offset():
    shifted = shift_points(POINTS, 250.0)
    assert [p[0] - q[0] for p, q in zip(shifted, POINTS)] == [250.0] * 4
    assert [p[1:] for p in shifted] == [p[1:] for p in POINTS]


def test_inserted_point_keeps_the_function_until_moved():
    new, i = insert_point(POINTS, -50.0)
    assert i == 2 and new[i] == (-50.0, pytest.approx(0.015))
    for v in np.linspace(-1100, 500, 37):
        assert value_at(new, v) == pytest.approx(value_at(POINTS, v))
    colored, j = insert_point(((0.0, 1.0, 0.0, 0.0), (10.0, 0.0, 0.0, 1.0)), 2.5)
    assert j == 1 and colored[1] == pytest.approx((2.5, 0.75, 0.0, 0.25))


def test_moved_point_stays_between_its_neighbours_and_in_unit_range():
    moved = move_point(POINTS, 2, 1000.0, (3.0,))
    assert moved[2] == (400.0, 1.0)
    moved = move_point(POINTS, 0, -5000.0, (-1.0,))
    assert moved[0] == (-5000.0, 0.0)  # the first point may go anywhere below the second
    assert [p[0] for p in move_point(POINTS, 1, -3000.0)] == [-1000.0, -1000.0, 100.0, 400.0]


def test_remove_keeps_at_least_two_points():
    assert remove_point(POINTS, 1) == (POINTS[0], POINTS[2], POINTS[3])
    two = POINTS[:2]
    assert remove_point(two, 0) == two


def test_wide_integer_histogram_counts_per_value_then_bins_as_numpy():
    rng = np.random.default_rng(3)
    a = rng.normal(0, 700, size=(12, 30, 31)).astype(np.int16)  # thousands of values, 256 bins
    h = value_histogram(Volume.from_array(a))
    assert len(h.counts) == 256 and h.edges[0] == a.min() and h.edges[-1] == a.max()
    assert np.array_equal(h.counts, np.histogram(a, bins=h.edges)[0])
