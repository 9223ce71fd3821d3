"""Which series a folder opens by default: the largest image series (CT, MR, PT, NM, US), not the
largest object; derived objects (SEG, RT dose, secondary captures, localizers, objects without
pixels) are listed with what they are."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from dicom_fixtures import write_dicom

from fcvr_vtk.cli import main
from fcvr_vtk.io import load, scan_dicom

# GDCM writes the multi-frame objects here as secondary captures, without geometry: their
# loads warn about it (tested in test_io_dicom_tags), which is beside the point here
pytestmark = pytest.mark.filterwarnings("ignore::fcvr_vtk.io.LoadWarning")

_TAGS = {"uid": "0020|000e", "modality": "0008|0060", "sop_class": "0008|0016",
         "image_type": "0008|0008", "instance": "0020|0013", "description": "0008|103e"}


def _write(path: Path, array: np.ndarray, origin=(0.0, 0.0, 0.0), **tags: str) -> Path:
    """One DICOM file (multi-frame for a 3-D array of several slices) with the given tags."""
    return write_dicom(path, array, origin=origin, tags={_TAGS[name]: value for name, value in tags.items()})


def _series(folder: Path, n: int, size: int, **tags: str) -> None:
    """A multi-file series of ``n`` axial slices 2 mm apart."""
    folder.mkdir(parents=True)
    for k in range(n):
        _write(folder / f"{k:03d}.dcm", np.full((1, size, size), 100 + k, np.int16),
               origin=(0.0, 0.0, 2.0 * k), instance=str(k + 1), **tags)


def _without_pixels(path: Path, **tags: str) -> Path:
    """A DICOM file cut just before its Pixel Data: an object with no image, as RT structure
    sets and presentation states are."""
    _write(path, np.zeros((1, 4, 4), np.int16), **tags)
    data = path.read_bytes()
    path.write_bytes(data[: data.rindex(b"\xe0\x7f\x10\x00")])
    return path


def _mixed_folder(root: Path) -> Path:
    """A small MR series next to larger derived objects of every kind."""
    _series(root / "mr", 6, 24, uid="1.2.3.1", modality="MR", sop_class="1.2.840.10008.5.1.4.1.1.4",
            description="t1 small")
    _series(root / "scout", 8, 64, uid="1.2.3.2", modality="CT", sop_class="1.2.840.10008.5.1.4.1.1.2",
            image_type="ORIGINAL\\PRIMARY\\LOCALIZER", description="scout")
    derived = root / "derived"
    derived.mkdir()
    frames = np.zeros((12, 64, 64), np.uint8)
    _write(derived / "seg.dcm", frames, uid="1.2.3.3", modality="SEG", sop_class="1.2.840.10008.5.1.4.1.1.66.4")
    _write(derived / "dose.dcm", frames.astype(np.uint16), uid="1.2.3.4", modality="RTDOSE",
           sop_class="1.2.840.10008.5.1.4.1.1.481.2")
    _write(derived / "capture.dcm", frames, uid="1.2.3.5", modality="OT", sop_class="1.2.840.10008.5.1.4.1.1.7.2")
    _without_pixels(derived / "rtstruct.dcm", uid="1.2.3.6", modality="RTSTRUCT",
                    sop_class="1.2.840.10008.5.1.4.1.1.481.3")
    _without_pixels(derived / "pr.dcm", uid="1.2.3.7", modality="PR", sop_class="1.2.840.10008.5.1.4.1.1.11.1")
    return root


def test_the_image_series_opens_not_the_larger_seg(tmp_path):
    folder = _mixed_folder(tmp_path / "export")
    found = scan_dicom(folder)
    kinds = {s.uid: (s.kind, s.slices) for s in found}
    assert kinds == {
        "1.2.3.1": ("image", 6),
        "1.2.3.2": ("localizer", 8),
        "1.2.3.3": ("segmentation", 12),
        "1.2.3.4": ("RT dose", 12),
        "1.2.3.5": ("secondary capture", 12),
    }
    assert {u.path.name: u.reason for u in found.unreadable} == {
        "rtstruct.dcm": "DICOM file without an image (no Pixel Data): an RT structure set (RTSTRUCT)",
        "pr.dcm": "DICOM file without an image (no Pixel Data): a presentation state (PR)",
    }
    assert found.select().uid == "1.2.3.1"  # 3456 voxels against 49 152 for the SEG
    v = load(folder)
    assert v.metadata["series_uid"] == "1.2.3.1" and v.dimensions == (24, 24, 6) and v.modality == "MR"
    assert load(found, series="1.2.3.3").dimensions == (64, 64, 12)  # still opened when asked for


def test_info_lists_derived_objects_with_their_kind(tmp_path, capsys):
    folder = _mixed_folder(tmp_path / "export")
    assert main(["info", str(folder)]) == 0
    out = capsys.readouterr().out
    lines = [line for line in out.splitlines() if "1.2.3." in line]
    assert [line.lstrip().startswith("*") for line in lines] == [False, False, False, True, False]
    for kind in ("[segmentation]", "[RT dose]", "[secondary capture]", "[localizer] scout"):
        assert sum(kind in line for line in lines) == 1
    assert "rtstruct.dcm: DICOM file without an image (no Pixel Data): an RT structure set (RTSTRUCT)" in out


def test_ct_before_other_images_and_derived_objects_as_a_last_resort(tmp_path):
    _series(tmp_path / "a" / "ot", 8, 32, uid="1.2.4.1", modality="OT")
    _series(tmp_path / "a" / "ct", 4, 16, uid="1.2.4.2", modality="CT")
    assert load(tmp_path / "a").metadata["series_uid"] == "1.2.4.2"
    (tmp_path / "b").mkdir()
    _write(tmp_path / "b" / "seg.dcm", np.zeros((3, 32, 32), np.uint8), uid="1.2.4.3", modality="SEG")
    assert load(tmp_path / "b").metadata["series_uid"] == "1.2.4.3"  # nothing else to open
