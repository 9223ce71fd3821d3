"""Sheared (gantry tilt) and unevenly spaced grids: detected, reported and resampled onto a regular
grid in patient space. Every series here is written by the test, with an analytic phantom
sampled at each voxel's true world position, so the reference is the phantom itself."""

from __future__ import annotations

import json
import math
import struct
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import SimpleITK as sitk
from dicom_fixtures import write_dicom

from fcvr_vtk.cli import main
from fcvr_vtk.io import LoadWarning, load

Phantom = Callable[[np.ndarray], np.ndarray]  # world points (..., 3) -> values

CENTRE = np.array([2.0, 5.0, -1.0])
RADIUS = 14.0


def sphere(points: np.ndarray) -> np.ndarray:
    """A ball of radius 14 mm with a 2 mm linear edge: 1000 inside, 0 outside, 500 at r = 14."""
    r = np.linalg.norm(points - CENTRE, axis=-1)
    return 1000 * np.clip((RADIUS - r) / 2 + 0.5, 0, 1)


def blobs(points: np.ndarray) -> np.ndarray:
    """Two smooth blobs of different size: a rotation or a lateral shift shows."""
    a = np.exp(-np.sum((points - [0, 0, 0]) ** 2, axis=-1) / (2 * 7.0**2))
    b = np.exp(-np.sum((points - [9, -12, 10]) ** 2, axis=-1) / (2 * 4.0**2))
    return 1000 * a + 600 * b


def slice_positions(depths, tilt_deg: float = 0.0, start=(-24.0, -24.0)) -> np.ndarray:
    """Voxel (0, 0) of axial slices at ``depths`` (z, mm); a gantry tilt about the patient's
    left-right axis moves each slice along y by depth * tan(tilt)."""
    depths = np.asarray(depths, float)
    shift = (depths - depths[0]) * math.tan(math.radians(tilt_deg))
    return np.column_stack([np.full_like(depths, start[0]), start[1] + shift, depths])


def write_series(
    folder: Path, positions: np.ndarray, phantom: Phantom, *, size=(48, 48), pixel=(1.0, 1.0),
    rotation: np.ndarray | None = None, tilt_tag: float | None = None, noise: float = 0.0, seed: int = 0,
) -> Path:
    """One DICOM file per slice, each with its own ImagePositionPatient, the phantom sampled at
    every voxel's world position. ``rotation`` turns the row/column axes (and the positions)."""
    folder.mkdir()
    rot = np.eye(3) if rotation is None else rotation
    row, col = rot[:, 0], rot[:, 1]
    rng = np.random.default_rng(seed)
    j, i = np.mgrid[0 : size[1], 0 : size[0]]
    axes = np.column_stack([row, col, np.cross(row, col)])
    for k, p in enumerate(positions @ rot.T):
        world = p + i[..., None] * pixel[0] * row + j[..., None] * pixel[1] * col
        values = phantom(world) + noise * rng.standard_normal(i.shape)
        tags = {"0020|000e": "1.2.826.0.1.3680043.9.7.1", "0008|0060": "CT", "0020|0013": str(k + 1)}
        if tilt_tag is not None:
            tags["0018|1120"] = f"{tilt_tag:g}"
        write_dicom(
            folder / f"slice{k:03d}.dcm", np.rint(values).astype(np.int16)[None],
            origin=p, spacing=(*pixel, 1.0), direction=axes, tags=tags,
        )
    return folder


def world_grid(v) -> np.ndarray:
    """The world position of every voxel, (nz, ny, nx, 3)."""
    k, j, i = np.meshgrid(*(np.arange(n) for n in v.array.shape), indexing="ij")
    return v.index_to_world(np.stack([i, j, k], axis=-1))


def sample(v, points: np.ndarray) -> np.ndarray:
    """Trilinear sample of ``v`` at world points (NaN outside): an independent slow reference."""
    ijk = v.world_to_index(points)
    dims = np.array(v.dimensions)
    inside = np.all((ijk >= 0) & (ijk <= dims - 1), axis=-1)
    base = np.clip(np.floor(ijk).astype(int), 0, dims - 2)
    f = ijk - base
    out = np.zeros(points.shape[:-1])
    for corner in np.ndindex(2, 2, 2):
        c = np.array(corner)
        w = np.prod(np.where(c, f, 1 - f), axis=-1)
        idx = base + c
        out += w * v.array[idx[..., 2], idx[..., 1], idx[..., 0]]
    return np.where(inside, out, np.nan)


def radii_in_voxels(v) -> np.ndarray:
    """Half the distance between the 500 crossings of the profile through the true centre along
    each of the volume's axes, in voxels of that axis."""
    out = []
    for axis in range(3):
        t = np.arange(-RADIUS - 6, RADIUS + 6, 0.02)
        points = CENTRE + t[:, None] * v.direction[:, axis]
        inside = t[sample(v, points) >= 500]
        out.append((inside.max() - inside.min()) / 2 / v.spacing[axis])
    return np.array(out)


def centroid(v) -> np.ndarray:
    w = v.array.astype(float)
    return (world_grid(v) * w[..., None]).sum(axis=(0, 1, 2)) / w.sum()


def quiet_load(*args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LoadWarning)
        return load(*args, **kwargs)


# an oblique orientation (rotations about two axes) and a strongly non-cubic box for the tilt
OBLIQUE = sitk.VersorTransform((0.3, 0.8, 0.5), 0.6).GetMatrix()


@pytest.mark.parametrize("rotation", [None, np.asarray(OBLIQUE).reshape(3, 3)], ids=["axial", "oblique"])
def test_tilted_series_is_resampled_into_a_sphere(tmp_path, rotation):
    positions = slice_positions(np.arange(-22, 22, 1.25), tilt_deg=18.5)
    folder = write_series(tmp_path / "tilt", positions, sphere, size=(56, 40), pixel=(0.8, 1.3), rotation=rotation, tilt_tag=18.5)
    with pytest.warns(LoadWarning) as caught:
        v = load(folder)
    (text,) = v.metadata["warnings"]
    assert text.startswith("sheared grid: ") and "18.5° shear" in text and "GantryDetectorTilt (0018,1120): 18.5°" in text
    assert any(text in str(w.message) for w in caught)
    grid = v.metadata["grid"]
    assert grid["resampled"] and grid["irregular"] == ["sheared"] and grid["shear_deg"] == pytest.approx(18.5, abs=0.01)
    np.testing.assert_allclose(v.spacing, (0.8, 1.3, 1.25))
    rot = np.eye(3) if rotation is None else rotation
    np.testing.assert_allclose(v.direction, rot, atol=1e-9)  # in-plane axes and the slice normal kept
    assert np.all(np.abs(radii_in_voxels(v) - RADIUS / np.array(v.spacing)) <= 0.5)
    np.testing.assert_allclose(centroid(v), CENTRE, atol=0.1)
    # the raw grid (shear dropped) is what the test catches: the sphere moves by millimetres
    raw = quiet_load(folder, raw_grid=True)
    assert raw.dimensions == (56, 40, len(positions)) and not raw.metadata["grid"]["resampled"]
    assert np.linalg.norm(centroid(raw) - centroid(v)) > 3


def test_tilted_and_untilted_series_overlap(tmp_path):
    """One phantom acquired twice, with and without an 18.5° gantry tilt: after regularisation both
    show the same values at the same patient positions (within the noise), no rotation."""
    depths = np.arange(-24, 24, 1.5)
    noise = 8.0
    flat = quiet_load(write_series(tmp_path / "flat", slice_positions(depths), blobs, noise=noise, seed=1))
    tilted = quiet_load(
        write_series(tmp_path / "tilt", slice_positions(depths, 18.5), blobs, noise=noise, seed=2, tilt_tag=18.5)
    )
    assert not flat.metadata["grid"]["resampled"] and tilted.metadata["grid"]["resampled"]
    points = world_grid(flat)
    there = sample(tilted, points)
    # where the tilted acquisition saw the patient (its field of view moves along y with depth)
    y = points[..., 1] - (points[..., 2] - depths[0]) * math.tan(math.radians(18.5))
    common = np.isfinite(there) & (y >= -24) & (y <= 23)
    assert common.mean() > 0.8
    diff = np.abs(there[common] - flat.array[common])
    # two independent noises (the resampled one smoothed by interpolation): E|a - b| <= 2σ/√π
    assert diff.mean() <= 2 * noise / math.sqrt(math.pi)
    def weighted_centre(values):
        return (points[common] * values[:, None]).sum(axis=0) / values.sum()

    np.testing.assert_allclose(weighted_centre(there[common]), weighted_centre(flat.array[common]), atol=0.05)
    raw = quiet_load(tmp_path / "tilt", raw_grid=True)
    assert np.nanmean(np.abs(sample(raw, points)[common] - flat.array[common])) > 4 * diff.mean()


def test_gaps_of_1_to_7_mm_are_regularised(tmp_path):
    gaps = np.tile([1.0, 3.0, 7.0, 2.0, 5.0, 4.0, 6.0], 2)
    depths = -26 + np.concatenate([[0], np.cumsum(gaps)])
    folder = write_series(tmp_path / "gaps", slice_positions(depths), sphere, size=(48, 52))
    with pytest.warns(LoadWarning, match=r"gaps from 1 to 7 mm .*resampled onto even 4 mm slices"):
        v = load(folder)
    grid = v.metadata["grid"]
    assert grid["resampled"] and grid["irregular"] == ["uneven slice spacing"] and grid["shear_deg"] == 0
    assert grid["spacing_variation"] == pytest.approx(6 / gaps.mean(), abs=1e-3)
    assert v.spacing[2] == pytest.approx(4.0) and v.dimensions[2] == int(gaps.sum() / 4) + 1
    assert np.all(np.abs(radii_in_voxels(v) - RADIUS / np.array(v.spacing)) <= 0.5)
    np.testing.assert_allclose(centroid(v), CENTRE, atol=0.3)
    raw = quiet_load(folder, raw_grid=True)  # the mean gap misplaces the anatomy by millimetres
    assert abs(centroid(raw)[2] - CENTRE[2]) > 2


def test_even_series_is_not_resampled(tmp_path):
    folder = write_series(tmp_path / "even", slice_positions(np.arange(-10, 10, 2.0)), sphere)
    with warnings.catch_warnings():
        warnings.simplefilter("error", LoadWarning)
        v = load(folder)
    assert v.metadata["grid"] == {"resampled": False, "shear_deg": 0.0, "spacing_variation": 0.0}
    assert v.dimensions == (48, 48, 10) and v.spacing == (1.0, 1.0, 2.0)


SHEARED_SIZE = (46, 40, 28)


def _sheared_matrix() -> np.ndarray:
    """A voxel-to-world matrix: 0.9 x 1.1 x 1.6 mm voxels, slices advancing 15° off their normal
    (along y), and the second in-plane axis 6° off perpendicular."""
    m = np.diag([0.9, 1.1, 1.6])
    m[1, 2] = 1.6 * math.tan(math.radians(15))
    m[0, 1] = 1.1 * math.tan(math.radians(6))
    return m


def _sampled_on(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The sphere on the grid ``world = origin + matrix @ ijk`` centred on it; (array, origin)."""
    origin = CENTRE - matrix @ ((np.array(SHEARED_SIZE) - 1) / 2)
    k, j, i = np.meshgrid(*(np.arange(n) for n in SHEARED_SIZE[::-1]), indexing="ij")
    world = origin + np.stack([i, j, k], axis=-1) @ matrix.T
    return np.rint(sphere(world)).astype(np.int16), origin


def _patch_sform(path: Path, ras: np.ndarray, offset: np.ndarray) -> None:
    """Write a sheared sform (code 2, aligned) into an uncompressed NIfTI-1 file; the qform stays
    what SimpleITK wrote (the unsheared rotation)."""
    data = bytearray(path.read_bytes())
    assert struct.unpack("<i", data[:4])[0] == 348
    data[254:256] = struct.pack("<h", 2)
    data[280:328] = struct.pack("<12f", *np.column_stack([ras, offset]).ravel())
    path.write_bytes(bytes(data))


def test_sheared_nifti_sform_is_read_and_resampled(tmp_path):
    flip = np.diag([-1.0, -1.0, 1.0])  # LPS <-> RAS
    lps = flip @ _sheared_matrix()
    array, origin = _sampled_on(lps)
    path = tmp_path / "sheared.nii"
    sitk.WriteImage(sitk.GetImageFromArray(array), str(path))
    _patch_sform(path, flip @ lps, flip @ origin)
    with pytest.warns(LoadWarning, match=r"sheared grid: 15° shear in the sform \(srow_x/y/z; ITK would fall back to the qform\)"):
        v = load(path)
    assert v.metadata["grid"]["resampled"] and v.metadata["grid"]["shear_deg"] == pytest.approx(15, abs=0.01)
    assert np.all(np.abs(radii_in_voxels(v) - RADIUS / np.array(v.spacing)) <= 0.5)
    np.testing.assert_allclose(centroid(v), CENTRE, atol=0.1)
    np.testing.assert_allclose(v.spacing[:2], (0.9, 1.1 / math.cos(math.radians(6))), rtol=1e-6)


@pytest.mark.parametrize("suffix", [".nrrd", ".mha"])
def test_sheared_direction_in_nrrd_and_metaimage(tmp_path, suffix):
    """A non-orthogonal direction matrix: a traceback before; now a regular grid (a mirrored
    axis included: the third column points the other way)."""
    lps = _sheared_matrix() @ np.diag([1.0, 1.0, -1.0])
    array, origin = _sampled_on(lps)
    image = sitk.GetImageFromArray(array)
    spacing = np.linalg.norm(lps, axis=0)
    image.SetSpacing(tuple(spacing))
    image.SetDirection(tuple((lps / spacing).ravel()))
    image.SetOrigin(tuple(origin))
    path = tmp_path / f"sheared{suffix}"
    sitk.WriteImage(image, str(path))
    with pytest.warns(LoadWarning, match="sheared grid"):
        v = load(path)
    assert v.metadata["grid"]["resampled"]
    assert np.all(np.abs(radii_in_voxels(v) - RADIUS / np.array(v.spacing)) <= 0.5)
    np.testing.assert_allclose(centroid(v), CENTRE, atol=0.1)
    raw = quiet_load(path, raw_grid=True)
    assert raw.dimensions == SHEARED_SIZE and np.linalg.norm(centroid(raw) - CENTRE) > 2


def test_info_reports_shear_spacing_and_resampling(tmp_path, capsys):
    folder = write_series(tmp_path / "tilt", slice_positions(np.arange(-12, 12, 2.0), 12.0), sphere, tilt_tag=12)
    assert main(["info", "--json", str(folder)]) == 0
    report = json.loads(capsys.readouterr().out)
    grid = report["metadata"]["grid"]
    assert grid["shear_deg"] == pytest.approx(12, abs=0.01) and grid["spacing_variation"] == 0
    assert grid["resampled"] and report["warnings"][0].startswith("sheared grid")
    assert main(["info", "--raw-grid", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "grid:        as stored although sheared (raw grid); shear 12°, slice spacing varies 0 %" in out
    assert "warning: sheared grid:" in out and "the shear is dropped" in out


@pytest.mark.parametrize("name", ["ct-abdomen-nifti/example_ct_sm.nii.gz", "classic/tooth.nrrd", "classic/engine.vti"])
def test_regular_files_report_their_grid_and_are_not_resampled(shared_data, name):
    v = load(shared_data / name)
    assert v.metadata["grid"] == {"resampled": False, "shear_deg": 0.0, "spacing_variation": 0.0}
