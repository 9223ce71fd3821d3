"""Odd geometry in NIfTI, NRRD, MetaImage and .vti headers: refused in one line naming the field,
or (a negative spacing) folded into the direction with every voxel kept in place; deeply nested
.vti XML and detached data files that are pipes never reach the libraries that crash or block."""

from __future__ import annotations

import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import SimpleITK as sitk

from fcvr_vtk import Volume, VolumeLoadError
from fcvr_vtk.io import load
from fcvr_vtk.io.geometry import checked_geometry

#: an asymmetric 6x5x4 block (array[k, j, i]) so that a mirror or a swap shows
ARRAY = np.arange(4 * 5 * 6, dtype=np.int16).reshape(4, 5, 6)


def _nifti(tmp_path: Path, name: str, **fields) -> Path:
    """ARRAY as a NIfTI-1 file written by SimpleITK, then header fields patched in place:
    ``pixdim1``, ``vox_offset``, ``sform`` (3x4 rows; sets sform_code 1 and qform_code 0)."""
    path = tmp_path / "ok.nii"
    sitk.WriteImage(sitk.GetImageFromArray(ARRAY), str(path))
    head = bytearray(path.read_bytes())
    if "pixdim1" in fields:
        struct.pack_into("<f", head, 80, fields["pixdim1"])
    if "vox_offset" in fields:
        struct.pack_into("<f", head, 108, fields["vox_offset"])
    if "sform" in fields:
        struct.pack_into("<hh", head, 252, 0, 1)
        for row, offset in zip(fields["sform"], (280, 296, 312)):
            struct.pack_into("<4f", head, offset, *row)
    out = tmp_path / name
    out.write_bytes(bytes(head))
    return out


def _nrrd(tmp_path: Path, name: str, fields: str, data: bytes | None = None) -> Path:
    head = f"NRRD0004\ntype: short\ndimension: 3\nsizes: 6 5 4\nendian: little\nencoding: raw\n{fields}"
    path = tmp_path / name
    path.write_bytes(head.encode() + b"\n" + (ARRAY.tobytes() if data is None else data))
    return path


def _mha(tmp_path: Path, name: str, data_file: str = "LOCAL", **fields: str) -> Path:
    values = {"TransformMatrix": "1 0 0 0 1 0 0 0 1", "Offset": "0 0 0", "ElementSpacing": "1 1 1"}
    values.update(fields)
    head = "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
    head += "".join(f"{k} = {v}\n" for k, v in values.items())
    head += f"DimSize = 6 5 4\nElementType = MET_SHORT\nElementDataFile = {data_file}\n"
    path = tmp_path / name
    path.write_bytes(head.encode() + (ARRAY.tobytes() if data_file == "LOCAL" else b""))
    return path


def _vti(
    tmp_path: Path, name: str, spacing=(1, 1, 1), direction=np.eye(3), origin=(0, 0, 0), array=ARRAY
) -> Path:
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

    image = vtkImageData()
    image.SetDimensions(*array.shape[::-1])
    image.SetSpacing(*spacing)
    image.SetOrigin(*origin)
    image.SetDirectionMatrix(*np.asarray(direction, float).ravel())
    scalars = numpy_support.numpy_to_vtk(array.ravel(), deep=True)
    scalars.SetName("s")
    image.GetPointData().SetScalars(scalars)
    writer = vtkXMLImageDataWriter()
    writer.SetFileName(str(tmp_path / name))
    writer.SetInputData(image)
    writer.Write()
    return tmp_path / name


CASES = {
    "nifti NaN sform": (
        lambda t: _nifti(t, "a.nii", sform=[[np.nan, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]),
        "invalid geometry: the direction matrix (qform/sform) is (nan",
    ),
    "nifti zero sform": (
        lambda t: _nifti(t, "a.nii", sform=np.zeros((3, 4))),
        "invalid geometry: its orientation is not usable",
    ),
    "nifti NaN voxel offset": (
        lambda t: _nifti(t, "a.nii", vox_offset=np.nan),
        "corrupt NIfTI header: the data offset (vox_offset) is nan",
    ),
    "nifti zero pixdim": (
        lambda t: _nifti(t, "a.nii", pixdim1=0.0),
        "invalid geometry: the voxel size (pixdim) is 0, 1, 1",
    ),
    "nifti NaN pixdim": (
        lambda t: _nifti(t, "a.nii", pixdim1=np.nan),
        "invalid geometry: the voxel size (pixdim) is nan, 1, 1",
    ),
    "nrrd zero directions": (
        lambda t: _nrrd(t, "a.nrrd", "space: LPS\nspace directions: (0,0,0) (0,0,0) (0,0,0)\n"),
        "invalid geometry: space directions: (0,0,0) (0,0,0) (0,0,0)",
    ),
    "nrrd NaN origin": (
        lambda t: _nrrd(t, "a.nrrd", "space: LPS\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                        "space origin: (nan,nan,nan)\n"),
        "invalid geometry: space origin: (nan,nan,nan)",
    ),
    "nrrd NaN spacing": (
        lambda t: _nrrd(t, "a.nrrd", "spacings: nan 1 1\n"),
        "invalid geometry: spacings: nan 1 1",
    ),
    "metaimage NaN offset": (
        lambda t: _mha(t, "a.mha", Offset="nan 0 0"),
        "invalid geometry: Offset: nan 0 0",
    ),
    "metaimage zero spacing": (
        lambda t: _mha(t, "a.mha", ElementSpacing="0 1 1"),
        "invalid geometry: the voxel spacing (ElementSpacing) is 0 along i",
    ),
    "metaimage zero matrix": (
        lambda t: _mha(t, "a.mha", TransformMatrix="0 0 0 0 0 0 0 0 0"),
        "gives axis i, j, k no direction",
    ),
    "metaimage parallel axes": (
        lambda t: _mha(t, "a.mha", TransformMatrix="1 0 0 1 0 0 0 0 1"),
        "invalid geometry: the direction matrix (TransformMatrix) has parallel axes",
    ),
    "vti zero spacing": (
        lambda t: _vti(t, "a.vti", spacing=(1, 0, 1)),
        "invalid geometry: the voxel spacing (Spacing) is 0 along j",
    ),
    "vti zero direction": (
        lambda t: _vti(t, "a.vti", direction=np.zeros((3, 3))),
        "invalid geometry: the direction matrix (Direction) gives axis i, j, k no direction",
    ),
    "vti NaN origin": (
        lambda t: _vti(t, "a.vti", origin=(np.nan, 0, 0)),
        'invalid geometry: Origin="nan 0 0"',
    ),
}


@pytest.mark.parametrize("case", CASES)
def test_odd_geometry_is_one_line(tmp_path, case):
    make, message = CASES[case]
    with pytest.raises(VolumeLoadError) as info:
        load(make(tmp_path))
    assert message in str(info.value) and "\n" not in str(info.value)


def test_odd_geometry_on_the_command_line(tmp_path):
    from fcvr_vtk.cli import main

    path = _mha(tmp_path, "a.mha", TransformMatrix="0 0 0 0 0 0 0 0 0")
    run = subprocess.run(
        [sys.executable, "-m", "fcvr_vtk", "info", str(path)], capture_output=True, text=True
    )
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.startswith("fcvr info: error: ") and run.stderr.count("\n") == 1
    assert main(["info", str(_mha(tmp_path, "b.mha", Offset="1 nan 0"))]) == 2


def _world_of_values(volume: Volume) -> dict[int, tuple]:
    nz, ny, nx = volume.array.shape
    k, j, i = np.mgrid[:nz, :ny, :nx]
    world = volume.index_to_world(np.stack([i, j, k], -1).reshape(-1, 3))
    return {int(v): tuple(np.round(w, 6)) for v, w in zip(volume.array.ravel(), world)}


@pytest.mark.parametrize("fmt", ["vti", "mha"])
def test_a_negative_spacing_is_a_mirrored_axis(tmp_path, fmt):
    """Spacing (-2, 1, 3): axis i is mirrored; every voxel value stays at its world position."""
    if fmt == "vti":
        volume = load(_vti(tmp_path, "m.vti", spacing=(-2, 1, 3), origin=(5, 6, 7)))
    else:
        volume = load(_mha(tmp_path, "m.mha", ElementSpacing="-2 1 3", Offset="5 6 7"))
    assert volume.spacing == (2.0, 1.0, 3.0)
    np.testing.assert_array_equal(volume.direction, np.diag([-1.0, 1.0, 1.0]))
    np.testing.assert_array_equal(volume.array, ARRAY)
    # the reference: world = origin + index * signed spacing, computed directly
    nz, ny, nx = ARRAY.shape
    expected = {
        int(ARRAY[k, j, i]): (5 - 2.0 * i, 6 + 1.0 * j, 7 + 3.0 * k)
        for k in range(nz) for j in range(ny) for i in range(nx)
    }
    assert _world_of_values(volume) == expected


def test_checked_geometry_moves_direction_lengths_into_the_spacing():
    rot = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])  # oblique enough: axes swapped
    spacing, origin, direction = checked_geometry("x", (1, 2, -0.5), (1, 2, 3), rot * [2, 1, 4])
    assert spacing == (2.0, 2.0, 2.0) and origin == (1.0, 2.0, 3.0)
    np.testing.assert_allclose(direction, rot * [1, 1, -1])
    with pytest.raises(VolumeLoadError, match="0 along k"):
        checked_geometry("x", (1, 1, 0), (0, 0, 0), np.eye(3))
    with pytest.raises(VolumeLoadError, match=r"origin \(origin\) is \(0, inf, 0\)"):
        checked_geometry("x", (1, 1, 1), (0, np.inf, 0), np.eye(3))


def test_deeply_nested_vti_is_refused_without_a_crash(tmp_path):
    depth = 200_000
    path = tmp_path / "deep.vti"
    path.write_text('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1">'
                    + "<a>" * depth + "</a>" * depth + "</VTKFile>\n")
    run = subprocess.run(
        [sys.executable, "-m", "fcvr_vtk", "info", str(path)], capture_output=True, text=True
    )
    assert run.returncode == 2  # was 139: VTK's XML parser crashed the process
    assert run.stderr == f"fcvr info: error: {path}: corrupt VTK XML image file: elements nested over 32 deep\n"


@pytest.mark.parametrize("appended", ["raw", "base64"])
def test_valid_vti_passes_the_xml_check(tmp_path, appended):
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader  # noqa: F401 (VTK must be importable)

    path = _vti(tmp_path, "v.vti")
    if appended == "raw":  # VTK's writer encodes appended data as base64 by default
        from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

        reader = vtkXMLImageDataReader()
        reader.SetFileName(str(path))
        reader.Update()
        writer = vtkXMLImageDataWriter()
        writer.SetInputData(reader.GetOutput())
        writer.EncodeAppendedDataOff()
        writer.SetFileName(str(path))
        writer.Write()
        assert b'encoding="raw"' in path.read_bytes()
    np.testing.assert_array_equal(load(path).array, ARRAY)


@pytest.mark.parametrize("fmt", ["nhdr", "mhd"])
def test_a_detached_data_file_that_is_a_pipe_is_refused(tmp_path, fmt):
    fifo = tmp_path / "voxels.raw"
    os.mkfifo(fifo)
    if fmt == "nhdr":
        path = _nrrd(tmp_path, "a.nhdr", "data file: voxels.raw\n", data=b"")
    else:
        path = _mha(tmp_path, "a.mhd", data_file="voxels.raw")
    run = subprocess.run(
        [sys.executable, "-m", "fcvr_vtk", "info", str(path)],
        capture_output=True, text=True, timeout=60,
    )
    assert run.returncode == 2
    assert "the data file its header names, voxels.raw, is not a regular file" in run.stderr


def test_a_missing_data_file_in_a_list_is_named(tmp_path):
    (tmp_path / "s0.raw").write_bytes(ARRAY[:2].tobytes())
    path = _nrrd(tmp_path, "a.nhdr", "data file: s%d.raw 0 1 1 2\n", data=b"")
    with pytest.raises(VolumeLoadError, match="its header names, s1.raw, is missing"):
        load(path)


def test_a_sheared_vti_is_resampled_like_the_other_formats(tmp_path):
    """A linear field of world position, stored on a sheared .vti grid (j axis tilted 16.7°
    towards i), resampled: linear interpolation reproduces it exactly at every inside voxel."""
    spacing, origin = np.array([1.0, 1.5, 2.0]), np.array([3.0, -4.0, 5.0])
    direction = np.array([[1.0, 0.3, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    direction /= np.linalg.norm(direction, axis=0)
    nx, ny, nz = 20, 16, 12
    k, j, i = np.mgrid[:nz, :ny, :nx]
    world = origin + (np.stack([i, j, k], -1) * spacing) @ direction.T
    field = lambda w: w[..., 0] + 2 * w[..., 1] + 3 * w[..., 2]  # noqa: E731
    path = _vti(tmp_path, "sheared.vti", spacing, direction, origin, field(world).astype(np.float32))
    with pytest.warns(UserWarning, match="sheared grid: 16.7° shear in the Direction matrix's axes"):
        volume = load(path)
    assert volume.metadata["grid"]["resampled"] and np.allclose(volume.direction.T @ volume.direction, np.eye(3))
    k, j, i = np.mgrid[: volume.array.shape[0], : volume.array.shape[1], : volume.array.shape[2]]
    out_world = volume.index_to_world(np.stack([i, j, k], -1).reshape(-1, 3))
    source = (out_world - origin) @ np.linalg.inv(direction * spacing).T  # (i, j, k) in the file
    inside = np.all((source >= 1) & (source <= np.array([nx, ny, nz]) - 2), axis=1)
    assert inside.mean() > 0.4
    np.testing.assert_allclose(volume.array.ravel()[inside], field(out_world)[inside], atol=2e-3)
    with pytest.warns(UserWarning, match="kept the file's grid as asked"):
        raw = load(path, raw_grid=True)
    assert raw.dimensions == (nx, ny, nz) and not raw.metadata["grid"]["resampled"]
