"""Every way loading can fail says which file and why; the odd-but-usable cases warn instead."""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
import SimpleITK as sitk

from fcvr_vtk import MemoryBudgetError, VolumeLoadError
from fcvr_vtk.io import LoadWarning, default_memory_budget, load, scan_dicom
from fcvr_vtk.io.budget import parse_size


def _write(array: np.ndarray, path: Path, vector: bool = False) -> Path:
    sitk.WriteImage(sitk.GetImageFromArray(array, isVector=vector), str(path))
    return path


def _truncate(source: Path, target: Path, keep: float = 0.5) -> Path:
    data = source.read_bytes()
    target.write_bytes(data[: int(len(data) * keep)])
    return target


def _fails(path, match: str, **kwargs) -> VolumeLoadError:
    with pytest.raises(VolumeLoadError, match=match) as info:
        load(path, **kwargs)
    return info.value


# -- folders --------------------------------------------------------------------------------
def test_missing_path(tmp_path):
    err = _fails(tmp_path / "nope", "no such file or folder")
    assert err.path == tmp_path / "nope"


def test_a_device_is_not_called_missing():
    _fails("/dev/null", r"not a file or folder \(a device or pipe\)")


def test_scan_needs_a_folder(tmp_path):
    (tmp_path / "f").write_text("x")
    with pytest.raises(VolumeLoadError, match="not a folder"):
        scan_dicom(tmp_path / "f")
    with pytest.raises(VolumeLoadError, match="no such folder"):
        scan_dicom(tmp_path / "g")


def test_empty_folder(tmp_path):
    _fails(tmp_path, "the folder is empty")


def test_folder_without_dicom(tmp_path):
    (tmp_path / "notes.txt").write_text("hello")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "scan.bin").write_bytes(b"\0" * 300)
    err = _fails(tmp_path, r"no DICOM image found: none of the 2 file\(s\)")
    assert "no 'DICM' marker" in err.reason


def test_folder_of_volume_files_names_them(shared_data):
    _fails(shared_data / "classic", "it holds volume files to open one by one: aneurism.vti; engine.vti; tooth.nrrd")


def test_series_with_a_truncated_slice_still_loads(tmp_path, shared_data):
    """A bad file inside a series: it is listed with its reason, the rest of the series loads
    and the hole it leaves is reported as a missing slice and bridged on the even grid."""
    source = sorted((shared_data / "ct-head-64-dicom").glob("CTHead*.dcm"), key=lambda p: int(p.stem[6:]))
    for p in source[:20]:
        shutil.copy(p, tmp_path / p.name)
    _truncate(source[10], tmp_path / source[10].name, 0.3)
    found = scan_dicom(tmp_path)
    assert [(u.path.name, u.reason) for u in found.unreadable] == [
        (source[10].name, "truncated or corrupt DICOM file: GDCM cannot parse it")
    ]
    with pytest.warns(LoadWarning, match=r"gaps from 1.5 to 3 mm .* 1 gap\(s\) .* missing slices"):
        v = load(found)
    assert v.dimensions == (64, 64, 20) and v.spacing[2] == pytest.approx(1.5)
    assert v.metadata["grid"]["source_dims"] == [64, 64, 19]


def test_series_selection_errors(shared_data):
    folder = shared_data / "ct-head-64-dicom"
    _fails(folder, r"no series 5: the folder holds 1 \(0..0\)", series=5)
    _fails(folder, "no series with UID '1.2.3'; series found: 0: 1.2.826", series="1.2.3")
    _fails(folder / "CTHead1.dcm", "series= selects a series in a DICOM folder", series=0)


# -- 2-D ------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["slice.dcm", "slice.nrrd", "slice.nii.gz"])
def test_single_2d_slice(tmp_path, name):
    path = _write(np.arange(64, dtype=np.int16).reshape(8, 8), tmp_path / name)
    err = _fails(path, "a volume needs at least 2 slices; this is a single 8x8 2-D image")
    assert err.path == path


def test_folder_of_2d_images_only(tmp_path, shared_data):
    shutil.copy(shared_data / "dicom-robustness/CT_small.dcm", tmp_path)
    _fails(tmp_path, r"at least 2 slices; this is a single 128x128 2-D image \(the largest of the 1 series found\)$")


def test_images_without_position_are_not_stacked(tmp_path, shared_data):
    """Two images of one series without ImagePositionPatient (GDCM's scanner stacks them)."""
    for name in ("JPEG-lossy.dcm", "JPEG2000-embedded-sequence-delimiter.dcm"):
        shutil.copy(shared_data / "dicom-robustness" / name, tmp_path)
    assert [(s.slices, len(s.files)) for s in scan_dicom(tmp_path)] == [(1, 2)]
    _fails(tmp_path, r"this is a single 256x1024 2-D image \(the largest of the 1 series found\)$")


def test_copies_of_one_slice_are_not_a_volume(tmp_path, shared_data):
    """Three files at one position (GDCM's scanner collects them as a 3-file series)."""
    for name in "abc":
        shutil.copy(shared_data / "ct-head-64-dicom/CTHead1.dcm", tmp_path / f"{name}.dcm")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LoadWarning)
        _fails(tmp_path, "a volume needs at least 2 slices; this is a single 64x64 2-D image")


def test_one_slice_thick_3d_file(tmp_path):
    _fails(_write(np.zeros((1, 5, 6), np.uint8), tmp_path / "thin.mha"), "a single 6x5 2-D image")


# -- truncated / corrupt ----------------------------------------------------------------------
@pytest.mark.parametrize(
    "source, suffix, match",
    [
        ("ct-lung-mha/3DCT_lung.mha", ".mha", "truncated or corrupt MetaImage file"),
        ("ct-abdomen-nifti/example_ct.nii.gz", ".nii.gz", "truncated or corrupt NIfTI file: it holds"),
        ("classic/tooth.nrrd", ".nrrd", "truncated or corrupt NRRD file"),
        ("classic/engine.vti", ".vti", "truncated or corrupt VTK XML image file"),
        ("ct-head-64-dicom/CTHead1.dcm", ".dcm", "truncated or corrupt DICOM file: GDCM cannot parse it"),
    ],
)
def test_truncated_file(tmp_path, shared_data, source, suffix, match):
    path = _truncate(shared_data / source, tmp_path / f"cut{suffix}")
    err = _fails(path, match)
    assert err.path == path


def test_truncated_uncompressed_nifti(tmp_path):
    """ITK fills a short .nii with zeros without a word; the header size check catches it."""
    full = _write(np.ones((4, 5, 6), np.float32), tmp_path / "full.nii")
    _fails(_truncate(full, tmp_path / "cut.nii", 0.9), "it holds 748 bytes of data, its header describes 832")


@pytest.mark.parametrize(
    "name", ["junk.nrrd", "junk.nii", "junk.nii.gz", "junk.mha", "junk.vti", "junk"]
)
def test_garbage_file(tmp_path, name, capfd):
    """One reason, without ITK's object addresses or an empty 'Reason: Success'; nothing of
    MetaIO's or VTK's own error printing reaches stderr."""
    path = tmp_path / name
    path.write_bytes(b"this is not an image\n" * 40)
    err = _fails(path, "(truncated or corrupt|not a volume file fcvr can read)")
    assert err.path == path
    assert "(0x" not in err.reason and "Success" not in err.reason
    assert capfd.readouterr().err == ""


def test_empty_file(tmp_path):
    (tmp_path / "x").write_bytes(b"")
    _fails(tmp_path / "x", r"empty file \(0 bytes\)")


# -- colour, 4-D ------------------------------------------------------------------------------
def test_rgb_file(tmp_path):
    path = _write(np.zeros((4, 5, 6, 3), np.uint8), tmp_path / "rgb.nrrd", vector=True)
    _fails(path, "colour \\(RGB\\) image with 3 components per voxel: fcvr renders single-valued")


def test_rgb_dicom(shared_data):
    _fails(shared_data / "dicom-robustness/SC_rgb_rle_2frame.dcm", r"colour image \(RGB\) with 3 components")


def test_rgb_vti(tmp_path):
    import pyvista as pv

    grid = pv.ImageData(dimensions=(4, 5, 6))
    grid.point_data["rgb"] = np.zeros((grid.n_points, 3), np.uint8)
    grid.save(tmp_path / "rgb.vti")
    _fails(tmp_path / "rgb.vti", "colour \\(RGB\\) image with 3 components")


def test_vti_without_active_scalars_takes_its_first_array(tmp_path):
    import pyvista as pv

    grid = pv.ImageData(dimensions=(4, 5, 6), spacing=(1, 2, 3))
    grid.point_data["density"] = np.arange(120, dtype=np.float32)
    grid.point_data["other"] = np.zeros(120, np.float64)
    grid.point_data.active_scalars_name = None
    grid.save(tmp_path / "arrays.vti")
    v = load(tmp_path / "arrays.vti")
    assert v.metadata["array_name"] == "density" and v.spacing == (1, 2, 3)
    np.testing.assert_array_equal(v.array.ravel(), np.arange(120))


def test_vti_without_point_data(tmp_path):
    import pyvista as pv

    grid = pv.ImageData(dimensions=(4, 5, 6))
    grid.cell_data["c"] = np.zeros(grid.n_cells)
    grid.save(tmp_path / "cells.vti")
    _fails(tmp_path / "cells.vti", "the file holds no point data array to render")


def test_4d_takes_the_first_volume_with_a_warning(tmp_path):
    data = np.random.default_rng(0).random((3, 4, 5, 6)).astype(np.float32)  # t, z, y, x
    image = sitk.JoinSeries([sitk.GetImageFromArray(d) for d in data])
    sitk.WriteImage(image, str(tmp_path / "t.nii.gz"))
    with pytest.warns(LoadWarning, match=r"4-D data \(6x5x4x3\): using the first of its 3 3-D volumes"):
        v = load(tmp_path / "t.nii.gz")
    np.testing.assert_array_equal(v.array, data[0])
    assert "index 0 along the 4th axis" in v.metadata["warnings"][0]


def test_4d_dicom_series_keeps_the_first_volume(tmp_path, shared_data):
    """Two copies of each slice (like two echoes): the first image at each position is kept."""
    source = sorted((shared_data / "ct-head-64-dicom").glob("CTHead*.dcm"), key=lambda p: int(p.stem[6:]))[:6]
    for copy in ("a", "b"):
        for p in source:
            shutil.copy(p, tmp_path / f"{copy}{p.name}")
    with pytest.warns(LoadWarning, match="4-D series: 12 images at 6 slice positions"):
        v = load(tmp_path)
    assert v.dimensions == (64, 64, 6)


# -- memory budget ----------------------------------------------------------------------------
def test_budget_is_checked_from_the_header_before_reading(tmp_path):
    """A header announcing 4000^3 uint16 voxels (119 GiB) over a 10-byte data file: the error comes
    from the header alone (ITK would otherwise try to allocate the whole buffer)."""
    (tmp_path / "big.raw").write_bytes(b"\0" * 10)
    (tmp_path / "big.nhdr").write_text(
        "NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: 4000 4000 4000\n"
        "encoding: raw\nendian: little\ndata file: big.raw\n"
    )
    with pytest.raises(MemoryBudgetError, match=r"4000x4000x4000 voxels, 119.2 GiB\) exceeds the memory budget of 1.0 GiB"):
        load(tmp_path / "big.nhdr", memory_budget="1G")


def test_budget_for_dicom_and_env_var(shared_data, monkeypatch):
    folder = shared_data / "ct-head-64-dicom"
    with pytest.raises(MemoryBudgetError, match=r"64x64x93 voxels, 744.0 KiB\) exceeds the memory budget of 100.0 KiB"):
        load(folder, memory_budget="100K")
    monkeypatch.setenv("FCVR_MEMORY_BUDGET", "700K")
    assert default_memory_budget() == 700 * 1024
    with pytest.raises(MemoryBudgetError, match="FCVR_MEMORY_BUDGET"):
        load(folder)
    monkeypatch.setenv("FCVR_MEMORY_BUDGET", "lots")
    with pytest.raises(Exception, match="FCVR_MEMORY_BUDGET: not a size"):
        load(folder)
    monkeypatch.delenv("FCVR_MEMORY_BUDGET")
    assert load(folder).dimensions == (64, 64, 93)


def test_parse_size():
    assert parse_size("4G") == 4 * 2**30 and parse_size("512 MiB") == 512 * 2**20 and parse_size(1000) == 1000
    with pytest.raises(ValueError):
        parse_size("-1G")


# -- NaN / Inf --------------------------------------------------------------------------------
def test_nonfinite_voxels_are_counted_kept_and_rendered_as_outside(tmp_path):
    data = np.linspace(-5, 20, 4 * 5 * 6, dtype=np.float32).reshape(4, 5, 6)
    data[2, 0, :3] = np.nan
    data[1, 1, 1] = np.inf
    with pytest.warns(LoadWarning, match=r"4 NaN/infinite voxel\(s\)"):
        v = load(_write(data, tmp_path / "nan.nrrd"))
    assert v.metadata["nonfinite_count"] == 4 == v.nonfinite_count
    assert np.isnan(v.array).sum() == 3  # the data itself is kept
    assert v.value_range == (-5.0, 20.0)
    fill = v.nonfinite_fill
    assert fill < -5.0
    rendered = v.finite_array()
    assert np.isfinite(rendered).all() and (rendered == fill).sum() == 4
    from vtkmodules.util.numpy_support import vtk_to_numpy

    scalars = vtk_to_numpy(v.to_vtk().GetPointData().GetScalars())
    assert scalars.min() == fill and np.isfinite(scalars).all()


def test_finite_volume_renders_its_own_buffer(tmp_path):
    v = load(_write(np.ones((3, 4, 5), np.float32), tmp_path / "ok.mha"))
    assert v.finite_array() is v.array and "nonfinite_count" not in v.metadata


def test_all_nan_is_an_error(tmp_path):
    _fails(_write(np.full((3, 4, 5), np.nan, np.float32), tmp_path / "nan.mha"), "every voxel is NaN or infinite")


# -- progress ---------------------------------------------------------------------------------
def test_progress_reports_scan_and_read(shared_data):
    calls: list[tuple[int, int, str]] = []
    load(shared_data / "ct-head-64-dicom", progress=lambda d, t, s: calls.append((d, t, s)))
    stages = [c[2] for c in calls]
    assert stages[0] == "scan" and stages[-1] == "read"
    assert calls[-1] == (93, 93, "read")
    assert max(c[0] for c in calls if c[2] == "scan") == 95  # 93 slices and 2 text files
    reads = [c[0] for c in calls if c[2] == "read"]
    assert reads == sorted(reads) and len(reads) > 10


def test_progress_for_a_file(shared_data):
    calls = []
    load(shared_data / "classic/engine.vti", progress=lambda *a: calls.append(a))
    assert calls[0] == (0, 128, "read") and calls[-1] == (128, 128, "read")


def test_warnings_are_not_raised_for_clean_files(shared_data):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        volume = load(shared_data / "ct-abdomen-nifti/example_ct.nii.gz")
    assert not volume.metadata.get("warnings")


def test_5d_is_refused(tmp_path):
    four = sitk.JoinSeries([sitk.Image([3, 4, 5], sitk.sitkFloat32)] * 2)
    sitk.WriteImage(sitk.JoinSeries([four] * 2), str(tmp_path / "five.nii.gz"))
    _fails(tmp_path / "five.nii.gz", r"5-D data \(3x4x5x2x2\): fcvr reads 3-D volumes")


def test_fill_of_a_volume_without_finite_voxels():
    from fcvr_vtk import Volume

    v = Volume.from_array(np.full((2, 2, 2), np.nan, np.float32))
    assert v.nonfinite_count == 8 and v.nonfinite_fill == 0.0
    assert (v.finite_array() == 0).all()


def test_a_2d_series_picked_in_a_folder_names_the_3d_ones(shared_data):
    folder = shared_data / "mr-brain-multiseries-dicom"
    err = _fails(
        folder,
        r"series 0 is a single 256x256 2-D image, not a volume \(a volume needs at least 2 "
        r"slices\); the 3-D series here: 2 \(mocoMEMPRAGE_220FOV RMS\), 3 \(AX FSE T2\)$",
        series=0,
    )
    assert err.path == folder
