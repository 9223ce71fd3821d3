"""Importance map: dilation against scikit-image, motion-adapted footprints, reset rules."""

from __future__ import annotations

import numpy as np
import pytest
from skimage.morphology import dilation as sk_dilation

from fcvr_vtk.sampling import ImportanceMap, dilate, dilate_motion, important_pixels
from fcvr_vtk.sampling.importance import JUMP_FRACTION, dilate_footprint, motion_segments
from fcvr_vtk.sampling.statistics import CORRECTED, HIGH, LOW, NO_RAY, adaptive_stats, classify_rays


@pytest.mark.parametrize("k", [0, 3, 5, 7])
def test_dilation_grows_one_pixel_to_k_by_k(k: int) -> None:
    mask = np.zeros((21, 17), bool)
    mask[10, 8] = True
    out = dilate(mask, k)
    rows, cols = np.nonzero(out)
    side = max(k, 1)
    assert out.sum() == side * side
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (
        10 - side // 2, 10 + side // 2, 8 - side // 2, 8 + side // 2
    )
    if k == 0:
        assert np.array_equal(out, mask) and out is not mask


def test_dilation_matches_scikit_image_at_the_border() -> None:
    rng = np.random.default_rng(3)
    mask = rng.random((40, 31)) > 0.97
    mask[0, 0] = mask[-1, -1] = True

    def reference(m, footprint):  # scikit-image reflects at the border: pad with False instead
        return sk_dilation(np.pad(m, 10), footprint)[10:-10, 10:-10]

    for k in (3, 5, 7):
        assert np.array_equal(dilate(mask, k), reference(mask, np.ones((k, k), bool)))
    footprint = np.zeros((5, 9), bool)
    footprint[2, :] = footprint[:, 6] = True
    # ours shifts the mask by each offset (a Minkowski sum); scikit-image takes the maximum over
    # the footprint, i.e. the sum with the reflected footprint
    assert np.array_equal(
        dilate_footprint(mask, footprint), reference(mask, footprint[::-1, ::-1])
    )
    with pytest.raises(ValueError, match="0 or odd"):
        dilate(mask, 4)


def test_threshold_is_strict() -> None:
    alpha = np.array([[0.0, 0.05, 0.0501, 1.0]])
    assert important_pixels(alpha, 0.05).tolist() == [[False, False, True, True]]


def _square(cx: float, cy: float, half: float) -> np.ndarray:
    return np.array([[cx + sx * half, cy + sy * half] for sx in (-1, 1) for sy in (-1, 1)])


def test_motion_adapted_dilation() -> None:
    mask = np.zeros((64, 64), bool)
    mask[32, 32] = True
    before = _square(32, 32, 10)
    # zooming out: the picture shrinks into what was important, no dilation
    assert motion_segments(before, _square(32, 32, 8)) is None
    assert np.array_equal(dilate_motion(mask, before, _square(32, 32, 8), 5), mask)
    # panning right by 6 px: the 3x3 box swept 6 px to the right, not to the left
    out = dilate_motion(mask, before, before + [6, 0], 3)
    rows, cols = np.nonzero(out)
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (31, 33, 31, 39)
    # a turn about the centre: the corners move both ways, so does the footprint
    turned = before.copy()
    turned[:, 0] += np.where(turned[:, 1] < 32, 4, -4)  # top right, bottom left: a shear
    rows, cols = np.nonzero(dilate_motion(mask, before, turned, 0))
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (32, 32, 28, 36)
    # standing still: the plain k x k box
    assert np.array_equal(dilate_motion(mask, before, before, 5), dilate(mask, 5))


def test_importance_resets_on_resize_scene_change_and_camera_jump() -> None:
    corners = _square(48, 48, 20)
    alpha = np.zeros((96, 96))
    alpha[40:50, 40:50] = 0.5
    imap = ImportanceMap(0.05, dilation=3, motion=False)
    assert imap.for_frame((96, 96), "look", corners) is None and imap.last_reset == "first frame"
    imap.observe(alpha, (96, 96), "look", corners)
    kept = imap.for_frame((96, 96), "look", corners + 2)
    assert imap.last_reset == "" and kept.sum() == 12 * 12 and kept[39:51, 39:51].all()
    assert imap.for_frame((128, 96), "look", corners) is None and imap.last_reset == "resize"
    assert imap.for_frame((96, 96), "other tf", corners) is None
    assert imap.last_reset == "scene change"
    jump = JUMP_FRACTION * 96 + 1
    assert imap.for_frame((96, 96), "look", corners + [jump, 0]) is None
    assert imap.last_reset == "camera jump"
    imap.reset()
    assert imap.for_frame((96, 96), "look", corners) is None


def test_statistics_count_significant_pixels() -> None:
    rgba = np.zeros((1, 5, 4), np.uint8)
    rgba[0, :, 3] = 10  # the rays' own alpha
    rgba[0, 0, 0] = rgba[0, 1, 1] = rgba[0, 2, 2] = rgba[0, 3, 2] = 255
    classes = classify_rays(rgba)
    assert classes.tolist() == [[HIGH, CORRECTED, LOW, LOW, NO_RAY]]
    ref = np.array([[0.9, 0.5, 0.2, 0.01, 0.6]])
    s = adaptive_stats(ref, classes, 0.05)
    assert s.significant == 4
    assert (s.detected_pct, s.corrected_pct, s.missed_pct) == (25.0, 25.0, 50.0)
    assert s.missed_alpha == pytest.approx(0.4)
