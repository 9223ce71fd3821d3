"""pydicom's odd files: each loads as a volume or fails with a specific reason, never a crash.

Measured before writing this test: a full SimpleITK/GDCM read of every file here, each in its own
process, ends normally (no segfault or abort), so the reads run in the test process itself; a
crash would take the test run down with it and so still be caught.
"""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
import SimpleITK as sitk
from conftest import SHARED_DATA

from fcvr_vtk import VolumeLoadError
from fcvr_vtk.io import LoadWarning, load, scan_dicom

ROBUSTNESS = SHARED_DATA / "dicom-robustness"
FILES = sorted(p for p in ROBUSTNESS.rglob("*") if p.is_file()) if ROBUSTNESS.is_dir() else []

#: every reason a file here may be refused for; anything else is an unexplained failure
SPECIFIC = re.compile(
    "|".join(
        [
            r"a volume needs at least 2 slices; this is a single \d+x\d+ 2-D image",
            r"colour image \([A-Z_0-9 ]+\) with \d components per voxel",
            r"not a DICOM file \(no 'DICM' marker at byte 128\)",
            r"DICOM file without an image \(no Pixel Data\)",
            r"truncated or corrupt DICOM file: GDCM cannot parse it",
            r"GDCM cannot read it: \S.+",
            r"its pixel data cannot be decoded: \S.+",
            r"not a volume file fcvr can read",  # the README and LICENSE next to the DICOM files
        ]
    )
)

#: the multi-frame greyscale files: real 3-D volumes
VOLUMES = {"rtdose.dcm": (10, 10, 15), "rtdose_expb.dcm": (10, 10, 15), "rtdose_rle.dcm": (10, 10, 15)}


@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(ROBUSTNESS)) for p in FILES])
def test_each_file_loads_or_says_why(path):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", LoadWarning)
            v = load(path)
    except VolumeLoadError as exc:
        assert exc.path == path
        assert SPECIFIC.match(exc.reason), exc.reason
        assert "\n" not in str(exc)
        assert path.name not in VOLUMES
    else:
        assert v.dimensions == VOLUMES[path.name]


def test_folder_scan_survives_what_breaks_simpleitk(shared_data):
    with pytest.raises(RuntimeError):  # the premise: SimpleITK's own series scan gives up
        sitk.ImageSeriesReader.GetGDCMSeriesIDs(str(shared_data / "dicom-robustness"))
    found = scan_dicom(shared_data / "dicom-robustness")
    assert found.files_seen == len(FILES)
    assert len(found) + len(found.unreadable) <= len(FILES)
    reasons = {u.path.name: u.reason for u in found.unreadable}
    assert reasons["MR_truncated.dcm"] == "truncated or corrupt DICOM file: GDCM cannot parse it"
    assert reasons["rtplan.dcm"].startswith("DICOM file without an image")
    assert reasons["README-pydicom-test-files.txt"].startswith("not a DICOM file")
    assert all(SPECIFIC.match(r) for r in reasons.values())
    # the nine MR_small variants share one UID and one position: images, not a volume
    mr_small = [s for s in found if s.modality == "MR" and s.dims[:2] == (64, 64)]
    assert len(mr_small) == 1 and mr_small[0].slices == 1 and len(mr_small[0].files) >= 8
    v = load(found)  # the only 3-D scalar series are the RT dose grids
    assert v.dimensions == (10, 10, 15) and v.modality == "RTDOSE"


def test_codec_complaints_while_scanning_are_not_printed(capfd, shared_data, tmp_path):
    """GDCM's JPEG / JPEG 2000 codecs print to file descriptor 2 while reading headers that then
    read fine; the user sees fcvr's own report only."""
    import shutil

    for name in ("JPEG-lossy.dcm", "JPEG2000-embedded-sequence-delimiter.dcm"):
        shutil.copy(shared_data / "dicom-robustness" / name, tmp_path)
    capfd.readouterr()
    found = scan_dicom(tmp_path)
    assert found.series and not found.unreadable
    assert capfd.readouterr().err == ""


def test_vti_extent_not_at_zero_is_placed_with_the_direction(tmp_path):
    """A .vti whose extent starts at (2, 3, 4), on a rotated grid: voxel 0 of the volume is the
    extent's first point, origin + D (spacing * start), and VTK's own world point of it."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    direction = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    image = vtkImageData()
    image.SetExtent(2, 9, 3, 8, 4, 7)
    image.SetSpacing(0.5, 1.0, 2.0)
    image.SetOrigin(10.0, -5.0, 3.0)
    image.SetDirectionMatrix(direction.ravel())
    values = np.arange(8 * 6 * 4, dtype=np.float32)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(values, deep=True))
    path = tmp_path / "offset.vti"
    writer = vtkXMLImageDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(image)
    writer.Write()
    volume = load(path)
    expected = np.zeros(3)
    image.TransformIndexToPhysicalPoint(2, 3, 4, expected)
    np.testing.assert_allclose(volume.index_to_world(np.zeros((1, 3)))[0], expected, atol=1e-9)
    np.testing.assert_allclose(volume.origin, [10.0, -5.0, 3.0] + direction @ [1.0, 3.0, 8.0])
    assert volume.array[0, 0, 0] == 0.0 and volume.dimensions == (8, 6, 4)
