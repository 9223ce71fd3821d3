"""Every geometry and rescale tag the DICOM loader reads, missing or invalid: a documented
fallback with a warning naming the tag, or a refusal; never a silent default (GDCM's own
defaults for all of these are silent)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from dicom_fixtures import axial_series, patch_tag, write_dicom

from fcvr_vtk.cli import main
from fcvr_vtk.errors import VolumeLoadError
from fcvr_vtk.io import LoadWarning, load

SPACING, ORIENT, POS = "0028|0030", "0020|0037", "0020|0032"
SLOPE, INTERCEPT = "0028|1053", "0028|1052"


def _series(tmp_path: Path, tag: str, value: str | None, which: str = "all", **kwargs) -> Path:
    folder = axial_series(tmp_path / "s", **kwargs)
    files = sorted(folder.iterdir())
    for f in files if which == "all" else files[1:2]:
        patch_tag(f, tag, value)
    return folder


def _warned(folder: Path) -> tuple:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        v = load(folder)
    assert [str(w.message).split(": ", 1)[1] for w in caught if w.category is LoadWarning] == v.metadata["warnings"]
    return v, v.metadata["warnings"]


def test_clean_series_has_no_warning(tmp_path):
    v, messages = _warned(axial_series(tmp_path / "s"))
    assert messages == [] and v.spacing == (0.5, 0.7, 2.0) and v.array[:, 0, 0].tolist() == [100, 101, 102, 103]


@pytest.mark.parametrize("value, said", [
    (None, "PixelSpacing (0028,0030) is missing"),
    ("0\\0", "PixelSpacing (0028,0030) is invalid ('0\\0': not two positive numbers)"),
    ("nan\\nan", "PixelSpacing (0028,0030) is invalid ('nan\\nan'"),
    ("-1\\-1", "PixelSpacing (0028,0030) is invalid ('-1\\-1'"),  # GDCM flipped the axes
    ("abc", "PixelSpacing (0028,0030) is invalid ('abc'"),
    ("0.7\\0.5\\9", "PixelSpacing (0028,0030) is invalid ('0.7\\0.5\\9'"),
])
def test_pixel_spacing_falls_back_to_1_mm_with_a_warning(tmp_path, value, said):
    v, (message,) = _warned(_series(tmp_path, SPACING, value))
    assert message.startswith(said) and message.endswith("taken as 1 x 1 mm, so sizes and distances are not in mm")
    assert v.spacing == (1.0, 1.0, 2.0) and np.array_equal(v.direction, np.eye(3))


def test_pixel_spacing_one_value_or_disagreeing(tmp_path):
    v, messages = _warned(_series(tmp_path / "a", SPACING, "0.6"))
    assert messages == ["PixelSpacing (0028,0030) has one value (0.6), not two: taken for rows and columns"]
    assert v.spacing[:2] == (0.6, 0.6)
    v, (message,) = _warned(_series(tmp_path / "b", SPACING, "0\\0", "one"))
    assert message == (
        "PixelSpacing (0028,0030) differs between slices ('.7\\.5' and 1 other value(s), e.g. '0\\0'): "
        "the first slice's is used"
    )
    assert v.spacing[:2] == (0.5, 0.7)


def test_missing_orientation_is_the_identity_with_a_warning(tmp_path):
    v, (message,) = _warned(_series(tmp_path, ORIENT, None))
    assert message.startswith("ImageOrientationPatient (0020,0037) is missing: the image rows are taken along")
    assert np.array_equal(v.direction, np.eye(3))


@pytest.mark.parametrize("value", ["0\\0\\0\\0\\0\\0", "1\\0\\0\\1\\0\\0", "nan\\0\\0\\0\\1\\0", "1\\0\\0\\0\\1", "2\\0\\0\\0\\1\\0"])
def test_invalid_orientation_is_refused(tmp_path, value):
    with pytest.raises(VolumeLoadError, match=r"ImageOrientationPatient \(0020,0037\) is invalid .*: not two perpendicular unit vectors"):
        load(_series(tmp_path, ORIENT, value))


@pytest.mark.parametrize("value, what", [(None, "missing on 1"), ("0\\1\\0\\1\\0\\0", "different on 1"), ("nan", "different on 1")])
def test_orientation_of_one_slice(tmp_path, value, what):
    _, messages = _warned(_series(tmp_path, ORIENT, value, "one"))
    assert messages == [f"ImageOrientationPatient (0020,0037) is {what} of 4 slices: the first slice's is used for all"]


@pytest.mark.parametrize("value, which", [(None, "one"), ("nan\\0\\0", "one"), ("nan\\0\\0", "all"), ("0\\0", "one")])
def test_missing_or_invalid_position(tmp_path, value, which):
    folder = _series(tmp_path, POS, value, which)
    for f in folder.iterdir():
        patch_tag(f, "0018|0088", None)
    v, messages = _warned(folder)
    bad = 4 if which == "all" else 1
    assert messages == [
        f"ImagePositionPatient (0020,0032) is missing or invalid on {bad} of 4 slices: the slices are "
        "stacked in file order, 1 mm apart (a guess: neither SpacingBetweenSlices (0018,0088) nor "
        "SliceThickness (0018,0050) is usable)"
    ]
    assert v.spacing[2] == 1.0


@pytest.mark.parametrize("keep, source", [
    (True, "2.5 mm apart (from SpacingBetweenSlices (0018,0088))"),
    (False, "3 mm apart (from SliceThickness (0018,0050))"),
])
def test_slice_spacing_fallback_names_its_source(tmp_path, keep, source):
    folder = _series(tmp_path, POS, None, "one", slab=2.5, tags={"0018|0050": "3"})
    if not keep:
        for f in folder.iterdir():
            patch_tag(f, "0018|0088", None)
    v, (message,) = _warned(folder)
    assert message.endswith(f"stacked in file order, {source}")


@pytest.mark.parametrize("tag, value, which", [
    (SLOPE, "0", "all"), (SLOPE, "nan", "one"), (SLOPE, "inf", "all"), (SLOPE, "abc", "all"),
    (INTERCEPT, "nan", "all"), (INTERCEPT, "x", "one"),
])
def test_invalid_rescale_is_refused(tmp_path, tag, value, which):
    name = {SLOPE: r"RescaleSlope \(0028,1053\)", INTERCEPT: r"RescaleIntercept \(0028,1052\)"}[tag]
    with pytest.raises(VolumeLoadError, match=f"{name} is invalid .* the stored values cannot be converted"):
        load(_series(tmp_path, tag, value, which))


@pytest.mark.parametrize("tag, name", [(SLOPE, "RescaleSlope (0028,1053)"), (INTERCEPT, "RescaleIntercept (0028,1052)")])
def test_rescale_missing_on_some_slices_is_refused(tmp_path, tag, name):
    with pytest.raises(VolumeLoadError, match=rf"{name.replace('(', '[(]').replace(')', '[)]')} is missing on 1 of 4 slices while the others have"):
        load(_series(tmp_path, tag, None, "one"))


def test_rescale_differing_between_slices_keeps_fractions(tmp_path):
    """GDCM reads a series into the first slice's type: an integer one truncated a later slice
    whose slope is 0.3 (101 + 1024 stored -> 337.5 read as 337)."""
    folder = axial_series(tmp_path / "s", tags={"0008|0060": "PT"})
    patch_tag(folder / "001.dcm", SLOPE, "0.3")
    patch_tag(folder / "001.dcm", INTERCEPT, "0")
    v, messages = _warned(folder)
    assert messages == [] and v.dtype == np.float32
    np.testing.assert_allclose(v.array[:, 0, 0], [100, 1125 * 0.3, 102, 103], rtol=1e-6)


def test_ct_without_rescale_warns_that_values_may_not_be_hu(tmp_path):
    folder = axial_series(tmp_path / "s")
    for f in folder.iterdir():
        patch_tag(f, SLOPE, None)
        patch_tag(f, INTERCEPT, None)
    v, messages = _warned(folder)
    assert messages == [
        "RescaleSlope (0028,1053) and RescaleIntercept (0028,1052) missing on a CT series: taken as "
        "slope 1 and intercept 0, so the values may not be HU"
    ]
    assert v.array[:, 0, 0].tolist() == [1124, 1125, 1126, 1127]  # as stored


def test_mr_without_rescale_is_normal(tmp_path):
    folder = axial_series(tmp_path / "s", tags={"0008|0060": "MR"})
    for f in folder.iterdir():
        patch_tag(f, SLOPE, None)
        patch_tag(f, INTERCEPT, None)
    assert _warned(folder)[1] == []


def test_multiframe_without_slice_spacing_warns(tmp_path):
    """GDCM writes a multi-frame file as a secondary capture: no geometry tag at all."""
    path = write_dicom(tmp_path / "frames.dcm", np.zeros((5, 8, 8), np.int16), tags={"0008|0060": "MR"})
    v, messages = _warned(path)
    assert [m.split(" ", 1)[0] for m in messages] == ["PixelSpacing", "ImageOrientationPatient", "multi-frame"]
    assert messages[2].startswith("multi-frame file without SpacingBetweenSlices (0018,0088): its frames are taken 1 mm apart")


def test_zero_spacing_between_slices_is_named(tmp_path):
    """ITK refuses a zero slice spacing itself; the reason names the tag instead of blaming the
    pixel data."""
    folder = axial_series(tmp_path / "s")
    patch_tag(folder / "000.dcm", "0018|0088", "0")
    with pytest.raises(VolumeLoadError, match=r"000.dcm: invalid spacing in the header \(ITK: Refusing to change spacing"):
        load(folder)


def test_refusal_is_one_line_on_the_command_line(tmp_path, capsys):
    folder = _series(tmp_path, SLOPE, "0")
    assert main(["info", str(folder)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "RescaleSlope (0028,1053) is invalid ('0') on 4 of 4 slice(s)" in err
